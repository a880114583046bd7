// Allocator settings for long solves. The optimizers allocate and free field-sized
// vectors (MBs) many times per iteration; with glibc's defaults each such block is
// handed back to the kernel when freed (an mmap, or a trim of the heap top) and every
// new one page-faults in again, zeroed by the kernel. On a 55k-tet Gauss-Newton step
// that churn was two thirds of the time (bench/micro BM_GaussNewtonStep3D: 683 ms, 232
// ms once freed memory is kept). Peak memory is unchanged: blocks are reused, not added.
#pragma once

namespace skewframe {

// Keeps freed blocks in the process for reuse (glibc mallopt: blocks up to 32 MiB come
// from the heap, and up to 1 GiB of free heap top is kept). Called once by the command
// line tool and the Python module at start; a no-op where the C library has no mallopt.
void keep_freed_memory_for_reuse();

}  // namespace skewframe
