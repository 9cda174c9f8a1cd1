// gnuplot, the one way both the comparison and the sweep draw their figures: a
// script file written beside the figures and run by gnuplot as a child process
// (io/process.hpp: no shell), its messages in gnuplot.log.
#pragma once

#include <string>

#include "tractionlab/io/atomic_file.hpp"

namespace tl::report {

/// Is gnuplot on PATH?
bool gnuplot_available();

/// s as a gnuplot string literal that gnuplot reads back as s: single-quoted (a
/// quote doubled; gnuplot expands neither escapes nor `backquotes` there), or,
/// when s holds a control character such as a newline, double-quoted with every
/// quote, backslash, backquote and control character as an octal escape.
std::string gp_quote(const std::string& s);

/// Write `script` to DIR/SCRIPT_NAME and run `gnuplot DIR/SCRIPT_NAME`, its
/// stderr into DIR/gnuplot.log (removed when empty). Throws io::IoError
/// ("gnuplot failed; see DIR/gnuplot.log") when gnuplot does not exit 0.
void run_gnuplot(const std::string& dir, const std::string& script_name, const std::string& script,
                 io::Writers writers = io::Writers::One);

}  // namespace tl::report
