#include "util/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace gp {

std::string ChildExit::describe() const {
  if (exited) return "exit status " + std::to_string(status);
  return std::string("killed by signal ") + std::to_string(signal) + " (" + strsignal(signal) + ")";
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const ChildOptions& options) {
  if (argv.empty()) throw std::invalid_argument("ChildProcess: empty argv");
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) env_strings.emplace_back(*e);
  for (const std::string& extra : options.env) {
    const std::string name = extra.substr(0, extra.find('=') + 1);
    for (auto it = env_strings.begin(); it != env_strings.end();) {
      it = it->compare(0, name.size(), name) == 0 ? env_strings.erase(it) : it + 1;
    }
    env_strings.push_back(extra);
  }
  std::vector<char*> env;
  for (std::string& e : env_strings) env.push_back(e.data());
  env.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!options.log_file.empty()) {
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, options.log_file.c_str(),
                                     O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (!options.capture_stdout)
      posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  }
  int pipe_fds[2] = {-1, -1};
  if (options.capture_stdout) {
    if (pipe2(pipe_fds, O_CLOEXEC) != 0)
      throw std::runtime_error("cannot start " + argv[0] + ": pipe2: " + strerror(errno));
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  }
  // The child starts with default signal dispositions and an empty mask, so a
  // launcher that blocks or ignores signals does not pass that on.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t all, none;
  sigfillset(&all);
  sigemptyset(&none);
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setsigmask(&attr, &none);
  short flags = POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK;
  if (options.own_process_group) {
    posix_spawnattr_setpgroup(&attr, 0);
    flags |= POSIX_SPAWN_SETPGROUP;
  }
  posix_spawnattr_setflags(&attr, flags);
  const int rc = posix_spawnp(&pid_, args[0], &actions, &attr, args.data(), env.data());
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  if (options.capture_stdout) {
    ::close(pipe_fds[1]);
    out_ = pipe_fds[0];
  }
  if (rc != 0) {
    pid_ = -1;
    if (out_ >= 0) ::close(out_);
    out_ = -1;
    throw std::runtime_error("cannot start " + argv[0] + ": " + strerror(rc));
  }
}

ChildProcess& ChildProcess::operator=(ChildProcess&& other) noexcept {
  if (this != &other) {
    if (started() && !exit_) stop(std::chrono::milliseconds(0));
    if (out_ >= 0) ::close(out_);
    pid_ = other.pid_;
    exit_ = std::move(other.exit_);
    out_ = other.out_;
    buffer_ = std::move(other.buffer_);
    eof_ = other.eof_;
    other.pid_ = -1;
    other.out_ = -1;
    other.exit_.reset();
  }
  return *this;
}

ChildProcess::~ChildProcess() {
  if (started() && !exit_) stop(std::chrono::milliseconds(0));
  if (out_ >= 0) ::close(out_);
}

std::optional<std::string> ChildProcess::read_line(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const size_t nl = buffer_.find('\n');
    if (nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return line;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (out_ < 0 || eof_) return std::nullopt;
    // A timeout of 0 (or one that has run out) still reads what is there.
    pollfd p{out_, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::max<int64_t>(0, left)));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return std::nullopt;
    char chunk[4096];
    const ssize_t n = ::read(out_, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      eof_ = true;
      continue;
    }
    buffer_.append(chunk, static_cast<size_t>(n));
  }
}

std::optional<std::string> ChildProcess::wait_for_line(const std::string& prefix,
                                                       std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    auto line = read_line(left);
    if (!line) return std::nullopt;
    if (line->rfind(prefix, 0) == 0) return line;
  }
}

bool ChildProcess::reap(int options) {
  if (exit_) return true;
  int status = 0;
  pid_t r;
  do {
    r = ::waitpid(pid_, &status, options);
  } while (r < 0 && errno == EINTR);
  if (r == 0) return false;
  ChildExit e;
  if (r < 0) {
    e.status = -1;  // already reaped elsewhere (should not happen)
  } else if (WIFEXITED(status)) {
    e.exited = true;
    e.status = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    e.signal = WTERMSIG(status);
  }
  exit_ = e;
  return true;
}

bool ChildProcess::running() { return started() && !reap(WNOHANG); }

void ChildProcess::signal(int sig) const {
  if (started() && !exit_) ::kill(pid_, sig);
}

std::optional<ChildExit> ChildProcess::wait_for(std::chrono::milliseconds timeout) {
  if (!started()) return std::nullopt;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!reap(WNOHANG)) {
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return exit_;
}

ChildExit ChildProcess::stop(std::chrono::milliseconds grace) {
  if (!started()) return {};
  if (!exit_ && grace.count() > 0) {
    signal(SIGTERM);
    wait_for(grace);
  }
  if (!exit_) {
    signal(SIGKILL);
    reap(0);
  }
  return *exit_;
}

std::string own_executable_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

}  // namespace gp
