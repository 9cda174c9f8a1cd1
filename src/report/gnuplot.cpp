#include "tractionlab/report/gnuplot.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "tractionlab/io/process.hpp"

namespace fs = std::filesystem;

namespace tl::report {

bool gnuplot_available() { return io::find_program("gnuplot"); }

std::string gp_quote(const std::string& s) {
  bool control = false;
  for (char c : s) control = control || static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
  if (!control) {
    std::string o = "'";
    for (char c : s) o += (c == '\'') ? std::string("''") : std::string(1, c);
    return o + "'";
  }
  std::string o = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f || c == '"' || c == '\\' || c == '`') {
      char b[8];
      std::snprintf(b, sizeof b, "\\%03o", u);
      o += b;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

void run_gnuplot(const std::string& dir, const std::string& script_name, const std::string& script, io::Writers writers) {
  const fs::path d(dir);
  const std::string path = (d / script_name).string();
  const std::string log = (d / "gnuplot.log").string();
  io::write_file_atomic(path, script, writers);
  ::unlink(log.c_str());  // a stale log, or a link planted in its place: the name only
  // "./" keeps a relative folder that starts with '-' from reading as an option.
  const std::string arg = d.is_absolute() ? path : "./" + path;
  if (io::run_process({"gnuplot", arg}, {"/dev/null", "", log}) != 0) throw io::IoError("gnuplot failed; see " + log);
  std::error_code ec;
  if (fs::file_size(log, ec) == 0) fs::remove(log, ec);
}

}  // namespace tl::report
