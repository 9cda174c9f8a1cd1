// The I/O failure: a file or folder that cannot be created, written, read or
// renamed, a full disk, an output program (gnuplot) that failed. The command line
// exits 4 on it (src/cli/exit_codes.hpp), apart from bad input (2).
#pragma once

#include <stdexcept>
#include <string>

namespace tl::io {

class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tl::io
