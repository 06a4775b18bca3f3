#include "core/isolated_run.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"

// The sanitizers' runtime, when the program has one (a weak reference is null otherwise).
extern "C" void __sanitizer_set_death_callback(void (*callback)()) __attribute__((weak));

namespace ffr {
namespace {

// The child's exit codes. Anything else (a sanitizer's report ends in exit code 1) is a crash.
constexpr int kReturned = 0;
constexpr int kThrewError = 2;
constexpr int kThrewOther = 3;

/// The process' data size (VmData: heap and private writable mappings), 0 if unknown.
std::uint64_t data_bytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmData:", 0) == 0) return std::stoull(line.substr(7)) * 1024;
  }
  return 0;
}

[[noreturn]] void child_main(const std::function<void()>& job, std::uint64_t memory_budget,
                             std::chrono::seconds cpu_limit, int report) {
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) ::dup2(null, STDERR_FILENO);
  // A crash, or the CPU limit's SIGXCPU, kills the child outright: the handlers it inherited
  // (a sanitizer's, a fuzzer's) would report it, or save the input, as if the parent had crashed.
  for (int handled : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT, SIGXCPU}) std::signal(handled, SIG_DFL);
  // Those end in a core dump by default: not one per malformed file in the user's folder.
  const rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
  // Likewise a sanitizer's report in the child: libFuzzer's death callback would save the
  // input as a crash of the fuzzer, which only sees the child's exit status.
  if (__sanitizer_set_death_callback != nullptr) __sanitizer_set_death_callback(nullptr);
  // The child ends with its parent (killed, or interrupted), not minutes later on its own.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  // A malformed size field can make a reader allocate without bound (a fuzzed checkpoint
  // took 14 GB): RLIMIT_DATA caps what the job may add to what the process already maps.
  if (const std::uint64_t have = data_bytes(); have > 0) {
    const rlimit cap{have + memory_budget, have + memory_budget};
    ::setrlimit(RLIMIT_DATA, &cap);
  }
  // SIGXCPU, which ends the child, at the limit; SIGKILL a second later should it be caught.
  // Within the hard limit the process inherited, which it cannot raise.
  rlimit inherited{};
  if (cpu_limit != std::chrono::seconds::max() && ::getrlimit(RLIMIT_CPU, &inherited) == 0) {
    const auto seconds = static_cast<rlim_t>(cpu_limit.count());
    const rlimit cap{std::min(seconds, inherited.rlim_max), std::min(seconds + 1, inherited.rlim_max)};
    ::setrlimit(RLIMIT_CPU, &cap);
  }
  int code = kReturned;
  std::string message;
  try {
    job();
  } catch (const Error& e) {
    code = kThrewError;
    message = e.what();
  } catch (const std::exception& e) {
    code = kThrewOther;
    message = e.what();
  } catch (...) {
    code = kThrewOther;
    message = "an unknown exception";
  }
  for (std::size_t sent = 0; sent < message.size();) {
    const ssize_t n = ::write(report, message.data() + sent, message.size() - sent);
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  // _exit: the parent's atexit handlers, destructors and buffered output are not ours to run.
  ::_exit(code);
}

/// Reads `fd` until its writer closes it (the child exits) or `deadline` passes; false then.
bool read_until_closed(int fd, std::chrono::steady_clock::time_point deadline, std::string& text) {
  char buffer[4096];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd ready{fd, POLLIN, 0};
    const int polled = ::poll(&ready, 1, static_cast<int>(std::min<std::int64_t>(left.count(), 60000)));
    if (polled < 0 && errno != EINTR) return true;
    if (polled <= 0) continue;
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n > 0) {
      text.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      return true;
    }
  }
}

}  // namespace

void run_isolated(const std::function<void()>& job, const std::string& what, std::chrono::seconds limit,
                  std::uint64_t memory_budget, std::chrono::seconds cpu_limit) {
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) throw Error(what + ": cannot create a pipe: " + std::strerror(errno));
  const pid_t child = ::fork();
  if (child < 0) {
    const int error = errno;
    ::close(report[0]);
    ::close(report[1]);
    throw Error(what + ": cannot start a child process: " + std::strerror(error));
  }
  if (child == 0) {
    ::close(report[0]);
    child_main(job, memory_budget, cpu_limit, report[1]);
  }
  ::close(report[1]);
  std::string message;
  const bool finished = read_until_closed(report[0], std::chrono::steady_clock::now() + limit, message);
  ::close(report[0]);
  if (!finished) ::kill(child, SIGKILL);
  int status = 0;
  rusage usage{};
  pid_t waited;
  while ((waited = ::wait4(child, &status, 0, &usage)) < 0 && errno == EINTR) {
  }
  // Without the child's status nothing says the read succeeded (ECHILD when SIGCHLD is ignored).
  if (waited < 0) throw Error(what + ": cannot wait for the process that read it: " + std::strerror(errno));
  if (!finished) {
    throw Error(what + ": the process that read it did not finish within " + std::to_string(limit.count()) + " s");
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == kReturned) return;
  if (WIFEXITED(status) && WEXITSTATUS(status) == kThrewError) throw Error(message);
  if (WIFEXITED(status) && WEXITSTATUS(status) == kThrewOther) throw Error(what + ": " + message);
  const double cpu_seconds = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                             1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  // Only RLIMIT_CPU sends SIGXCPU; its hard limit sends SIGKILL a second later. A child
  // killed after using its soft limit had SIGXCPU ignored, so the hard limit killed it (the
  // accounting can fall a tick short of the hard limit itself, so that is not the test).
  if (WIFSIGNALED(status) &&
      (WTERMSIG(status) == SIGXCPU ||
       (WTERMSIG(status) == SIGKILL && cpu_seconds >= static_cast<double>(cpu_limit.count())))) {
    throw Error(what + ": the process that read it used more than " + std::to_string(cpu_limit.count()) +
                " s of CPU time");
  }
  const std::string how = WIFSIGNALED(status) ? std::string(strsignal(WTERMSIG(status)))
                                              : "exit status " + std::to_string(WEXITSTATUS(status));
  throw Error(what + ": it crashed the process that read it (" + how + ")");
}

std::uint64_t read_budget(const std::string& path, std::uint64_t expansion) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  return (std::uint64_t{1} << 30) + (ec ? 0 : expansion * static_cast<std::uint64_t>(size));
}

}  // namespace ffr
