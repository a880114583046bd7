// Error kinds of skewframe and the exit codes the CLI maps them to (README, "Exit codes").
//  - UsageError      (exit 2): a bad option or parameter value.
//  - InputError      (exit 3): a bad input file; the message names the file and, where it
//                              can, the line or element and the problem.
//  - NumericalError  (exit 4): a solve produced NaN/Inf or diverged.
#pragma once
#include <stdexcept>
#include <string>

namespace skewframe {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitInput = 3;
inline constexpr int kExitNumerical = 4;

// Always-on invariant check (also in Release builds): a broken invariant is a bug.
[[noreturn]] void invariant_failed(const char* expr, const char* file, int line);
#define SKEWFRAME_CHECK(expr) \
  ((expr) ? (void)0 : ::skewframe::invariant_failed(#expr, __FILE__, __LINE__))

}  // namespace skewframe
