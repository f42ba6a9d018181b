#include "io/guarded_read.hpp"

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <map>
#include <mutex>
#include <tuple>

namespace chute {

namespace {

// What identifies one version of a file: size and modification time (ns). Empty when stat fails.
using FileVersion = std::tuple<long long, long long, long long>;
bool file_version(const std::string& path, FileVersion* v) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  *v = FileVersion(static_cast<long long>(st.st_size), static_cast<long long>(st.st_mtim.tv_sec),
                   static_cast<long long>(st.st_mtim.tv_nsec));
  return true;
}

std::mutex& trusted_mutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, FileVersion>& trusted() {
  static std::map<std::string, FileVersion> t;
  return t;
}

bool is_trusted(const std::string& path) {
  FileVersion v;
  if (!file_version(path, &v)) return false;
  std::lock_guard<std::mutex> l(trusted_mutex());
  const auto it = trusted().find(path);
  return it != trusted().end() && it->second == v;
}

}  // namespace

void trust_file(const std::string& path) {
  FileVersion v;
  if (!file_version(path, &v)) return;
  std::lock_guard<std::mutex> l(trusted_mutex());
  trusted()[path] = v;
}

void probe_read(const std::string& path, const std::function<void()>& read) {
  if (is_trusted(path)) return;
  FileVersion before;
  const bool known = file_version(path, &before);
  int fd[2];
  if (::pipe(fd) != 0) throw GuardedReadError("cannot check '" + path + "': no pipe");
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd[0]);
    ::close(fd[1]);
    throw GuardedReadError("cannot check '" + path + "': cannot fork");
  }
  if (pid == 0) {  // the child: read, report, and leave without running the parent's exit code
    ::close(fd[0]);
    struct rlimit no_core {0, 0};  // a crash here is expected: no core file
    ::setrlimit(RLIMIT_CORE, &no_core);
    int code = 0;
    std::string msg;
    try {
      read();
    } catch (const std::exception& e) {
      msg = e.what();
      code = 1;
    } catch (...) {
      msg = "unknown error";
      code = 1;
    }
    std::size_t off = 0;
    while (off < msg.size()) {
      const ssize_t w = ::write(fd[1], msg.data() + off, msg.size() - off);
      if (w <= 0) break;
      off += static_cast<std::size_t>(w);
    }
    ::_exit(code);
  }
  ::close(fd[1]);
  std::string msg;
  char buf[4096];
  for (ssize_t r; (r = ::read(fd[0], buf, sizeof buf)) != 0;) {
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) break;
    msg.append(buf, static_cast<std::size_t>(r));
  }
  ::close(fd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    FileVersion after;
    if (known && file_version(path, &after) && after == before) {
      std::lock_guard<std::mutex> l(trusted_mutex());
      trusted()[path] = after;
    }
    return;
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 1 && !msg.empty()) throw GuardedReadError(msg);
  // A signal, or (under AddressSanitizer) an error exit without a message: a crash.
  const std::string how = WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                              : "exit status " + std::to_string(WEXITSTATUS(status));
  throw GuardedReadError("'" + path + "' is malformed: the HDF5 library crashed reading it (" + how + ")");
}

}  // namespace chute
