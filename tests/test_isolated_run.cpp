// run_isolated: a job's crash in a child process comes back as an Error naming it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string>
#include <thread>

#include "core/error.hpp"
#include "core/isolated_run.hpp"

namespace ffr {
namespace {

using ::testing::HasSubstr;

constexpr std::chrono::seconds kLimit{60};
constexpr std::uint64_t kBudget = std::uint64_t{256} << 20;

std::string error_of(const std::function<void()>& job, std::chrono::seconds limit = kLimit) {
  try {
    run_isolated(job, "cannot read 'x'", limit, kBudget);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(IsolatedRun, AJobThatReturnsReturns) {
  int calls = 0;
  EXPECT_NO_THROW(run_isolated([&] { ++calls; }, "cannot read 'x'", kLimit, kBudget));
  EXPECT_EQ(calls, 0);  // the job ran in the child, whose memory is its own
}

TEST(IsolatedRun, AnErrorComesBackWithItsOwnMessage) {
  EXPECT_EQ(error_of([] { throw Error("'x' is not a dataset"); }), "'x' is not a dataset");
}

TEST(IsolatedRun, AnotherExceptionComesBackUnderWhat) {
  EXPECT_EQ(error_of([] { throw std::length_error("vector too long"); }), "cannot read 'x': vector too long");
}

TEST(IsolatedRun, ACrashComesBackAsAnError) {
  const std::string crash = error_of([] { std::raise(SIGSEGV); });
  EXPECT_THAT(crash, HasSubstr("cannot read 'x': it crashed the process that read it ("));
  EXPECT_THAT(error_of([] { std::abort(); }), HasSubstr("it crashed the process that read it (Aborted)"));
  EXPECT_THAT(error_of([] { std::_Exit(7); }), HasSubstr("(exit status 7)"));
}

TEST(IsolatedRun, TheParentGoesOnAfterACrash) {
  EXPECT_THROW(run_isolated([] { std::raise(SIGKILL); }, "x", kLimit, kBudget), Error);
  EXPECT_NO_THROW(run_isolated([] {}, "x", kLimit, kBudget));
}

TEST(IsolatedRun, AJobBeyondItsMemoryBudgetFailsWithoutTakingIt) {
  const std::string refusal = error_of([] {
    // Through a volatile pointer, so the compiler cannot elide the allocation.
    static void* (*volatile allocate)(std::size_t) = std::malloc;
    char* block = static_cast<char*>(allocate(std::size_t{2} << 30));  // 2 GB against 256 MB
    if (block == nullptr) throw std::bad_alloc();
    std::memset(block, 1, std::size_t{2} << 30);
  });
  EXPECT_THAT(refusal, HasSubstr("cannot read 'x': "));
}

TEST(IsolatedRun, TheChildEndsWithItsParent) {
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const pid_t parent = ::fork();
  ASSERT_GE(parent, 0);
  if (parent == 0) {  // a process that waits on a hung child, as `ffr eval` would
    try {
      run_isolated([&] {
        const pid_t me = ::getpid();
        if (::write(pipe_fds[1], &me, sizeof me) != sizeof me) std::_Exit(1);
        std::this_thread::sleep_for(std::chrono::hours(1));
      }, "x", std::chrono::seconds(3600), kBudget);
    } catch (...) {
    }
    std::_Exit(0);
  }
  pid_t child = 0;
  ASSERT_EQ(::read(pipe_fds[0], &child, sizeof child), static_cast<ssize_t>(sizeof child));
  ::kill(parent, SIGKILL);
  ::waitpid(parent, nullptr, 0);
  bool gone = false;
  for (int k = 0; k < 200 && !gone; ++k) {  // the kernel delivers the death signal at once
    gone = ::kill(child, 0) != 0 && errno == ESRCH;
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(gone) << "the reading child outlived its parent";
  ::close(pipe_fds[0]);
  ::close(pipe_fds[1]);
}

TEST(IsolatedRun, AHungJobIsKilledAtTheLimit) {
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(error_of([] { std::this_thread::sleep_for(std::chrono::hours(1)); }, std::chrono::seconds(1)),
            "cannot read 'x': the process that read it did not finish within 1 s");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
}

// Read each turn of a spinning job's loop: volatile, so the compiler cannot drop the loop.
volatile bool spinning = true;

TEST(IsolatedRun, AJobThatSpinsIsStoppedAtItsCpuLimit) {
  const auto start = std::chrono::steady_clock::now();
  std::string refusal;
  try {
    run_isolated([] { while (spinning) {} }, "cannot read 'x'", kLimit, kBudget,
                 std::chrono::seconds(1));
  } catch (const Error& e) {
    refusal = e.what();
  }
  EXPECT_EQ(refusal, "cannot read 'x': the process that read it used more than 1 s of CPU time");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
  // A job that sleeps uses no CPU: the wall limit is what stops it, and a crash stays a crash.
  EXPECT_EQ(error_of([] { std::this_thread::sleep_for(std::chrono::seconds(3)); }, std::chrono::seconds(1)),
            "cannot read 'x': the process that read it did not finish within 1 s");
  try {
    run_isolated([] { std::raise(SIGKILL); }, "cannot read 'x'", kLimit, kBudget, std::chrono::seconds(5));
    ADD_FAILURE() << "a killed child read as a success";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("it crashed the process that read it (Killed)"));
  }
  // A reader that ignores SIGXCPU meets the hard limit, a second later.
  try {
    run_isolated([] {
      std::signal(SIGXCPU, SIG_IGN);
      while (spinning) {}
    }, "cannot read 'x'", kLimit, kBudget, std::chrono::seconds(1));
    ADD_FAILURE() << "a spinning child read as a success";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "cannot read 'x': the process that read it used more than 1 s of CPU time");
  }
}

}  // namespace
}  // namespace ffr
