#include "tractionlab/study/sweep_exec.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>

#include <yaml-cpp/yaml.h>

#include "sweep_text.hpp"
#include "tractionlab/io/read_file.hpp"
#include "tractionlab/run/output_folder.hpp"
#include "tractionlab/io/atomic_file.hpp"
#include "tractionlab/study/execute_run.hpp"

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

// The status byte a worker answers for a run that threw (its error in error.txt).
constexpr int kRunThrew = 4;
// ... and for a run whose folder another process is writing (a task resubmitted
// while the first still runs): that process owns the folder, nothing is recorded.
constexpr int kRunBusy = 5;

// One run inside a worker process: the scenario with the run's overrides, its
// folder written by execute_run (summary.json last, so a complete run is one with
// a summary). Returns the run's status code (kRunThrew: an exception, recorded in
// error.txt; if even that cannot be written, the sweep records the status).
int run_one(const SweepSpec& spec, const std::string& text, const RunSpec& run, const fs::path& dir, bool csv) {
  try {
    std::vector<Override> ov = spec.sets;
    for (auto& o : run.overrides()) ov.push_back(o);
    const Scenario sc = load_scenario_text(text, spec.file, ov);
    return static_cast<int>(execute_run(sc, dir.string(), csv, run.id).status);
  } catch (const FolderBusy&) {
    return kRunBusy;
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
  auto finish = [&](std::size_t p, const std::string& why_if_missing, bool busy = false) {
    ++done;
    const RunSpec& r = runs[p];
    const fs::path dir = runs_dir / r.id;
    if (busy) ++rep.busy;
    else ++rep.ran;
    if (!busy && !run_complete(out, r.id)) {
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
        if (w.current) finish(*w.current, "exit status " + std::to_string(code) + " without a summary", code == kRunBusy);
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

}  // namespace tl::sweep
