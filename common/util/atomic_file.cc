#include "util/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gp {
namespace {

[[noreturn]] void fail(const std::string& path, const char* what, int err) {
  throw std::runtime_error(path + ": " + what + ": " + std::strerror(err));
}

// The crash tests' fault: GRAPHPROX_KILL_DURING_WRITE="<text>#<n>" makes the
// n-th write (from 1) whose path contains <text> SIGKILL this process once
// half its data is in the temporary file.
bool kill_during_this_write(const std::string& path) {
  static const char* spec = std::getenv("GRAPHPROX_KILL_DURING_WRITE");
  static std::atomic<long> matching{0};
  if (!spec || !*spec) return false;
  const std::string s = spec;
  const size_t hash = s.rfind('#');
  const std::string text = hash == std::string::npos ? s : s.substr(0, hash);
  const long nth = hash == std::string::npos ? 1 : std::atol(s.c_str() + hash + 1);
  return path.find(text) != std::string::npos && ++matching == nth;
}

}  // namespace

void write_file_atomically(const std::string& path, std::string_view data) {
  // The pid keeps two processes writing the same path from sharing a temp file.
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, "cannot create", errno);
  const bool kill_halfway = kill_during_this_write(path);
  size_t written = 0;
  while (written < data.size()) {
    if (kill_halfway && written >= data.size() / 2) {
      ::fsync(fd);
      ::kill(::getpid(), SIGKILL);
    }
    const size_t chunk = kill_halfway ? std::max<size_t>(1, data.size() / 2) : data.size();
    const ssize_t n = ::write(fd, data.data() + written, std::min(chunk, data.size() - written));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      fail(path, "cannot write", err);
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, "cannot flush", err);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, "cannot rename into place", err);
  }
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);  // best effort: the rename is durable once the folder is
    ::close(dfd);
  }
}

void check_can_write(const std::string& path) {
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, "cannot create", errno);
  ::close(fd);
  ::unlink(tmp.c_str());
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path + ": cannot read");
  return s.str();
}

}  // namespace gp
