#include "target/process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>

extern char** environ;

namespace slamtune::target {
namespace {

using Clock = std::chrono::steady_clock;

class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() { reset(); }
  Fd(Fd&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  Fd& operator=(Fd&& other) noexcept {
    if (this != &other) {
      reset();
      fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
  }
  int get() const { return fd_; }
  explicit operator bool() const { return fd_ >= 0; }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

std::runtime_error system_error(const std::string& what) {
  return std::runtime_error(what + ": " + std::strerror(errno));
}

std::pair<Fd, Fd> make_pipe() {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw system_error("pipe");
  return {Fd(fds[0]), Fd(fds[1])};
}

Fd open_log(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw system_error("cannot create log file '" + path.string() + "'");
  return Fd(fd);
}

// The program as a path exec can use: names with a '/' as they are, bare names through PATH
// (resolved here, before fork, because execvp may allocate and the child must not).
std::optional<std::string> resolve_program(const std::string& program) {
  if (program.find('/') != std::string::npos) return program;
  const char* path = std::getenv("PATH");
  std::string_view dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
  while (true) {
    const auto colon = dirs.find(':');
    const std::string_view dir = dirs.substr(0, colon);
    std::string candidate(dir.empty() ? std::string_view(".") : dir);
    candidate += '/';
    candidate += program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    if (colon == std::string_view::npos) return std::nullopt;
    dirs.remove_prefix(colon + 1);
  }
}

// One captured stream: everything is read (so the child never blocks on a full pipe), only the
// first `cap` bytes are kept.
struct Capture {
  Fd pipe;
  Fd file;
  std::uintmax_t total = 0;
  std::uintmax_t cap = 0;
  bool truncated_note_written = false;

  // Reads what is available; false at end of stream.
  bool drain() {
    char buffer[65536];
    while (true) {
      const ssize_t n = ::read(pipe.get(), buffer, sizeof buffer);
      if (n > 0) {
        const auto count = static_cast<std::uintmax_t>(n);
        if (total < cap) {
          const auto keep = std::min<std::uintmax_t>(count, cap - total);
          write_all(buffer, keep);
        }
        total += count;
        if (count < sizeof buffer) return true;
        continue;
      }
      if (n == 0) return false;
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) return true;
      return false;
    }
  }
  void finish() {
    if (total > cap && !truncated_note_written) {
      const std::string note = "\n[slamtune: output truncated: " + std::to_string(total) +
                               " bytes written, first " + std::to_string(cap) + " kept]\n";
      write_all(note.data(), note.size());
      truncated_note_written = true;
    }
  }
  void write_all(const char* data, std::uintmax_t size) {
    while (size > 0) {
      const ssize_t n = ::write(file.get(), data, static_cast<std::size_t>(size));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return;  // disk full: keep draining the child, lose the log tail
      data += n;
      size -= static_cast<std::uintmax_t>(n);
    }
  }
};

// In the child between fork and exec: only async-signal-safe calls.
[[noreturn]] void exec_child(const char* program, char* const* argv, char* const* envp,
                             const char* workdir, int stdout_fd, int stderr_fd, int error_fd,
                             pid_t parent, const std::optional<std::uintmax_t>& memory_limit) {
  auto fail = [error_fd](int stage) {
    const int report[2] = {stage, errno};
    [[maybe_unused]] const auto ignored = ::write(error_fd, report, sizeof report);
    _exit(127);
  };
  ::setpgid(0, 0);
  // Die with the tuner: a kill -9'd slamtune must not leave SLAM processes behind.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) _exit(127);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  for (const int sig : {SIGINT, SIGTERM, SIGQUIT, SIGPIPE, SIGHUP, SIGCHLD}) ::signal(sig, SIG_DFL);
  if (::chdir(workdir) != 0) fail(1);
  const int null_fd = ::open("/dev/null", O_RDONLY);
  if (null_fd < 0 || ::dup2(null_fd, 0) < 0) fail(2);
  if (::dup2(stdout_fd, 1) < 0 || ::dup2(stderr_fd, 2) < 0) fail(2);
  if (memory_limit) {
    const rlimit limit{static_cast<rlim_t>(*memory_limit), static_cast<rlim_t>(*memory_limit)};
    if (::setrlimit(RLIMIT_AS, &limit) != 0) fail(3);
  }
  ::execve(program, argv, envp);
  fail(4);
  _exit(127);  // not reached: fail() exits
}

std::vector<std::string> merged_environment(
    const std::vector<std::pair<std::string, std::string>>& additions) {
  std::vector<std::string> env;
  for (char** entry = environ; entry && *entry; ++entry) {
    const std::string_view text(*entry);
    const bool replaced = std::any_of(additions.begin(), additions.end(), [&](const auto& kv) {
      return text.starts_with(kv.first + "=");
    });
    if (!replaced) env.emplace_back(text);
  }
  for (const auto& [key, value] : additions) env.push_back(key + "=" + value);
  return env;
}

std::vector<char*> c_array(std::vector<std::string>& strings) {
  std::vector<char*> pointers;
  for (auto& s : strings) pointers.push_back(s.data());
  pointers.push_back(nullptr);
  return pointers;
}

// Whether exec failed in the child: it reports (stage, errno) on the close-on-exec status pipe,
// which closes without a report when exec succeeded. The failed child is reaped here.
std::optional<std::string> exec_failure(const Fd& status_read, pid_t pid,
                                        const std::string& program) {
  int report[2] = {0, 0};
  ssize_t got;
  do got = ::read(status_read.get(), report, sizeof report);
  while (got < 0 && errno == EINTR);
  if (got != static_cast<ssize_t>(sizeof report)) return std::nullopt;
  ::waitpid(pid, nullptr, 0);
  static const char* const stages[] = {"", "chdir to workdir", "redirect output",
                                       "set memory limit", "exec"};
  return std::string(stages[std::clamp(report[0], 0, 4)]) + " failed for '" + program +
         "': " + std::strerror(report[1]);
}

// Drains what is still buffered once the child has exited; a grandchild that escaped the group
// could hold the pipes open, so it gives up after a short while rather than hang.
void drain_after_exit(Capture& out, Capture& err, bool& out_open, bool& err_open) {
  const auto drain_until = Clock::now() + std::chrono::milliseconds(500);
  while ((out_open || err_open) && Clock::now() < drain_until) {
    pollfd fds[2];
    nfds_t count = 0;
    const int out_index = out_open ? static_cast<int>(count) : -1;
    if (out_open) fds[count++] = {out.pipe.get(), POLLIN, 0};
    const int err_index = err_open ? static_cast<int>(count) : -1;
    if (err_open) fds[count++] = {err.pipe.get(), POLLIN, 0};
    if (::poll(fds, count, 100) <= 0) continue;
    if (out_index >= 0 && fds[out_index].revents) out_open = out.drain();
    if (err_index >= 0 && fds[err_index].revents) err_open = err.drain();
  }
}

// The child's resource use and how it ended. A child we terminated (timeout, cancel) keeps the
// termination set when we signalled it.
void record_exit(ProcessResult& result, int status, const rusage& usage, bool terminated_by_us) {
  const auto seconds = [](const timeval& tv) {
    return static_cast<double>(tv.tv_sec) + static_cast<double>(tv.tv_usec) * 1e-6;
  };
  result.cpu_seconds = seconds(usage.ru_utime) + seconds(usage.ru_stime);
  result.peak_rss_kb = usage.ru_maxrss;
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (!terminated_by_us)
    result.termination = WIFSIGNALED(status) ? Termination::signaled : Termination::exited;
}

}  // namespace

std::string signal_name(int signal) {
  const char* abbrev = sigabbrev_np(signal);
  return abbrev ? std::string("SIG") + abbrev : "signal " + std::to_string(signal);
}

std::string tail_lines(const std::filesystem::path& file, std::size_t max_lines) {
  std::ifstream in(file, std::ios::binary);
  if (!in || max_lines == 0) return {};
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::streamoff>(in.tellg());
  const std::streamoff window = std::min<std::streamoff>(size, 65536);
  in.seekg(size - window);
  std::string text(static_cast<std::size_t>(window), '\0');
  in.read(text.data(), window);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  std::size_t start = text.size();
  for (std::size_t lines = 0; start > 0; --start) {
    if (text[start - 1] == '\n' && ++lines == max_lines) break;
  }
  return text.substr(start);
}

ProcessResult run_process(const ProcessOptions& options) {
  ProcessResult result;
  if (options.argv.empty()) throw std::invalid_argument("run_process: empty argv");
  std::error_code ec;
  std::filesystem::create_directories(options.workdir, ec);
  if (ec)
    throw std::runtime_error("cannot create workdir '" + options.workdir.string() +
                             "': " + ec.message());

  const auto program = resolve_program(options.argv.front());
  const auto start = Clock::now();
  if (!program) {
    result.start_error = "program '" + options.argv.front() + "' not found on PATH";
    return result;
  }
  std::vector<std::string> argv_strings = options.argv;
  std::vector<std::string> env_strings = merged_environment(options.environment);
  std::vector<char*> argv = c_array(argv_strings);
  std::vector<char*> envp = c_array(env_strings);
  const std::string workdir = options.workdir.string();

  Capture out, err;
  out.file = open_log(options.stdout_file);
  err.file = open_log(options.stderr_file);
  out.cap = err.cap = options.output_cap_bytes;
  auto [out_read, out_write] = make_pipe();
  auto [err_read, err_write] = make_pipe();
  auto [status_read, status_write] = make_pipe();
  out.pipe = std::move(out_read);
  err.pipe = std::move(err_read);

  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw system_error("fork");
  if (pid == 0)
    exec_child(program->c_str(), argv.data(), envp.data(), workdir.c_str(), out_write.get(),
               err_write.get(), status_write.get(), parent, options.memory_limit_bytes);
  ::setpgid(pid, pid);  // also here, so the group exists before we might signal it
  out_write.reset();
  err_write.reset();
  status_write.reset();

  if (auto error = exec_failure(status_read, pid, *program)) {
    result.start_error = std::move(*error);
    result.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return result;
  }

  ::fcntl(out.pipe.get(), F_SETFL, O_NONBLOCK);
  ::fcntl(err.pipe.get(), F_SETFL, O_NONBLOCK);
  // Readable when the child exits (Linux 5.3+; the glibc 2.36 wrapper lacks C linkage).
  Fd pidfd(static_cast<int>(::syscall(SYS_pidfd_open, pid, 0)));

  const bool has_timeout = options.timeout.count() > 0;
  const auto deadline = start + options.timeout;
  std::optional<Clock::time_point> kill_at;  // SIGTERM sent; SIGKILL due then
  bool out_open = true, err_open = true, exited = false, reaped = false;
  int status = 0;
  rusage usage{};

  auto terminate = [&](Termination why) {
    if (kill_at) return;
    result.termination = why;
    ::kill(-pid, SIGTERM);
    kill_at = Clock::now() + options.kill_grace;
  };

  while (!exited) {
    const auto now = Clock::now();
    if (has_timeout && now >= deadline) terminate(Termination::timed_out);
    if (options.cancel && options.cancel->load()) terminate(Termination::cancelled);
    if (kill_at && now >= *kill_at) ::kill(-pid, SIGKILL);

    // Sleep until output, exit, the next deadline, or a cancel check (every 50 ms).
    auto wait = std::chrono::milliseconds(pidfd ? 1000 : 5);
    auto until = [&](Clock::time_point t) {
      wait = std::min(wait, std::chrono::ceil<std::chrono::milliseconds>(t - now));
    };
    if (has_timeout && !kill_at) until(deadline);
    if (kill_at) until(*kill_at);
    if (options.cancel) wait = std::min(wait, std::chrono::milliseconds(50));
    wait = std::max(wait, std::chrono::milliseconds(0));

    pollfd fds[3];
    nfds_t count = 0;
    const int out_index = out_open ? static_cast<int>(count) : -1;
    if (out_open) fds[count++] = {out.pipe.get(), POLLIN, 0};
    const int err_index = err_open ? static_cast<int>(count) : -1;
    if (err_open) fds[count++] = {err.pipe.get(), POLLIN, 0};
    const int pid_index = pidfd ? static_cast<int>(count) : -1;
    if (pidfd) fds[count++] = {pidfd.get(), POLLIN, 0};
    const int ready = ::poll(fds, count, static_cast<int>(wait.count()));
    if (ready < 0 && errno != EINTR) throw system_error("poll");
    if (ready > 0) {
      if (out_index >= 0 && fds[out_index].revents) out_open = out.drain();
      if (err_index >= 0 && fds[err_index].revents) err_open = err.drain();
    }
    if (pidfd) {
      // Readable pidfd: the child is a zombie, not yet reaped, so its pid and group id cannot
      // be reused while we kill what is left of the group below.
      if (pid_index >= 0 && ready > 0 && fds[pid_index].revents) exited = true;
    } else if (::wait4(pid, &status, WNOHANG, &usage) == pid) {
      exited = reaped = true;  // no pidfd (old kernel): poll every 5 ms instead
    }
  }
  if (!reaped) {
    ::kill(-pid, SIGKILL);  // orphans of the group (helpers the target started)
    while (::wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
    }
  }
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();

  drain_after_exit(out, err, out_open, err_open);
  out.finish();
  err.finish();
  result.stdout_bytes = out.total;
  result.stderr_bytes = err.total;

  record_exit(result, status, usage, /*terminated_by_us=*/kill_at.has_value());
  return result;
}

}  // namespace slamtune::target
