// The thread count of the solvers (OpenMP). gmsh's initialization sets OpenMP to its
// own General.NumThreads (1 by default), so the count is set again, at the start of
// every computation, from the caller's request and read back for the report.
#pragma once

namespace skewframe {

// The threads a computation asked for with `requested` uses: requested when > 0, else
// every core of the machine (omp_get_num_procs).
int resolve_threads(int requested);

// Sets OpenMP's thread count for the lifetime of the object and restores the previous
// one after; used() is the count in effect, read back from OpenMP.
class ScopedThreads {
 public:
  explicit ScopedThreads(int requested);
  ~ScopedThreads();
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;
  int used() const { return used_; }

 private:
  int previous_, used_;
};

}  // namespace skewframe
