#pragma once
// A child process the caller owns: `graphprox train` runs the learner and
// its actors this way, and end-to-end tests start real services with it. The
// destructor kills (SIGKILL) and reaps a child that is still running, so no
// test or launcher leaves a stray process or a zombie behind.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gp {

struct ChildOptions {
  // Extra environment entries ("NAME=value") on top of this process's own.
  std::vector<std::string> env;
  // stdout and stderr go to this file (appended) when set, else are inherited.
  std::string log_file;
  // stdout goes to a pipe read with read_line() (stderr stays as above).
  bool capture_stdout = false;
  // The child leads a process group of its own, so signals sent to the
  // caller's group (a terminal's Ctrl-C) do not reach it: the caller decides
  // what its children are told.
  bool own_process_group = false;
};

// How a child ended: exit status, or the signal that killed it.
struct ChildExit {
  bool exited = false;  // exited normally with `status`
  int status = -1;
  int signal = 0;  // the terminating signal when !exited
  std::string describe() const;
};

class ChildProcess {
 public:
  ChildProcess() = default;
  // Starts argv[0] (looked up in PATH when it has no '/'). Throws
  // std::runtime_error naming the program when it cannot be started.
  ChildProcess(const std::vector<std::string>& argv, const ChildOptions& options = {});
  ~ChildProcess();
  ChildProcess(ChildProcess&& other) noexcept { *this = std::move(other); }
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool started() const { return pid_ > 0; }
  // Non-blocking: true while the child has not exited.
  bool running();
  void signal(int sig) const;
  // Waits up to `timeout` for the child to end; nullopt if it is still running.
  std::optional<ChildExit> wait_for(std::chrono::milliseconds timeout);
  // SIGTERM, then SIGKILL after `grace`; returns how it ended.
  ChildExit stop(std::chrono::milliseconds grace);
  // How it ended, once it has.
  const std::optional<ChildExit>& exit() const { return exit_; }

  // With capture_stdout: the next line of the child's stdout (without the
  // newline); nullopt on timeout or at the end of its output.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);
  // Reads lines until one starts with `prefix`; nullopt on timeout.
  std::optional<std::string> wait_for_line(const std::string& prefix,
                                           std::chrono::milliseconds timeout);

 private:
  bool reap(int options);

  pid_t pid_ = -1;
  std::optional<ChildExit> exit_;
  int out_ = -1;  // read end of the stdout pipe
  std::string buffer_;
  bool eof_ = false;
};

// The folder of this process's executable (graphprox train starts the
// learner and actors from beside itself); "." when it cannot be read.
std::string own_executable_dir();

}  // namespace gp
