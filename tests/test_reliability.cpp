// What docs/reliability.md promises, tried on the ffr command line: nothing saved is
// replaced without a word, two processes never write one folder, integers that do not fit
// are refused, and a run killed with SIGKILL resumes to exactly the uninterrupted result.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/output_folder.hpp"
#include "metrics_csv.hpp"
#include "scratch.hpp"
#include "shell.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using ffr::test::Outcome;
using ffr::test::seeded_metrics;
using Reliability = ffr::test::ScratchFolder;

Outcome ffr_run(const std::string& args) { return ffr::test::shell(std::string(FFR_BINARY) + " " + args); }

std::string contents(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void expect_refusal(const Outcome& o, const std::string& fragment) {
  EXPECT_EQ(o.status, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("ffr: error:"));
  EXPECT_THAT(o.output, HasSubstr(fragment));
}

// A small, fast training run: 6 modules, 2 worlds, one checkpoint per iteration.
const std::string kSmallRun =
    "--task r2t --modules 6 --set learn.worlds=2 --set learn.env_threads=1 --set learn.checkpoint_every=1";

TEST_F(Reliability, TrainRefusesAFolderHoldingAnotherRunAndOverwriteReplacesIt) {
  const fs::path run = folder_ / "run";
  ASSERT_EQ(ffr_run("train " + kSmallRun + " --steps 1000 --out " + run.string()).status, 0);
  const std::string before = contents(run / "checkpoint.pt");

  const Outcome again = ffr_run("train " + kSmallRun + " --seed 6 --steps 1000 --out " + run.string());
  expect_refusal(again, "already holds");
  EXPECT_THAT(again.output, HasSubstr("--resume " + run.string()));
  EXPECT_THAT(again.output, HasSubstr("--overwrite"));
  EXPECT_EQ(contents(run / "checkpoint.pt"), before) << "the refused run must not touch the saved one";

  ASSERT_EQ(ffr_run("train " + kSmallRun + " --seed 6 --steps 1000 --overwrite --out " + run.string()).status, 0);
  EXPECT_NE(contents(run / "checkpoint.pt"), before);
}

TEST_F(Reliability, EveryWritingCommandRefusesExistingResultsUnlessOverwrite) {
  const fs::path out = folder_ / "out";
  ASSERT_EQ(ffr_run("rollout --task r2t --episodes 1 --out " + out.string()).status, 0);
  const std::string metrics = contents(out / "metrics.csv");
  const std::string policy = std::string(FFR_SOURCE_DIR) + "/data/policies/appo-r2t";
  expect_refusal(ffr_run("rollout --task r2t --episodes 1 --seed 2 --out " + out.string()), "already holds");
  expect_refusal(ffr_run("eval --policy " + policy + " --episodes 1 --out " + out.string()), "already holds");
  expect_refusal(ffr_run("plan --task r2t --out " + out.string()), "already holds");
  EXPECT_EQ(contents(out / "metrics.csv"), metrics);

  const fs::path file = folder_ / "demos.h5";
  std::ofstream(file) << "a file the user keeps";
  expect_refusal(ffr_run("dataset --task r2t --episodes 1 --out " + file.string()), "already exists");
  EXPECT_EQ(contents(file), "a file the user keeps");

  // An analysis reuses its own folder, but not one that holds a run of another command.
  expect_refusal(ffr_run("analyze schelling --task r2t --out " + out.string()), "holds the records of a run");

  ASSERT_EQ(ffr_run("rollout --task r2t --episodes 1 --seed 2 --overwrite --out " + out.string()).status, 0);
  EXPECT_NE(contents(out / "metrics.csv"), metrics);
}

TEST_F(Reliability, ASecondProcessCannotWriteAFolderInUse) {
  const fs::path out = folder_ / "busy";
  int ready[2], release[2];
  ASSERT_EQ(::pipe(ready), 0);
  ASSERT_EQ(::pipe(release), 0);
  const pid_t holder = ::fork();
  ASSERT_GE(holder, 0);
  if (holder == 0) {
    // The child holds the folder as a running command would, until told to let go.
    const ffr::OutputLock lock = ffr::claim_output_dir(out.string(), ffr::ExistingOutput::replace);
    char byte = 1;
    if (::write(ready[1], &byte, 1) != 1 || ::read(release[0], &byte, 1) != 1) ::_exit(1);
    ::_exit(0);
  }
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);

  const Outcome refused = ffr_run("rollout --task r2t --episodes 1 --overwrite --out " + out.string());
  expect_refusal(refused, "being written by another ffr process (pid " + std::to_string(holder) + ")");
  EXPECT_FALSE(fs::exists(out / "metrics.csv"));

  ASSERT_EQ(::write(release[1], &byte, 1), 1);
  int status = 0;
  ASSERT_EQ(::waitpid(holder, &status, 0), holder);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  // The kernel dropped the lock with the process: the folder is free again.
  EXPECT_EQ(ffr_run("rollout --task r2t --episodes 1 --overwrite --out " + out.string()).status, 0);
}

TEST_F(Reliability, IntegersThatDoNotFitAreRefusedNotWrapped) {
  expect_refusal(ffr_run("rollout --episodes 1 --seed 99999999999999999999999"), "does not fit in 64 bits");
  expect_refusal(ffr_run("rollout --episodes 1 --seed -1"), "must not be negative");
  expect_refusal(ffr_run("train --steps 99999999999999999999 --out " + file("x")), "--steps");
  expect_refusal(ffr_run("rollout --episodes 1 --set episode.t_max=4294967297"),
                 "setting 'episode.t_max' = 4294967297 does not fit its type");
  expect_refusal(ffr_run("rollout --episodes 1 --set episode.t_max=-4294967297"), "episode.t_max");
  // The largest seed is a seed like any other.
  const Outcome largest = ffr_run("rollout --episodes 1 --seed 18446744073709551615");
  EXPECT_EQ(largest.status, 0) << largest.output;
  EXPECT_THAT(largest.output, HasSubstr("seed 18446744073709551615"));
}

// Found by the settings fuzz target (tests/fuzz/corpus/settings/regression-invalid-utf8-override.txt):
// the message about a bad value failed on the value's own bytes, an internal error with exit 1.
TEST_F(Reliability, SettingsThatAreNotUtf8AreRefusedByName) {
  // The shell's printf makes the byte 0xFD, which no UTF-8 text holds on its own.
  expect_refusal(ffr_run("rollout --episodes 1 --set \"world.v_max=0.$(printf '\\375')\""),
                 "setting 'world.v_max' must be a number");
  expect_refusal(ffr_run("rollout --episodes 1 --set \"task.start=$(printf '\\375')\""),
                 "setting 'task.start' must be a string of UTF-8 text");
}

TEST_F(Reliability, ABudgetBelowOneIterationSaysSoAndStaysWithin100Percent) {
  const Outcome o = ffr_run("train " + kSmallRun + " --steps 1000 --out " + file("tiny"));
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("less than one iteration"));
  EXPECT_THAT(o.output, HasSubstr("(100%)"));
  for (std::istringstream lines(o.output); !lines.eof();) {
    std::string line;
    std::getline(lines, line);
    const auto open = line.find(" agent-steps (");
    if (open == std::string::npos) continue;
    EXPECT_LE(std::stoi(line.substr(open + 14)), 100) << line;
  }
}

TEST_F(Reliability, TrainingIsTheSameOnOneAndTwoEnvironmentThreads) {
  // kSmallRun's learn.env_threads=1 is overridden by the later --set.
  const std::string run = "train " + kSmallRun + " --set learn.worlds=3 --steps 12000 --set learn.env_threads=";
  ASSERT_EQ(ffr_run(run + "1 --out " + file("one")).status, 0);
  ASSERT_EQ(ffr_run(run + "2 --out " + file("two")).status, 0);
  EXPECT_EQ(seeded_metrics(folder_ / "one"), seeded_metrics(folder_ / "two"));
  EXPECT_GT(seeded_metrics(folder_ / "one").size(), 0u);
}

/// Starts `ffr ARGS` and kills it with SIGKILL as soon as `ready()` holds. Returns false
/// when the command ended before (or `ready` did not hold within two minutes).
bool kill_when(const std::string& args, const std::function<bool()>& ready) {
  const pid_t child = ::fork();
  if (child < 0) return false;
  if (child == 0) {
    const std::string command = std::string("exec ") + FFR_BINARY + " " + args + " >/dev/null 2>&1";
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  int status = 0;
  while (!ready() && std::chrono::steady_clock::now() < deadline && ::waitpid(child, &status, WNOHANG) == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(child, SIGKILL);
  return ::waitpid(child, &status, 0) == child && WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

TEST_F(Reliability, KilledWithSigkillAndResumedEqualsUninterrupted) {
  const std::string budget = " --steps 24000 ";
  const fs::path whole = folder_ / "whole", killed = folder_ / "killed";
  ASSERT_EQ(ffr_run("train " + kSmallRun + budget + "--out " + whole.string()).status, 0);

  // Killed once a few iterations are saved, at no particular point of the next one.
  const auto three_saved = [&] {
    const std::string csv = contents(killed / "metrics.csv");
    return std::count(csv.begin(), csv.end(), '\n') > 3;
  };
  ASSERT_TRUE(kill_when("train " + kSmallRun + budget + "--out " + killed.string(), three_saved))
      << "the run finished before it could be killed; raise its budget";

  const Outcome resumed = ffr_run("train --resume " + killed.string());
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_EQ(seeded_metrics(killed), seeded_metrics(whole));
}

TEST_F(Reliability, KilledWhileWritingADatasetLeavesThePreviousFile) {
  const fs::path file = folder_ / "demos.h5";
  ASSERT_EQ(ffr_run("dataset --task r2t --episodes 1 --out " + file.string()).status, 0);
  const std::string before = contents(file);
  // The new dataset is written into a temporary beside the file; kill it mid-write.
  const auto writing = [&] {
    for (const fs::directory_entry& entry : fs::directory_iterator(folder_)) {
      if (entry.path().filename().string().starts_with("demos.h5.tmp.") && entry.file_size() > 0) return true;
    }
    return false;
  };
  ASSERT_TRUE(kill_when("dataset --task r2t --episodes 20 --seed 2 --overwrite --out " + file.string(), writing));
  EXPECT_EQ(contents(file), before);
}

TEST_F(Reliability, AFailedCheckpointWriteKeepsThePreviousOneAndExits2) {
  const fs::path run = folder_ / "run";
  ASSERT_EQ(ffr_run("train " + kSmallRun + " --steps 1000 --out " + run.string()).status, 0);
  const std::string before = contents(run / "checkpoint.pt");
  ASSERT_GT(before.size(), 64u * 1024u);
  // A file-size limit below the checkpoint's size: the kernel refuses the write (EFBIG)
  // as a full disk would, once SIGXFSZ no longer ends the process.
  const Outcome o = ffr::test::shell("sh -c 'trap \"\" XFSZ; ulimit -f 64; exec " + std::string(FFR_BINARY) +
                                     " train --resume " + run.string() + "'");
  expect_refusal(o, "cannot write '" + (run / "checkpoint.pt").string() + "'");
  EXPECT_EQ(contents(run / "checkpoint.pt"), before);
  for (const fs::directory_entry& entry : fs::directory_iterator(run)) {
    EXPECT_THAT(entry.path().filename().string(), Not(HasSubstr(".tmp."))) << "a partial copy was left behind";
  }
}

}  // namespace
