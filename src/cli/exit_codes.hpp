// The exit status of every tractionlab command: the one table (README "Using it"
// and the usage text say the same).
#pragma once

#include <string>

namespace tl::cli {

inline constexpr int kExitOk = 0;                 ///< every expectation holds (sweep: every run has a summary)
inline constexpr int kExitExpectationFailed = 1;  ///< an expectation fails (sweep: a run failed; merge: runs missing)
inline constexpr int kExitBadInput = 2;           ///< bad input or usage: the message names it, nothing is written
inline constexpr int kExitNonFinite = 3;          ///< the state became non-finite
inline constexpr int kExitIoFailure = 4;          ///< an output cannot be written (folder, disk full, stdout, gnuplot)
inline constexpr int kExitInternal = 5;           ///< anything else: a bug, out of memory

/// Call inside a catch block: prints the exception being handled to stderr
/// (a scenario error as it is, FILE:LINE:COL first; any other after `prefix`,
/// such as "tractionlab: ") and returns its exit status from the table.
int report_exception(const std::string& prefix);

/// Flush stdout: kExitIoFailure (with a message) if anything printed to it was
/// lost, else rc.
int check_stdout(int rc);

}  // namespace tl::cli
