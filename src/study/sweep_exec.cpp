#include "tractionlab/study/sweep_exec.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <optional>

#include <yaml-cpp/yaml.h>

#include "sweep_text.hpp"
#include "tractionlab/io/read_file.hpp"
#include "tractionlab/run/output_folder.hpp"
#include "tractionlab/sim/simulation.hpp"
#include "tractionlab/io/atomic_file.hpp"
#include "tractionlab/run/output_estimate.hpp"
#include "tractionlab/study/execute_run.hpp"
#include "tractionlab/study/sweep_merge.hpp"

namespace fs = std::filesystem;

namespace tl::sweep {

using detail::one_line;

namespace {

const char* signal_name(int sig) {
  const char* n = strsignal(sig);
  return n ? n : "unknown signal";
}

}  // namespace

bool run_complete(const std::string& out, const std::string& id) {
  const fs::path p = fs::path(out) / "runs" / id / "summary.json";
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return false;
  // The marker of this run: it parses, and names this run and a status (a 0-byte or
  // torn file, or another run's, is not done: the run is redone).
  try {
    const YAML::Node s = YAML::Load(io::read_file(p.string()));
    return s.IsMap() && s["run"] && s["run"].IsScalar() && s["run"].Scalar() == id && s["status"] && s["status"].IsScalar();
  } catch (const std::exception&) {
    return false;
  }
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

// The codes a worker answers with (a run's own status is its RunStatus: 0, 1, 3).
constexpr unsigned char kRunThrew = 4;  // an exception (folders: in error.txt; sqlite: in the payload)
// ... a run whose folder another process is writing (a task resubmitted while the
// first still runs): that process owns the folder, nothing is recorded.
constexpr unsigned char kRunBusy = 5;
constexpr unsigned char kValid = 6;     // check: the scenario loads (payload: the output estimate, a double)
constexpr unsigned char kInvalid = 7;   // check: bad input (payload: the message)
constexpr unsigned char kDone = 8;      // already complete (folders: a valid summary.json)
constexpr unsigned char kInternal = 9;  // check: anything else thrown (payload: the message)

constexpr std::uint64_t kCheckBit = 1ULL << 63;

// A SQLite row costs about this much in the shard's database (measured: docs/campaigns.md).
constexpr double kStoreRowBytes = 600.0;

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

bool send_reply(int fd, unsigned char code, const std::string& payload) {
  std::string frame(1 + sizeof(std::uint32_t), '\0');
  frame[0] = static_cast<char>(code);
  const auto n = static_cast<std::uint32_t>(payload.size());
  std::memcpy(&frame[1], &n, sizeof n);
  frame += payload;
  return io::write_all(fd, frame.data(), frame.size());
}

// A worker writes one reply and then waits for its next position: the pipe holds at
// most this one frame, so a read of up to a buffer's size takes its head and (a
// run's result is a few hundred bytes) its payload in one system call.
bool read_reply(int fd, unsigned char& code, std::string& payload) {
  constexpr std::size_t kHead = 1 + sizeof(std::uint32_t);
  char buf[4096];
  std::size_t got = 0;
  while (got < kHead) {
    const ssize_t r = ::read(fd, buf + got, sizeof buf - got);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    got += static_cast<std::size_t>(r);
  }
  code = static_cast<unsigned char>(buf[0]);
  std::uint32_t n = 0;
  std::memcpy(&n, buf + 1, sizeof n);
  const std::size_t have = std::min<std::size_t>(got - kHead, n);
  payload.assign(buf + kHead, have);
  if (have == n) return true;
  payload.resize(n);
  return read_all(fd, payload.data() + have, n - have);
}

// TL_SWEEP_CPU_LOG=FILE (a benchmark's hook: bench/sweep_overhead_paired.py,
// docs/campaigns.md): each worker appends one line to FILE when it ends, with the CPU
// time (this process's clock) it spent in the physics of its runs (Simulation, run,
// studies: what tl_sweep_overhead times as "physics"), in their loads, and its own user
// and system time (getrusage), so that the sweep's overhead beyond the physics is
// measured against the physics of the same binary, in the same processes and minute.
// Unset (the default): nothing is timed or written.
struct CpuLog {
  bool on = false;
  std::size_t checks = 0, runs = 0;
  double physics_s = 0.0, load_s = 0.0;
};
CpuLog& cpu_log() {
  static CpuLog log;
  return log;
}
double cpu_now() {
  timespec ts{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
void write_cpu_log() {
  const CpuLog& l = cpu_log();
  const char* path = std::getenv("TL_SWEEP_CPU_LOG");
  if (!l.on || !path || !*path) return;
  rusage ru{};
  ::getrusage(RUSAGE_SELF, &ru);
  char line[320];
  const int n = std::snprintf(line, sizeof line,
                              "worker %ld checks %zu runs %zu physics_s %.6f load_s %.6f user_s %.6f sys_s %.6f minflt %ld nvcsw %ld nivcsw %ld\n",
                              static_cast<long>(::getpid()), l.checks, l.runs, l.physics_s, l.load_s,
                              static_cast<double>(ru.ru_utime.tv_sec) + 1e-6 * static_cast<double>(ru.ru_utime.tv_usec),
                              static_cast<double>(ru.ru_stime.tv_sec) + 1e-6 * static_cast<double>(ru.ru_stime.tv_usec),
                              ru.ru_minflt, ru.ru_nvcsw, ru.ru_nivcsw);
  const int fd = ::open(path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0 || n <= 0) return;
  (void)io::write_all(fd, line, static_cast<std::size_t>(std::min<int>(n, static_cast<int>(sizeof line) - 1)));
  ::close(fd);
}

struct WorkerContext {
  const SweepSpec& spec;
  ParsedScenario parsed;  // the text parsed once (before the workers are forked): a load clones it
  const Expansion& expansion;
  fs::path out, runs_dir;
  bool csv;
  StoreKind store;
};

const std::vector<Override>& run_overrides(const WorkerContext& c, const RunSpec& run) {
  thread_local std::vector<Override> ov;  // reused: a worker loads a run after another
  ov.assign(c.spec.sets.begin(), c.spec.sets.end());
  for (auto& o : run.overrides()) ov.push_back(std::move(o));
  return ov;
}

// The run's scenario. The worker's first run is loaded and kept as the reference; a
// run whose overrides change only numbers that one check decides (known_valid) is
// then the reference's scenario with the new numbers, without a load
// (ParsedScenario::check_load, docs/campaigns.md: "The run without a load").
Scenario load_run(const WorkerContext& c, const RunSpec& run) { return c.parsed.check_load(run_overrides(c, run)); }

// Check one run in the worker: its scenario loads and validates; what it may write.
// A run whose overrides change only numbers from the run checked before, each of a
// key one simple check decides (ParsedScenario::known_valid), is valid without a
// load; its estimate is the store's row (sqlite without --csv: no file of its own).
// Any other run is loaded (its message, where it fails, is the load's).
std::pair<unsigned char, std::string> check_one(const WorkerContext& c, const RunSpec& run) {
  if (c.store == StoreKind::Folders && run_complete(c.out.string(), run.id)) return {kDone, ""};
  try {
    const std::vector<Override>& ov = run_overrides(c, run);
    const bool row_only = c.store == StoreKind::Sqlite && !c.csv;
    if (row_only && c.parsed.known_valid(ov)) {
      std::string p(sizeof kStoreRowBytes, '\0');
      std::memcpy(p.data(), &kStoreRowBytes, sizeof kStoreRowBytes);
      return {kValid, p};
    }
    const Scenario sc = c.parsed.check_load(ov);
    double bytes = 0.0;
    if (c.store == StoreKind::Folders) bytes = run_output_bytes(sc, c.csv);
    else bytes = kStoreRowBytes + (c.csv ? csv_rows(sc) * static_cast<double>(csv_columns(sc)) * kCsvBytesPerField : 0.0);
    std::string p(sizeof bytes, '\0');
    std::memcpy(p.data(), &bytes, sizeof bytes);
    return {kValid, p};
  } catch (const ScenarioError& e) {
    return {kInvalid, "sweep run " + run.id + ": " + e.what()};
  } catch (const std::exception& e) {
    return {kInternal, "sweep run " + run.id + ": " + e.what()};
  }
}

// One run in the worker. Folders: the run's folder written by execute_run
// (summary.json last, so a complete run is one with a summary; an exception in
// error.txt). Sqlite: the result is the payload (the parent records it); the
// time series, with --csv, still into the run's folder.
std::pair<unsigned char, std::string> run_one(const WorkerContext& c, const RunSpec& run) {
  const fs::path dir = c.runs_dir / run.id;
  if (c.store == StoreKind::Folders) {
    if (run_complete(c.out.string(), run.id)) return {kDone, ""};
    std::error_code ec;
    fs::remove(dir / "error.txt", ec);  // a retried run starts clean
    try {
      const Scenario sc = load_run(c, run);
      return {static_cast<unsigned char>(execute_run(sc, dir.string(), c.csv, run.id).status), ""};
    } catch (const FolderBusy&) {
      return {kRunBusy, ""};
    } catch (const std::exception& e) {
      record_error(dir, one_line(e.what()));
    } catch (...) {
      record_error(dir, "unknown exception");
    }
    return {kRunThrew, ""};
  }
  StoredResult err;
  err.status = "error";
  try {
    CpuLog& log = cpu_log();
    const double t0 = log.on ? cpu_now() : 0.0;
    const Scenario sc = load_run(c, run);
    const double t1 = log.on ? cpu_now() : 0.0;
    RunResult r;
    if (c.csv) {
      r = execute_run(sc, dir.string(), true, run.id);
    } else {
      Simulation sim(sc, nullptr);
      sim.run();
      r = complete_result(sim);
    }
    if (log.on) {
      log.load_s += t1 - t0;
      log.physics_s += cpu_now() - t1;
      ++log.runs;
    }
    return {static_cast<unsigned char>(r.status), encode_result(stored_result(r))};
  } catch (const std::exception& e) {
    err.error = one_line(e.what());
  } catch (...) {
    err.error = "unknown exception";
  }
  return {kRunThrew, encode_result(err)};
}

// A worker: a process forked from the sweep that checks or runs one run after
// another, the positions handed to it over a pipe, each answered with a code and
// a payload. A run that crashes takes its worker with it and no other run; the
// sweep starts another worker. (A process a run cost ~10 ms of fork, page faults
// and symbol binding on this machine, ten times the paper scenario's physics.)
[[noreturn]] void worker_loop(const WorkerContext& c, int in, int out) {
  cpu_log().on = std::getenv("TL_SWEEP_CPU_LOG") != nullptr;
  for (;;) {
    std::uint64_t word = 0;
    if (!read_all(in, &word, sizeof word)) {  // the sweep is done (or gone)
      write_cpu_log();
      ::_exit(0);
    }
    const RunSpec r = c.expansion.at(static_cast<std::size_t>(word & ~kCheckBit));
    if (word & kCheckBit) ++cpu_log().checks;
    const auto [code, payload] = (word & kCheckBit) ? check_one(c, r) : run_one(c, r);
    std::cout.flush();
    if (!send_reply(out, code, payload)) ::_exit(0);
  }
}

struct Worker {
  pid_t pid = -1;
  int to = -1, from = -1;              // the parent's ends of the two pipes
  std::optional<std::size_t> current;  // the position it is working on
};

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

}  // namespace

struct Executor::Impl {
  WorkerContext ctx;
  Shard shard;
  ExecOptions opt;
  std::vector<Worker> workers;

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

  void start(Worker& w) {
    int down[2], up[2];
    if (::pipe(down) != 0) throw std::runtime_error(std::string("pipe failed: ") + std::strerror(errno));
    if (::pipe(up) != 0) {
      ::close(down[0]), ::close(down[1]);
      throw std::runtime_error(std::string("pipe failed: ") + std::strerror(errno));
    }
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
      worker_loop(ctx, down[0], up[1]);
    }
    ::close(down[0]);
    ::close(up[1]);
    w.pid = pid;
    w.to = down[1];
    w.from = up[0];
    w.current.reset();
  }

  void reap(Worker& w, int& status) {
    close_fd(w.from);
    close_fd(w.to);
    status = 0;
    if (w.pid > 0)
      while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
      }
    w.pid = -1;
  }

  // Hand positions from next() (an optional position) to the workers, each reply to
  // reply(pos, code, payload), each worker's death in the middle of pos to died(pos,
  // why); until next() has nothing and no worker is busy. stop(): hand out no more.
  template <class Next, class Reply, class Died>
  void pump(std::uint64_t flag, Next next, Reply reply, Died died, const std::function<bool()>& stop) {
    auto assign = [&](Worker& w) {
      if (stop()) return;
      const std::optional<std::size_t> p = next();
      if (!p) return;
      if (w.pid < 0) start(w);
      w.current = *p;
      const std::uint64_t word = *p | flag;
      if (!io::write_all(w.to, &word, sizeof word)) close_fd(w.to);  // it died: reaped below
    };
    for (Worker& w : workers) assign(w);
    for (;;) {
      std::vector<pollfd> fds;
      std::vector<Worker*> who;
      for (Worker& w : workers)
        if (w.from >= 0 && w.current) {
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
        std::string payload;
        if (read_reply(w.from, code, payload)) {
          const std::size_t p = *w.current;
          w.current.reset();
          reply(p, code, payload);
          assign(w);
          continue;
        }
        // EOF: the worker died in the middle of its position.
        int st = 0;
        reap(w, st);
        const std::size_t p = *w.current;
        w.current.reset();
        died(p, WIFSIGNALED(st) ? std::string("terminated by signal ") + std::to_string(WTERMSIG(st)) + " (" +
                                      signal_name(WTERMSIG(st)) + ")"
                                : "exit status " + std::to_string(WEXITSTATUS(st)) + " without a summary");
        assign(w);  // a new worker for what is left
      }
    }
  }

  // The positions of the shard, one after another, skipping those the store holds.
  struct Positions {
    std::size_t next, stride, end;
  };
  std::optional<std::size_t> next_position(Positions& it, ShardStore* store) {
    while (it.next < it.end) {
      const std::size_t p = it.next;
      it.next += it.stride;
      if (store && store->done(p)) continue;
      return p;
    }
    return std::nullopt;
  }
  Positions positions() const {
    return {static_cast<std::size_t>(shard.index), static_cast<std::size_t>(shard.count), ctx.expansion.size()};
  }
  std::size_t skipped_by_store = 0;
};

Executor::Executor(const SweepSpec& spec, const std::string& scenario_text, const Expansion& expansion, const Shard& shard,
                   const std::string& out, const ExecOptions& opt)
    : impl_(new Impl{WorkerContext{spec, ParsedScenario(scenario_text, spec.file), expansion, fs::path(out), fs::path(out) / "runs", opt.csv, opt.store},
                     shard, opt, {}, {}}) {
  const std::size_t in_shard =
      expansion.size() > static_cast<std::size_t>(shard.index)
          ? (expansion.size() - static_cast<std::size_t>(shard.index) + static_cast<std::size_t>(shard.count) - 1) /
                static_cast<std::size_t>(shard.count)
          : 0;
  impl_->workers.resize(std::min(static_cast<std::size_t>(std::max(1, opt.jobs)), std::max<std::size_t>(in_shard, 1)));
}

Executor::~Executor() {
  for (Worker& w : impl_->workers) close_fd(w.to);  // EOF: each worker exits after what it is doing
  for (Worker& w : impl_->workers) {
    int st = 0;
    impl_->reap(w, st);
  }
}

CheckReport Executor::check(ShardStore* store) {
  CheckReport rep;
  Impl& m = *impl_;
  auto it = m.positions();
  const std::size_t shard_runs = it.end > it.next ? (it.end - it.next + it.stride - 1) / it.stride : 0;
  std::optional<std::pair<std::size_t, std::string>> bad, internal;
  m.pump(
      kCheckBit, [&] { return m.next_position(it, store); },
      [&](std::size_t p, unsigned char code, const std::string& payload) {
        if (code == kDone) {
          ++rep.done;
        } else if (code == kValid && payload.size() == sizeof(double)) {
          double b = 0.0;
          std::memcpy(&b, payload.data(), sizeof b);
          rep.bytes += b;
          ++rep.todo;
        } else if (code == kInvalid) {
          if (!bad || p < bad->first) bad = {p, payload};
        } else {
          if (!internal || p < internal->first) internal = {p, code == kInternal ? payload : "unexpected answer from a worker"};
        }
      },
      [&](std::size_t p, const std::string& why) {
        if (!internal || p < internal->first) internal = {p, "checking sweep run " + m.ctx.expansion.at(p).id + ": the worker was " + why};
      },
      [&] { return bad.has_value() || internal.has_value(); });
  if (bad && (!internal || bad->first < internal->first)) throw SweepError(bad->second);
  if (internal) throw std::runtime_error(internal->second);
  rep.done = shard_runs - rep.todo;  // folders: kDone answers; sqlite: held by the store
  return rep;
}

ExecReport Executor::run(ShardStore* store) {
  ExecReport rep;
  Impl& m = *impl_;
  if (m.ctx.store == StoreKind::Sqlite && !store) throw std::logic_error("Executor::run: the sqlite store needs its database");
  fs::create_directories(m.ctx.runs_dir.parent_path());
  if (m.ctx.store == StoreKind::Folders || m.opt.csv) fs::create_directories(m.ctx.runs_dir);
  auto it = m.positions();
  const std::size_t shard_runs = it.end > it.next ? (it.end - it.next + it.stride - 1) / it.stride : 0;
  std::size_t handed = 0, done = 0;
  auto next = [&]() -> std::optional<std::size_t> {
    auto p = m.next_position(it, m.ctx.store == StoreKind::Sqlite ? store : nullptr);
    if (p) {
      ++handed;
      if (m.ctx.store == StoreKind::Folders) fs::create_directories(m.ctx.runs_dir / m.ctx.expansion.at(*p).id);
    }
    return p;
  };
  // Runs the store already holds are counted as skipped at the end (sqlite).
  std::size_t total_hint = 0;
  if (m.opt.progress) {
    auto probe = m.positions();
    while (m.next_position(probe, m.ctx.store == StoreKind::Sqlite ? store : nullptr)) ++total_hint;
  }
  auto finish = [&](std::size_t p, const RunSpec& r, bool failed_now, bool skipped, bool busy) {
    ++done;
    if (skipped) ++rep.skipped;
    else if (busy) ++rep.busy;
    else ++rep.ran;
    if (failed_now) ++rep.failed;
    (void)p;
    if (m.opt.progress) m.opt.progress(done, total_hint, rep.failed, r.id);
  };
  m.pump(
      0, next,
      [&](std::size_t p, unsigned char code, const std::string& payload) {
        const RunSpec r = m.ctx.expansion.at(p);
        if (m.ctx.store == StoreKind::Sqlite) {
          StoredResult res;
          try {
            res = decode_result(payload);
          } catch (const std::exception& e) {
            res = StoredResult{"error", std::string("exit status ") + std::to_string(code) + ": " + e.what(), {}};
          }
          store->put(p, r, res);
          finish(p, r, res.status == "error", false, false);
          return;
        }
        if (code == kDone) return finish(p, r, false, true, false);
        if (code == kRunBusy) return finish(p, r, false, false, true);
        bool failed = false;
        if (!run_complete(m.ctx.out.string(), r.id)) {
          failed = true;
          const fs::path dir = m.ctx.runs_dir / r.id;
          const std::string why = "exit status " + std::to_string(code) + " without a summary";
          std::error_code ec;
          if (!fs::exists(dir / "error.txt", ec) && !record_error(dir, why))
            std::cerr << "tractionlab sweep: run " << r.id << ": " << why << " (and cannot write " << (dir / "error.txt").string() << ")\n";
        }
        finish(p, r, failed, false, false);
      },
      [&](std::size_t p, const std::string& why) {
        const RunSpec r = m.ctx.expansion.at(p);
        if (m.ctx.store == StoreKind::Sqlite) {
          store->put(p, r, StoredResult{"error", why, {}});
        } else {
          const fs::path dir = m.ctx.runs_dir / r.id;
          std::error_code ec;
          if (!fs::exists(dir / "error.txt", ec) && !record_error(dir, why))
            std::cerr << "tractionlab sweep: run " << r.id << ": " << why << " (and cannot write " << (dir / "error.txt").string() << ")\n";
        }
        finish(p, r, true, false, false);
      },
      [] { return false; });
  if (m.ctx.store == StoreKind::Sqlite) rep.skipped += shard_runs - handed;
  return rep;
}

}  // namespace tl::sweep
