// Test helper shared by the tests that check C++ results against a reference written in
// Python (tests/tire/p89_reference.py, table_reference.py, mf61_reference.py): whether a
// python3 is on PATH, and a run of a reference script with its output and exit status.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace tl::test {

/// True if `python3 --version` runs and exits 0 (the reference checks skip otherwise).
inline bool have_python() {
  FILE* p = popen("python3 --version 2>&1", "r");
  if (!p) return false;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) {
  }
  return pclose(p) == 0;
}

/// What a reference script printed (stdout and stderr) and its exit status (-1 if it could
/// not be started or did not exit normally).
struct PythonRun {
  int status = -1;
  std::string output;
};

/// Runs `python3 'script' 'arg'...` (each argument single-quoted as given).
template <class... Args>
PythonRun run_python(const std::string& script, const Args&... args) {
  std::string cmd = "python3 '" + script + "'";
  ((cmd += " '" + std::string(args) + "'"), ...);
  cmd += " 2>&1";
  PythonRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[1024];
  while (std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace tl::test
