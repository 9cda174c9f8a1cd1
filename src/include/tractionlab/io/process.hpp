// Running another program (gnuplot): posix_spawnp with an argument vector, never
// a shell, so no file or scenario name is ever parsed as a command.
#pragma once

#include <string>
#include <vector>

#include "tractionlab/io/error.hpp"

namespace tl::io {

/// Is `name` an executable file in a folder of PATH (as execvp would find it)?
bool find_program(const std::string& name);

/// Where the child's standard streams go: "" inherits ours; otherwise the file is
/// opened (stdin for reading; stdout and stderr created or truncated, never through
/// a symlink).
struct ProcessStreams {
  std::string in, out, err;
};

/// Run argv[0] (looked up on PATH) with argv and wait for it. Returns its exit
/// status, or 128 + the signal that ended it. Throws IoError if it cannot be started
/// or a stream file cannot be opened.
int run_process(const std::vector<std::string>& argv, const ProcessStreams& streams = {});

}  // namespace tl::io
