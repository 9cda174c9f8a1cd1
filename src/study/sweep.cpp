#include "tractionlab/study/sweep.hpp"

#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <set>
#include <sstream>

#include "tractionlab/io/atomic_file.hpp"
#include "tractionlab/io/format.hpp"
#include "tractionlab/io/read_file.hpp"
#include "tractionlab/report/gnuplot.hpp"
#include "tractionlab/sim/metrics.hpp"
#include "tractionlab/study/execute_run.hpp"

namespace fs = std::filesystem;

namespace tl::sweep {

using io::json_string;
using report::gp_quote;

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// Split at commas outside [], {}, () and quotes: YAML values may hold lists.
std::vector<std::string> split_top(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  char quote = 0;
  for (char c : s) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{' || c == '(') {
      ++depth;
    } else if (c == ']' || c == '}' || c == ')') {
      --depth;
    } else if (c == sep && depth == 0) {
      out.push_back(trim(cur));
      cur.clear();
      continue;
    }
    cur += c;
  }
  out.push_back(trim(cur));
  return out;
}

std::optional<double> to_number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string shortest(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Digits after the decimal point of a plain number ("0.10" -> 2); -1 for exponent forms.
int decimals_of(const std::string& s) {
  if (s.find_first_of("eE") != std::string::npos) return -1;
  const auto dot = s.find('.');
  return dot == std::string::npos ? 0 : static_cast<int>(s.size() - dot - 1);
}

std::pair<std::string, std::string> split_key(const std::string& arg, const std::string& opt, const char* expected) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || trim(arg.substr(eq + 1)).empty())
    throw SweepError(opt + " " + arg + ": expected " + expected);
  const std::string key = trim(arg.substr(0, eq));
  for (const auto& part : split_top(key, '.'))
    if (part.empty()) throw SweepError(opt + " " + arg + ": empty key in path (expected key.path=...)");
  return {key, trim(arg.substr(eq + 1))};
}

std::string pad(long i, int width) {
  std::string s = std::to_string(i);
  if (static_cast<int>(s.size()) < width) s.insert(0, static_cast<std::size_t>(width) - s.size(), '0');
  return s;
}

int id_width(long count) {
  int d = 1;
  for (long n = std::max(0L, count - 1); n >= 10; n /= 10) ++d;
  return std::max(4, d);
}

double uniform01(std::uint64_t& state) { return static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53; }

std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += '"';
    o += c;
  }
  return o + "\"";
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return trim(s);
}

const char* signal_name(int sig) {
  const char* n = strsignal(sig);
  return n ? n : "unknown signal";
}

}  // namespace

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t sample_seed(std::uint64_t S, long j) {
  std::uint64_t st = S ^ (0xD1B54A32D192ED03ULL * static_cast<std::uint64_t>(j + 1));
  return splitmix64(st);
}

std::vector<std::string> range_values(double a, double b, double step, int decimals) {
  if (!(step != 0.0)) throw SweepError("the step must not be 0");
  const double q = (b - a) / step;
  if (q < -1e-9) throw SweepError("empty range (no value from a toward b with this step)");
  const double n = std::floor(q + 1e-9) + 1.0;
  if (n > 1e7) throw SweepError("more than 1e7 values in the range");
  std::vector<std::string> out;
  for (long i = 0; i < static_cast<long>(n); ++i) {
    const double v = a + static_cast<double>(i) * step;  // no accumulated error: one product per value
    char buf[64];
    if (decimals >= 0) std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    else std::snprintf(buf, sizeof buf, "%.15g", v);
    out.push_back(shortest(std::strtod(buf, nullptr) + 0.0));  // + 0.0: no "-0"
  }
  return out;
}

GridAxis parse_grid(const std::string& arg) {
  GridAxis g;
  g.spec = arg;
  auto [key, value] = split_key(arg, "--grid", "key=a:b:step or key=v1,v2,...");
  g.key = key;
  const auto parts = split_top(value, ':');
  if (parts.size() == 3 && value.find_first_of("[{") == std::string::npos) {
    const auto a = to_number(parts[0]), b = to_number(parts[1]), st = to_number(parts[2]);
    if (!a || !b || !st)
      throw SweepError("--grid " + arg + ": malformed range (expected key=a:b:step with three numbers)");
    try {
      g.values = range_values(*a, *b, *st, std::min({decimals_of(parts[0]), decimals_of(parts[1]), decimals_of(parts[2])}) < 0
                                               ? -1
                                               : std::max({decimals_of(parts[0]), decimals_of(parts[1]), decimals_of(parts[2])}));
    } catch (const SweepError& e) {
      throw SweepError("--grid " + arg + ": " + e.what());
    }
    return g;
  }
  if (parts.size() != 1 && value.find_first_of("[{") == std::string::npos)
    throw SweepError("--grid " + arg + ": malformed range (expected key=a:b:step)");
  for (const auto& v : split_top(value, ',')) {
    if (v.empty()) throw SweepError("--grid " + arg + ": empty value in the list (expected key=v1,v2,...)");
    g.values.push_back(v);
  }
  std::set<std::string> seen;
  for (const auto& v : g.values)
    if (!seen.insert(v).second) throw SweepError("--grid " + arg + ": value '" + v + "' given twice");
  return g;
}

VaryAxis parse_vary(const std::string& arg) {
  VaryAxis va;
  auto [key, value] = split_key(arg, "--vary", "key=uniform(a,b), key=normal(mean,sd) or key=choice(v1,v2,...)");
  va.key = key;
  Distribution& d = va.dist;
  d.spec = value;
  const auto open = value.find('(');
  if (open == std::string::npos || value.back() != ')')
    throw SweepError("--vary " + arg + ": malformed distribution (expected uniform(a,b), normal(mean,sd) or choice(v1,v2,...))");
  const std::string name = trim(value.substr(0, open));
  const auto args = split_top(value.substr(open + 1, value.size() - open - 2), ',');
  auto two_numbers = [&](const char* form) {
    if (args.size() != 2 || !to_number(args[0]) || !to_number(args[1]))
      throw SweepError("--vary " + arg + ": malformed distribution (expected " + form + " with two numbers)");
    d.a = *to_number(args[0]);
    d.b = *to_number(args[1]);
  };
  if (name == "uniform") {
    d.kind = Distribution::Kind::Uniform;
    two_numbers("uniform(a,b)");
    if (!(d.a < d.b)) throw SweepError("--vary " + arg + ": uniform(a,b) needs a < b");
  } else if (name == "normal") {
    d.kind = Distribution::Kind::Normal;
    two_numbers("normal(mean,sd)");
    if (!(d.b > 0.0)) throw SweepError("--vary " + arg + ": normal(mean,sd) needs sd > 0");
  } else if (name == "choice") {
    d.kind = Distribution::Kind::Choice;
    for (const auto& c : args) {
      if (c.empty()) throw SweepError("--vary " + arg + ": empty value in choice(...) (expected choice(v1,v2,...))");
      d.choices.push_back(c);
    }
  } else {
    throw SweepError("--vary " + arg + ": unknown distribution '" + name + "' (expected uniform, normal or choice)");
  }
  return va;
}

std::vector<Override> RunSpec::overrides() const {
  std::vector<Override> o;
  for (const auto& [k, v] : values) {
    if (k == "arm") {
      if (v == "off") {
        o.push_back({"controller.type", "none"});
        o.push_back({"expect", "{}"});  // the bounds describe the controlled run (as in `compare`)
      }
    } else {
      o.push_back({k, v});
    }
  }
  return o;
}

std::vector<std::string> columns(const SweepSpec& spec) {
  std::vector<std::string> c;
  for (const auto& g : spec.grid) c.push_back(g.key);
  for (const auto& v : spec.vary) c.push_back(v.key);
  if (spec.compare) c.push_back("arm");
  return c;
}

std::vector<RunSpec> expand(const SweepSpec& spec) {
  if (spec.samples == 0) throw SweepError("--samples 0: zero samples (expected N >= 1)");
  if (spec.samples > 0 && spec.vary.empty())
    throw SweepError("--samples " + std::to_string(spec.samples) + ": nothing to draw (expected at least one --vary key=distribution)");
  if (spec.samples < 0 && !spec.vary.empty())
    throw SweepError("--vary " + spec.vary.front().key + "=" + spec.vary.front().dist.spec + ": needs --samples N");
  if (spec.grid.empty() && spec.samples < 0 && !spec.compare)
    throw SweepError("nothing to sweep (expected --grid, --samples N with --vary, or --compare)");
  std::set<std::string> keys;
  for (const auto& k : columns(spec))
    if (!keys.insert(k).second) throw SweepError("key '" + k + "' is varied twice (expected each key in one --grid or --vary)");

  long points = 1;
  for (const auto& g : spec.grid) {
    if (g.values.empty()) throw SweepError("--grid " + g.spec + ": empty range");
    points *= static_cast<long>(g.values.size());
    if (points > 10000000) throw SweepError("more than 1e7 grid points");
  }
  const long samples = std::max(1L, spec.samples);
  const int wp = id_width(points), ws = id_width(samples);

  // Draws of every sample, in --vary order, from the sample's own generator.
  std::vector<std::vector<std::string>> draws(static_cast<std::size_t>(samples));
  if (spec.samples > 0) {
    for (long j = 0; j < samples; ++j) {
      std::uint64_t st = sample_seed(spec.seed, j);
      for (const auto& va : spec.vary) {
        const Distribution& d = va.dist;
        std::string v;
        if (d.kind == Distribution::Kind::Uniform) {
          v = shortest(d.a + (d.b - d.a) * uniform01(st));
        } else if (d.kind == Distribution::Kind::Normal) {
          const double u1 = 1.0 - uniform01(st), u2 = uniform01(st);  // u1 in (0, 1]
          v = shortest(d.a + d.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2));
        } else {
          const auto n = d.choices.size();
          v = d.choices[std::min(n - 1, static_cast<std::size_t>(uniform01(st) * static_cast<double>(n)))];
        }
        draws[static_cast<std::size_t>(j)].push_back(v);
      }
    }
  }

  std::vector<RunSpec> runs;
  runs.reserve(static_cast<std::size_t>(points * samples * (spec.compare ? 2 : 1)));
  for (long p = 0; p < points; ++p) {
    std::vector<std::pair<std::string, std::string>> gv(spec.grid.size());
    long rest = p;
    for (std::size_t k = spec.grid.size(); k-- > 0;) {  // row-major: the last axis fastest
      const long n = static_cast<long>(spec.grid[k].values.size());
      gv[k] = {spec.grid[k].key, spec.grid[k].values[static_cast<std::size_t>(rest % n)]};
      rest /= n;
    }
    for (long j = 0; j < samples; ++j) {
      RunSpec r;
      std::string id;
      if (!spec.grid.empty()) id = "p" + pad(p, wp);
      if (spec.samples > 0) id += (id.empty() ? "s" : "-s") + pad(j, ws);
      r.seed = spec.samples > 0 ? sample_seed(spec.seed, j) : 0;
      r.values = gv;
      for (std::size_t k = 0; k < spec.vary.size(); ++k)
        r.values.push_back({spec.vary[k].key, draws[static_cast<std::size_t>(j)][k]});
      if (!spec.compare) {
        r.id = id;
        runs.push_back(r);
        continue;
      }
      for (const char* arm : {"on", "off"}) {
        RunSpec a = r;
        a.id = id.empty() ? arm : id + "-" + arm;
        a.values.push_back({"arm", arm});
        runs.push_back(std::move(a));
      }
    }
  }
  std::sort(runs.begin(), runs.end(), [](const RunSpec& x, const RunSpec& y) { return x.id < y.id; });
  return runs;
}

void validate(const SweepSpec& spec, const std::string& scenario_text, const std::vector<RunSpec>& runs) {
  for (const auto& r : runs) {
    std::vector<Override> ov = spec.sets;
    for (auto& o : r.overrides()) ov.push_back(o);
    try {
      (void)load_scenario_text(scenario_text, spec.file, ov);
    } catch (const ScenarioError& e) {
      throw SweepError("sweep run " + r.id + ": " + e.what());
    }
  }
}

Shard parse_shard(const std::string& s) {
  const auto slash = s.find('/');
  Shard sh;
  bool ok = slash != std::string::npos;
  if (ok) {
    const std::string a = s.substr(0, slash), b = s.substr(slash + 1);
    auto r1 = std::from_chars(a.data(), a.data() + a.size(), sh.index);
    auto r2 = std::from_chars(b.data(), b.data() + b.size(), sh.count);
    ok = !a.empty() && !b.empty() && r1.ec == std::errc() && r1.ptr == a.data() + a.size() && r2.ec == std::errc() &&
         r2.ptr == b.data() + b.size();
  }
  if (!ok) throw SweepError("--shard " + s + ": expected I/N (for example --shard 0/4)");
  if (sh.count < 1 || sh.index < 0 || sh.index >= sh.count)
    throw SweepError("--shard " + s + ": expected 0 <= I < N (shards are numbered from 0)");
  return sh;
}

std::optional<Shard> shard_from_environment() {
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (!id || !count) return std::nullopt;
  const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
  const std::string what = std::string("SLURM_ARRAY_TASK_ID=") + id + ", SLURM_ARRAY_TASK_COUNT=" + count +
                           (min ? std::string(", SLURM_ARRAY_TASK_MIN=") + min : std::string());
  long i = 0, n = 0, m = 0;
  auto num = [](const char* s, long& v) {
    const auto r = std::from_chars(s, s + std::strlen(s), v);
    return r.ec == std::errc() && *r.ptr == '\0';
  };
  if (!num(id, i) || !num(count, n) || (min && !num(min, m)))
    throw SweepError(what + ": expected whole numbers");
  Shard sh{i - m, n};
  if (sh.count < 1 || sh.index < 0 || sh.index >= sh.count)
    throw SweepError(what + ": the task's slice " + std::to_string(sh.index) + "/" + std::to_string(sh.count) +
                     " is out of range (expected --array=0-(N-1), or a contiguous range with SLURM_ARRAY_TASK_MIN)");
  return sh;
}

std::vector<std::size_t> shard_positions(std::size_t n_runs, const Shard& shard) {
  std::vector<std::size_t> out;
  for (std::size_t i = static_cast<std::size_t>(shard.index); i < n_runs; i += static_cast<std::size_t>(shard.count))
    out.push_back(i);
  return out;
}

std::string manifest_json(const SweepSpec& spec, const std::string& scenario_text, const std::vector<RunSpec>& runs) {
  std::ostringstream o;
  char hash[24];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(fnv1a64(scenario_text)));
  o << "{\n  \"format\": \"tractionlab-sweep/1\",\n";
  o << "  \"file\": " << json_string(spec.file) << ",\n";
  o << "  \"scenario_fnv1a64\": \"" << hash << "\",\n";
  o << "  \"set\": [";
  for (std::size_t i = 0; i < spec.sets.size(); ++i)
    o << (i ? ", " : "") << json_string(spec.sets[i].path + "=" + spec.sets[i].value);
  o << "],\n  \"grid\": [";
  for (std::size_t i = 0; i < spec.grid.size(); ++i) {
    o << (i ? ",\n" : "\n") << "    {\"key\": " << json_string(spec.grid[i].key) << ", \"values\": [";
    for (std::size_t k = 0; k < spec.grid[i].values.size(); ++k) o << (k ? ", " : "") << json_string(spec.grid[i].values[k]);
    o << "]}";
  }
  o << (spec.grid.empty() ? "],\n" : "\n  ],\n");
  o << "  \"samples\": " << std::max(0L, spec.samples) << ",\n";
  o << "  \"seed\": " << spec.seed << ",\n";
  o << "  \"vary\": [";
  for (std::size_t i = 0; i < spec.vary.size(); ++i)
    o << (i ? ", " : "") << "{\"key\": " << json_string(spec.vary[i].key)
      << ", \"distribution\": " << json_string(spec.vary[i].dist.spec) << "}";
  o << "],\n  \"compare\": " << (spec.compare ? "true" : "false") << ",\n";
  o << "  \"columns\": [";
  const auto cols = columns(spec);
  for (std::size_t i = 0; i < cols.size(); ++i) o << (i ? ", " : "") << json_string(cols[i]);
  o << "],\n  \"runs\": [";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    o << (i ? ",\n" : "\n") << "    {\"id\": " << json_string(runs[i].id) << ", \"seed\": " << runs[i].seed << ", \"values\": {";
    for (std::size_t k = 0; k < runs[i].values.size(); ++k)
      o << (k ? ", " : "") << json_string(runs[i].values[k].first) << ": " << json_string(runs[i].values[k].second);
    o << "}}";
  }
  o << (runs.empty() ? "]\n" : "\n  ]\n") << "}\n";
  return o.str();
}

bool run_complete(const std::string& out, const std::string& id) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(out) / "runs" / id / "summary.json", ec);
}

namespace {

// OUT/runs/<id>/error.txt: why a run has no summary. False if it cannot be written.
bool record_error(const fs::path& dir, const std::string& why) {
  try {
    io::write_file_atomic((dir / "error.txt").string(), why + "\n");
    return true;
  } catch (const io::IoError&) {
    return false;
  }
}

// The status byte a worker answers for a run that threw (its error in error.txt).
constexpr int kRunThrew = 4;

// One run inside a worker process: the scenario with the run's overrides, its
// folder written by execute_run (summary.json last, so a complete run is one with
// a summary). Returns the run's status code (kRunThrew: an exception, recorded in
// error.txt; if even that cannot be written, the sweep records the status).
int run_one(const SweepSpec& spec, const std::string& text, const RunSpec& run, const fs::path& dir, bool csv) {
  try {
    std::vector<Override> ov = spec.sets;
    for (auto& o : run.overrides()) ov.push_back(o);
    const Scenario sc = load_scenario_text(text, spec.file, ov);
    return static_cast<int>(execute_run(sc, dir.string(), csv).status);
  } catch (const std::exception& e) {
    record_error(dir, one_line(e.what()));
  } catch (...) {
    record_error(dir, "unknown exception");
  }
  return kRunThrew;
}

bool read_all(int fd, void* p, std::size_t n) {
  char* c = static_cast<char*>(p);
  while (n > 0) {
    const ssize_t r = ::read(fd, c, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    c += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

// A worker: a process forked from the sweep that runs one run after another, the
// positions handed to it over a pipe, each answered with the run's status byte.
// A run that crashes takes its worker with it and no other run; the sweep starts
// another worker. (A process a run cost ~10 ms of fork, page faults and symbol
// binding on this machine, ten times the paper scenario's physics.)
struct Worker {
  pid_t pid = -1;
  int to = -1, from = -1;               // the parent's ends of the two pipes
  std::optional<std::size_t> current;  // the position it is running
};

[[noreturn]] void worker_loop(const SweepSpec& spec, const std::string& text, const std::vector<RunSpec>& runs,
                              const fs::path& runs_dir, bool csv, int in, int out) {
  for (;;) {
    std::uint64_t pos = 0;
    if (!read_all(in, &pos, sizeof pos)) ::_exit(0);  // the sweep is done (or gone)
    const RunSpec& r = runs[static_cast<std::size_t>(pos)];
    const unsigned char code = static_cast<unsigned char>(run_one(spec, text, r, runs_dir / r.id, csv));
    std::cout.flush();
    if (!io::write_all(out, &code, 1)) ::_exit(0);
  }
}

}  // namespace

ExecReport execute(const SweepSpec& spec, const std::string& scenario_text, const std::vector<RunSpec>& runs,
                   const std::vector<std::size_t>& positions, const std::string& out, const ExecOptions& opt) {
  ExecReport rep;
  const fs::path runs_dir = fs::path(out) / "runs";
  fs::create_directories(runs_dir);
  std::vector<std::size_t> todo;
  for (std::size_t p : positions) {
    if (run_complete(out, runs[p].id)) ++rep.skipped;
    else todo.push_back(p);
  }
  const std::size_t jobs = std::min(static_cast<std::size_t>(std::max(1, opt.jobs)), std::max<std::size_t>(todo.size(), 1));
  std::vector<Worker> workers(jobs);
  // A worker that died leaves a pipe without a reader: writing to it must fail
  // with EPIPE here, not end the sweep with SIGPIPE. Restored on the way out.
  struct IgnorePipe {
    struct sigaction old {};
    IgnorePipe() {
      struct sigaction sa {};
      sa.sa_handler = SIG_IGN;
      ::sigaction(SIGPIPE, &sa, &old);
    }
    ~IgnorePipe() { ::sigaction(SIGPIPE, &old, nullptr); }
  } ignore_pipe;
  std::size_t next = 0, done = 0;

  auto close_fd = [](int& fd) {
    if (fd >= 0) ::close(fd);
    fd = -1;
  };
  auto start = [&](Worker& w) {
    int down[2], up[2];
    if (::pipe(down) != 0 || ::pipe(up) != 0) throw std::runtime_error(std::string("pipe failed: ") + std::strerror(errno));
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
    if (pid == 0) {
      for (Worker& o : workers) {  // the other workers' pipes: a copy held here would keep them from seeing EOF
        if (o.to >= 0) ::close(o.to);
        if (o.from >= 0) ::close(o.from);
      }
      ::close(down[1]);
      ::close(up[0]);
      worker_loop(spec, scenario_text, runs, runs_dir, opt.csv, down[0], up[1]);
    }
    ::close(down[0]);
    ::close(up[1]);
    w.pid = pid;
    w.to = down[1];
    w.from = up[0];
    w.current.reset();
  };
  auto assign = [&](Worker& w) {
    if (next >= todo.size()) {
      close_fd(w.to);  // nothing left: the worker reads EOF and exits
      return;
    }
    const std::size_t p = todo[next++];
    const fs::path dir = runs_dir / runs[p].id;
    fs::create_directories(dir);
    std::error_code ec;
    fs::remove(dir / "error.txt", ec);  // a retried run starts clean
    if (w.pid < 0) start(w);
    w.current = p;
    const std::uint64_t pos = p;
    if (!io::write_all(w.to, &pos, sizeof pos)) close_fd(w.to);  // it died: reaped below, the run recorded as failed
  };
  auto finish = [&](std::size_t p, const std::string& why_if_missing) {
    ++done;
    ++rep.ran;
    const RunSpec& r = runs[p];
    const fs::path dir = runs_dir / r.id;
    if (!run_complete(out, r.id)) {
      ++rep.failed;
      std::error_code ec;
      if (!fs::exists(dir / "error.txt", ec) && !record_error(dir, why_if_missing))
        std::cerr << "tractionlab sweep: run " << r.id << ": " << why_if_missing << " (and cannot write "
                  << (dir / "error.txt").string() << ")\n";
    }
    if (opt.progress) opt.progress(done, todo.size(), rep.failed, r.id);
  };

  for (Worker& w : workers) assign(w);
  for (;;) {
    std::vector<pollfd> fds;
    std::vector<Worker*> who;
    for (Worker& w : workers)
      if (w.from >= 0) {
        fds.push_back(pollfd{w.from, POLLIN, 0});
        who.push_back(&w);
      }
    if (fds.empty()) break;
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("poll failed: ") + std::strerror(errno));
    }
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Worker& w = *who[i];
      unsigned char code = 0;
      if (read_all(w.from, &code, 1)) {
        if (w.current) finish(*w.current, "exit status " + std::to_string(code) + " without a summary");
        w.current.reset();
        assign(w);
        continue;
      }
      // EOF: the worker exited (no runs left) or died in the middle of a run.
      close_fd(w.from);
      close_fd(w.to);
      int st = 0;
      while (::waitpid(w.pid, &st, 0) < 0 && errno == EINTR) {
      }
      w.pid = -1;
      if (w.current) {
        const std::size_t p = *w.current;
        w.current.reset();
        finish(p, WIFSIGNALED(st) ? std::string("terminated by signal ") + std::to_string(WTERMSIG(st)) + " (" +
                                        signal_name(WTERMSIG(st)) + ")"
                                  : "exit status " + std::to_string(WEXITSTATUS(st)) + " without a summary");
        assign(w);  // a new worker for what is left
      }
    }
  }
  return rep;
}

Manifest read_manifest(const std::string& dir) {
  const fs::path p = fs::path(dir) / "manifest.json";
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) throw SweepError(p.string() + ": no manifest (expected a folder written by tractionlab sweep)");
  Manifest m;
  m.text = io::read_file(p.string());
  try {
    const YAML::Node root = YAML::Load(m.text);
    for (const auto& c : root["columns"]) m.columns.push_back(c.as<std::string>());
    for (const auto& g : root["grid"]) m.grid_keys.push_back(g["key"].as<std::string>());
    for (const auto& v : root["vary"]) m.vary_keys.push_back(v["key"].as<std::string>());
    m.compare = root["compare"].as<bool>();
    for (const auto& r : root["runs"]) {
      RunSpec rs;
      rs.id = r["id"].as<std::string>();
      rs.seed = r["seed"].as<std::uint64_t>();
      for (const auto& c : m.columns) rs.values.push_back({c, r["values"][c].as<std::string>()});
      m.runs.push_back(std::move(rs));
    }
  } catch (const YAML::Exception& e) {
    throw SweepError(p.string() + ": not a sweep manifest (" + e.msg + ")");
  }
  std::sort(m.runs.begin(), m.runs.end(), [](const RunSpec& x, const RunSpec& y) { return x.id < y.id; });
  return m;
}

std::vector<MergedRow> collect(const Manifest& m, const std::vector<std::string>& dirs) {
  std::vector<MergedRow> rows;
  for (const auto& r : m.runs) {
    MergedRow row;
    row.run = r;
    row.status = "missing";
    for (const auto& d : dirs) {
      const fs::path rd = fs::path(d) / "runs" / r.id;
      std::error_code ec;
      if (fs::is_regular_file(rd / "summary.json", ec)) {
        try {
          const YAML::Node s = YAML::Load(io::read_file((rd / "summary.json").string()));
          row.status = s["status"].as<std::string>();
          if (s["message"]) row.error = one_line(s["message"].as<std::string>());
          for (const auto& c : s["expectations"]) {
            if (c["pass"].as<bool>()) continue;
            auto txt = [](const YAML::Node& v) { return v.IsNull() ? std::string("null") : v.Scalar(); };
            row.error += (row.error.empty() ? "" : "; ") + std::string("expectation failed: ") + c["metric"].Scalar() +
                         " = " + txt(c["value"]) + ", bound [" + txt(c["min"]) + ", " + txt(c["max"]) + "]";
          }
          for (const auto& name : metric_names()) {
            const YAML::Node v = s[name];
            row.metrics[name] = (!v || v.IsNull()) ? "" : v.Scalar();
          }
        } catch (const YAML::Exception& e) {
          row.status = "error";
          row.error = (rd / "summary.json").string() + ": unreadable (" + e.msg + ")";
        } catch (const io::IoError& e) {
          row.status = "error";
          row.error = e.what();
        }
        break;
      }
      if (fs::is_regular_file(rd / "error.txt", ec)) {
        row.status = "error";
        try {
          row.error = one_line(io::read_file((rd / "error.txt").string()));
        } catch (const io::IoError& e) {
          row.error = e.what();
        }
        break;
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string sweep_csv(const Manifest& m, const std::vector<MergedRow>& rows) {
  std::string o = "id,seed";
  for (const auto& c : m.columns) o += "," + csv_field(c);
  o += ",status,error";
  for (const auto& name : metric_names()) o += "," + name;
  o += "\n";
  for (const auto& r : rows) {
    o += csv_field(r.run.id) + "," + std::to_string(r.run.seed);
    for (const auto& [k, v] : r.run.values) o += "," + csv_field(v);
    o += "," + r.status + "," + csv_field(r.error);
    for (const auto& name : metric_names()) {
      auto it = r.metrics.find(name);
      o += "," + (it == r.metrics.end() ? std::string() : it->second);
    }
    o += "\n";
  }
  return o;
}

namespace {

std::string value_of(const MergedRow& r, const std::string& col) {
  for (const auto& [k, v] : r.run.values)
    if (k == col) return v;
  return "";
}

// Sorted distinct values of a column, numerically when all are numbers.
std::vector<std::string> levels(const std::vector<MergedRow>& rows, const std::string& col) {
  std::vector<std::string> v;
  for (const auto& r : rows) {
    const std::string x = value_of(r, col);
    if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
  }
  bool numeric = std::all_of(v.begin(), v.end(), [](const std::string& s) { return to_number(s).has_value(); });
  if (numeric) std::sort(v.begin(), v.end(), [](const std::string& a, const std::string& b) { return *to_number(a) < *to_number(b); });
  return v;
}

}  // namespace

std::vector<std::string> write_sweep_plots(const Manifest& m, const std::vector<MergedRow>& rows,
                                           const std::string& plots_dir, const std::vector<std::string>& metrics) {
  const fs::path pd(plots_dir);
  fs::create_directories(pd);
  const std::vector<std::string> arms = m.compare ? std::vector<std::string>{"on", "off"} : std::vector<std::string>{""};
  auto arm_ok = [&](const MergedRow& r, const std::string& arm) { return arm.empty() || value_of(r, "arm") == arm; };
  auto metric_of = [](const MergedRow& r, const std::string& name) -> std::optional<double> {
    auto it = r.metrics.find(name);
    return it == r.metrics.end() ? std::nullopt : to_number(it->second);
  };
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size 1200,480 font 'DejaVu Sans,10'\nset datafile missing 'NaN'\n";
  std::vector<std::string> files;
  auto num = [](std::optional<double> v) { return v ? shortest(*v) : std::string("NaN"); };

  for (const auto& metric : metrics) {
    if (std::none_of(rows.begin(), rows.end(), [&](const MergedRow& r) { return metric_of(r, metric).has_value(); }))
      continue;  // null everywhere (say, no run stopped): nothing to draw
    // Mean of the metric over the rows matching pred.
    auto mean = [&](auto pred) -> std::optional<double> {
      double s = 0;
      int n = 0;
      for (const auto& r : rows)
        if (pred(r))
          if (auto v = metric_of(r, metric)) s += *v, ++n;
      if (!n) return std::nullopt;
      return s / n;
    };
    if (m.grid_keys.size() >= 2) {
      const std::string kx = m.grid_keys[0], ky = m.grid_keys[1];
      const auto lx = levels(rows, kx), ly = levels(rows, ky);
      std::ostringstream dat;
      double lo = INFINITY, hi = -INFINITY, dmax = 0.0;
      for (std::size_t j = 0; j < ly.size(); ++j) {
        for (std::size_t i = 0; i < lx.size(); ++i) {
          dat << i << " " << j;
          std::vector<std::optional<double>> vals;
          for (const auto& arm : arms) {
            vals.push_back(mean([&](const MergedRow& r) { return arm_ok(r, arm) && value_of(r, kx) == lx[i] && value_of(r, ky) == ly[j]; }));
            if (vals.back()) lo = std::min(lo, *vals.back()), hi = std::max(hi, *vals.back());
            dat << " " << num(vals.back());
          }
          if (m.compare) {
            const auto d = vals[0] && vals[1] ? std::optional<double>(*vals[0] - *vals[1]) : std::nullopt;
            if (d) dmax = std::max(dmax, std::abs(*d));
            dat << " " << num(d);
          }
          dat << "\n";
        }
        dat << "\n";
      }
      const std::string base = "heatmap_" + metric;
      io::write_file_atomic((pd / (base + ".dat")).string(), dat.str(), io::Writers::Shared);
      std::string xt, yt;
      for (std::size_t i = 0; i < lx.size(); ++i) xt += (i ? ", " : "") + gp_quote(lx[i]) + " " + std::to_string(i);
      for (std::size_t j = 0; j < ly.size(); ++j) yt += (j ? ", " : "") + gp_quote(ly[j]) + " " + std::to_string(j);
      const std::string df = gp_quote((pd / (base + ".dat")).string());
      gp << "set output " << gp_quote((pd / (base + ".png")).string()) << "\nreset\n";
      gp << "set xtics (" << xt << ") rotate by 45 right\nset ytics (" << yt << ")\nset xlabel " << gp_quote(kx)
         << "\nset ylabel " << gp_quote(ky) << "\nset palette rgbformulae 33,13,10\n";
      gp << "set xrange [-0.5:" << lx.size() << "-0.5]\nset yrange [-0.5:" << ly.size() << "-0.5]\n";
      gp << "set multiplot layout 1," << (m.compare ? 3 : 1) << " title " << gp_quote(metric + " over " + kx + " x " + ky + " (mean over the other axes)") << "\n";
      for (std::size_t a = 0; a < arms.size(); ++a) {
        if (std::isfinite(lo)) gp << "set cbrange [" << shortest(lo) << ":" << shortest(hi == lo ? hi + 1 : hi) << "]\n";
        gp << "set title " << gp_quote(m.compare ? (arms[a] == "on" ? "ABS on (as written)" : "ABS off (controller none)") : metric) << "\n";
        gp << "plot " << df << " u 1:2:" << 3 + a << " w image notitle, " << df << " u 1:2:(sprintf('%.3g', $" << 3 + a
           << ")) w labels font ',8' notitle\n";
      }
      if (m.compare) {
        gp << "set cbrange [" << shortest(-std::max(dmax, 1e-12)) << ":" << shortest(std::max(dmax, 1e-12))
           << "]\nset palette defined (-1 'blue', 0 'white', 1 'red')\nset title 'on - off'\n";
        gp << "plot " << df << " u 1:2:5 w image notitle, " << df << " u 1:2:(sprintf('%.3g', $5)) w labels font ',8' notitle\n";
      }
      gp << "unset multiplot\n";
      files.push_back(base + ".png");
    } else if (m.grid_keys.size() == 1) {
      const std::string kx = m.grid_keys[0];
      const auto lx = levels(rows, kx);
      std::ostringstream dat;
      for (std::size_t i = 0; i < lx.size(); ++i) {
        dat << i;
        for (const auto& arm : arms) dat << " " << num(mean([&](const MergedRow& r) { return arm_ok(r, arm) && value_of(r, kx) == lx[i]; }));
        dat << "\n";
      }
      const std::string base = "line_" + metric;
      io::write_file_atomic((pd / (base + ".dat")).string(), dat.str(), io::Writers::Shared);
      std::string xt;
      for (std::size_t i = 0; i < lx.size(); ++i) xt += (i ? ", " : "") + gp_quote(lx[i]) + " " + std::to_string(i);
      const std::string df = gp_quote((pd / (base + ".dat")).string());
      gp << "set output " << gp_quote((pd / (base + ".png")).string()) << "\nreset\nset grid\n";
      gp << "set xtics (" << xt << ")\nset xlabel " << gp_quote(kx) << "\nset ylabel " << gp_quote(metric) << "\n";
      gp << "plot ";
      for (std::size_t a = 0; a < arms.size(); ++a)
        gp << (a ? ", " : "") << df << " u 1:" << 2 + a << " w lp lw 2 t "
           << gp_quote(m.compare ? (arms[a] == "on" ? "ABS on" : "ABS off") : metric);
      gp << "\n";
      files.push_back(base + ".png");
    }
    if (!m.vary_keys.empty()) {
      // Histogram of the Monte Carlo samples, one bar set per arm, common bins.
      double lo = INFINITY, hi = -INFINITY;
      std::size_t n = 0;
      for (const auto& r : rows)
        if (auto v = metric_of(r, metric)) lo = std::min(lo, *v), hi = std::max(hi, *v), ++n;
      const std::size_t bins = std::clamp<std::size_t>(static_cast<std::size_t>(2.0 * std::sqrt(static_cast<double>(n / arms.size()))), 8, 40);
      const double w = hi > lo ? (hi - lo) / static_cast<double>(bins) : 1.0;
      std::vector<std::vector<long>> count(arms.size(), std::vector<long>(bins, 0));
      for (const auto& r : rows)
        for (std::size_t a = 0; a < arms.size(); ++a)
          if (arm_ok(r, arms[a]))
            if (auto v = metric_of(r, metric))
              ++count[a][std::min(bins - 1, static_cast<std::size_t>((*v - lo) / w))];
      std::ostringstream dat;
      for (std::size_t b = 0; b < bins; ++b) {
        dat << shortest(lo + (static_cast<double>(b) + 0.5) * w);
        for (std::size_t a = 0; a < arms.size(); ++a) dat << " " << count[a][b];
        dat << "\n";
      }
      const std::string base = "hist_" + metric;
      io::write_file_atomic((pd / (base + ".dat")).string(), dat.str(), io::Writers::Shared);
      const std::string df = gp_quote((pd / (base + ".dat")).string());
      gp << "set output " << gp_quote((pd / (base + ".png")).string()) << "\nreset\nset grid\nset style fill transparent solid 0.5\n";
      gp << "set xlabel " << gp_quote(metric) << "\nset ylabel 'runs'\nset boxwidth " << shortest(w) << "\n";
      gp << "set title " << gp_quote(metric + ": " + std::to_string(n / arms.size()) + " samples over " + [&] {
        std::string s;
        for (const auto& k : m.vary_keys) s += (s.empty() ? "" : ", ") + k;
        return s;
      }()) << "\nplot ";
      for (std::size_t a = 0; a < arms.size(); ++a)
        gp << (a ? ", " : "") << df << " u 1:" << 2 + a << " w boxes t "
           << gp_quote(m.compare ? (arms[a] == "on" ? "ABS on" : "ABS off") : metric);
      gp << "\n";
      files.push_back(base + ".png");
    }
  }
  gp << "unset output\n";
  if (files.empty()) return files;
  report::run_gnuplot(pd.string(), "sweep.gp", gp.str(), io::Writers::Shared);
  return files;
}

}  // namespace tl::sweep
