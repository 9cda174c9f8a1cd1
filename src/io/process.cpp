#include "tractionlab/io/process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string_view>

extern char** environ;

namespace tl::io {

bool find_program(const std::string& name) {
  if (name.empty()) return false;
  auto executable = [](const std::string& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
  };
  if (name.find('/') != std::string::npos) return executable(name);
  const char* env = std::getenv("PATH");
  const std::string_view path = env ? env : "/bin:/usr/bin";  // execvp's default
  for (std::size_t start = 0; start <= path.size();) {
    const std::size_t end = std::min(path.find(':', start), path.size());
    const std::string_view dir = path.substr(start, end - start);
    if (executable((dir.empty() ? std::string(".") : std::string(dir)) + "/" + name)) return true;
    start = end + 1;
  }
  return false;
}

namespace {

// Descriptors opened for the child, closed when the spawn is over.
struct Fds {
  std::vector<int> fds;
  ~Fds() {
    for (int fd : fds) ::close(fd);
  }
  int open(const std::string& path, int flags, const char* what) {
    const int fd = ::open(path.c_str(), flags | O_CLOEXEC, 0666);
    if (fd < 0) throw IoError(std::string("cannot open ") + what + " " + path + ": " + std::strerror(errno));
    fds.push_back(fd);
    return fd;
  }
};

}  // namespace

int run_process(const std::vector<std::string>& argv, const ProcessStreams& streams) {
  if (argv.empty()) throw IoError("run_process: no program");
  Fds fds;
  posix_spawn_file_actions_t fa;
  if (int e = ::posix_spawn_file_actions_init(&fa); e != 0)
    throw IoError("cannot start " + argv[0] + ": " + std::strerror(e));
  struct Actions {
    posix_spawn_file_actions_t* fa;
    ~Actions() { ::posix_spawn_file_actions_destroy(fa); }
  } actions{&fa};
  const int out_flags = O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW;
  if (!streams.in.empty()) ::posix_spawn_file_actions_adddup2(&fa, fds.open(streams.in, O_RDONLY, "the input"), 0);
  if (!streams.out.empty()) ::posix_spawn_file_actions_adddup2(&fa, fds.open(streams.out, out_flags, "the output"), 1);
  if (!streams.err.empty()) ::posix_spawn_file_actions_adddup2(&fa, fds.open(streams.err, out_flags, "the log"), 2);

  std::vector<char*> args;
  std::vector<std::string> copy = argv;  // posix_spawnp takes char* const[]
  for (auto& a : copy) args.push_back(a.data());
  args.push_back(nullptr);
  pid_t pid = -1;
  if (int e = ::posix_spawnp(&pid, copy[0].c_str(), &fa, nullptr, args.data(), environ); e != 0)
    throw IoError("cannot start " + argv[0] + ": " + std::strerror(e));
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0) {
    if (errno != EINTR) throw IoError("waiting for " + argv[0] + ": " + std::strerror(errno));
  }
  if (WIFEXITED(st)) return WEXITSTATUS(st);
  if (WIFSIGNALED(st)) return 128 + WTERMSIG(st);
  return 255;
}

}  // namespace tl::io
