// The scale-out (docs/analysis.md): `mpirun -np 2 ffr sweep-alpha ...` on loopback shares
// the runs between the ranks and writes the same CSV as one process.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "metrics_csv.hpp"
#include "shell.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using ffr::test::Outcome;
using ffr::test::seeded_metrics;
using ffr::test::shell;

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A tiny sweep: 6 modules, 40-step episodes, by default three alphas of one 600-step run each.
std::string tiny_sweep(const fs::path& out, const std::string& alphas = "-1,0,1", int steps = 600) {
  return std::string(FFR_BINARY) +
         " sweep-alpha --task r2t --modules 6 --set episode.t_max=40 --set learn.worlds=2 --set learn.env_threads=1"
         " --set learn.hidden=16 --steps " + std::to_string(steps) + " --alphas " + alphas +
         " --seeds 1 --episodes 2 --no-planner --out " + out.string();
}

/// Two ranks on this machine: shared memory and loopback only, as root in containers too.
/// Leak checking is off in the ranks: Open MPI keeps its own allocations until exit.
std::string mpirun(int ranks) {
  return "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
         "ASAN_OPTIONS=detect_leaks=0 " +
         std::string(FFR_MPIEXEC) + " --mca btl self,vader,tcp --mca btl_tcp_if_include lo --mca oob_tcp_if_include lo -np " +
         std::to_string(ranks) + " ";
}

TEST(Mpi, TwoRanksShareTheSweepAndWriteTheSerialCsv) {
  if (std::string(FFR_MPIEXEC).empty()) GTEST_SKIP() << "built without MPI";
  const fs::path dir = fs::temp_directory_path() / ("ffr_mpi_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Outcome serial = shell(tiny_sweep(dir / "serial"));
  ASSERT_EQ(serial.status, 0) << serial.output;
  const Outcome parallel = shell(mpirun(2) + tiny_sweep(dir / "parallel"));
  ASSERT_EQ(parallel.status, 0) << parallel.output;
  EXPECT_THAT(parallel.output, HasSubstr("[rank 1/2] share done"));
  // The root's summary counts every rank's share, not only its own pass after it (which
  // evaluates greedy, the fourth evaluation).
  EXPECT_THAT(parallel.output, HasSubstr("runs: 3 trained, 0 resumed, 0 reused · evaluations: 4 computed, 0 reused"));
  EXPECT_EQ(read_text(dir / "parallel" / "sweep.csv"), read_text(dir / "serial" / "sweep.csv"));

  // Rank 0 trained alphas -1 and 1 (items 0 and 2), rank 1 alpha 0; the root then reused all.
  const nlohmann::json manifest = nlohmann::json::parse(read_text(dir / "parallel" / "manifest.json"));
  ASSERT_EQ(manifest.at("ranks").size(), 2u) << manifest.dump(2);
  EXPECT_EQ(manifest["ranks"][0]["work"]["trained"], 2);
  EXPECT_EQ(manifest["ranks"][1]["work"]["trained"], 1);
  EXPECT_EQ(manifest["work"]["trained"], 0);
  EXPECT_EQ(manifest["work"]["reused"], 3);
  EXPECT_EQ(manifest["work"]["evaluations_reused"], 3);

  // A rerun under MPI finds everything finished.
  const Outcome again = shell(mpirun(2) + tiny_sweep(dir / "parallel"));
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_EQ(read_text(dir / "parallel" / "sweep.csv"), read_text(dir / "serial" / "sweep.csv"));
  fs::remove_all(dir);
}

TEST(Mpi, ARankThatFailsStopsTheJobWithItsMessage) {
  if (std::string(FFR_MPIEXEC).empty()) GTEST_SKIP() << "built without MPI";
  const fs::path dir = fs::temp_directory_path() / ("ffr_mpi_fail_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  // Alpha 0's run folder (rank 1's item) holds a run with another seed: that rank fails.
  const Outcome first = shell(tiny_sweep(dir / "a"));
  ASSERT_EQ(first.status, 0) << first.output;
  fs::create_directories(dir / "b" / "runs");
  fs::copy(dir / "a" / "runs" / "fixed-alpha1-r2t-s1", dir / "b" / "runs" / "fixed-alpha0-r2t-s1");
  const Outcome failed = shell(mpirun(2) + tiny_sweep(dir / "b"));
  EXPECT_NE(failed.status, 0) << failed.output;
  EXPECT_THAT(failed.output, HasSubstr("ffr: error: rank 1: run folder"));
  EXPECT_THAT(failed.output, HasSubstr("fixed-alpha0-r2t-s1"));
  std::size_t printed = 0;
  for (auto at = failed.output.find("ffr: error:"); at != std::string::npos; at = failed.output.find("ffr: error:", at + 1)) {
    ++printed;
  }
  EXPECT_EQ(printed, 1u) << "every rank learns the failure; only the root prints it\n" << failed.output;
  fs::remove_all(dir);
}

/// The pid of MPI rank `rank` among the processes whose command line mentions `marker`
/// (-1 when there is none yet): Open MPI puts the rank into each rank's environment.
pid_t rank_pid(int rank, const std::string& marker) {
  const std::string wanted = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const fs::directory_entry& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || !std::all_of(name.begin(), name.end(), ::isdigit)) continue;
    if (read_text(entry.path() / "cmdline").find(marker) == std::string::npos) continue;
    std::string environment = read_text(entry.path() / "environ");
    std::replace(environment.begin(), environment.end(), '\0', '\n');
    if (("\n" + environment).find("\n" + wanted + "\n") != std::string::npos) return std::stoi(name);
  }
  return -1;
}

TEST(Mpi, ARankKilledMidSweepStopsTheJobAndARerunReusesWhatFinished) {
  if (std::string(FFR_MPIEXEC).empty()) GTEST_SKIP() << "built without MPI";
  const fs::path dir = fs::temp_directory_path() / ("ffr_mpi_kill_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string alphas = "-1,-0.5,0,0.5,1";
  const std::string sweep = tiny_sweep(dir / "sweep", alphas, 20000);
  const Outcome serial = shell(tiny_sweep(dir / "serial", alphas, 20000));
  ASSERT_EQ(serial.status, 0) << serial.output;

  FILE* job = popen((mpirun(2) + sweep + " 2>&1").c_str(), "r");
  ASSERT_NE(job, nullptr);
  // Rank 1 is killed once the first run of the sweep is evaluated.
  const auto finished_one = [&] {
    std::error_code ec;
    for (const fs::directory_entry& run : fs::directory_iterator(dir / "sweep" / "runs", ec)) {
      if (fs::exists(run.path() / "evaluation.json")) return true;
    }
    return false;
  };
  pid_t victim = -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
  while ((victim < 0 || !finished_one()) && std::chrono::steady_clock::now() < deadline) {
    if (victim < 0) victim = rank_pid(1, (dir / "sweep").string());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_GT(victim, 0) << "rank 1 never appeared";
  ::kill(victim, SIGKILL);
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, job) != nullptr) output += buffer;
  const int status = pclose(job);
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << output;
  // Open MPI's launcher names the rank that died and aborts the others.
  EXPECT_THAT(output, HasSubstr("process rank 1")) << output;
  EXPECT_THAT(output, HasSubstr("signal 9")) << output;
  EXPECT_FALSE(fs::exists(dir / "sweep" / "sweep.csv")) << "no results from a job that lost a rank";

  const Outcome rerun = shell(mpirun(2) + sweep);
  ASSERT_EQ(rerun.status, 0) << rerun.output;
  EXPECT_EQ(read_text(dir / "sweep" / "sweep.csv"), read_text(dir / "serial" / "sweep.csv"));
  const nlohmann::json manifest = nlohmann::json::parse(read_text(dir / "sweep" / "manifest.json"));
  int reused = 0;
  for (const nlohmann::json& rank : manifest.at("ranks")) reused += rank["work"]["reused"].get<int>();
  EXPECT_GE(reused, 1) << "the runs finished before the kill are reused\n" << manifest.dump(2);
  fs::remove_all(dir);
}

}  // namespace

// One training shared among ranks (data-parallel PPO, docs/scaling.md).
namespace {

/// A tiny training: 6 modules, 40-step episodes, 4 worlds, a checkpoint every iteration.
std::string tiny_train(const fs::path& out, int steps = 3000, const std::string& extra = "") {
  return std::string(FFR_BINARY) +
         " train --task r2t --modules 6 --set episode.t_max=40 --set learn.worlds=4 --set learn.env_threads=1"
         " --set learn.hidden=16 --set learn.minibatch=64 --set learn.checkpoint_every=1 --seed 5 --steps " +
         std::to_string(steps) + " " + extra + " --out " + out.string();
}

/// The pid of the launcher whose command line mentions `marker`, or -1.
pid_t launcher_pid(const std::string& marker) {
  for (const fs::directory_entry& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || !std::all_of(name.begin(), name.end(), ::isdigit)) continue;
    const std::string command = read_text(entry.path() / "cmdline");
    if (command.rfind(FFR_MPIEXEC, 0) == 0 && command.find(marker) != std::string::npos) return std::stoi(name);
  }
  return -1;
}

/// The iteration of the checkpoint in `run` (0 when there is none yet), from its metrics.
int checkpointed_iterations(const fs::path& run) {
  std::istringstream in(read_text(run / "metrics.csv"));
  int rows = -1;
  for (std::string line; std::getline(in, line);) ++rows;
  return std::max(rows, 0);
}

/// Starts `job` in the background, waits until `run` has `iterations` checkpointed, sends
/// `signal` to the process `victim` finds, and returns everything the job printed and its status.
template <class Victim>
Outcome interrupt(const std::string& job, const fs::path& run, int iterations, int signal, Victim victim) {
  FILE* pipe = popen((job + " 2>&1").c_str(), "r");
  pid_t pid = -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while ((pid < 0 || checkpointed_iterations(run) < iterations) && std::chrono::steady_clock::now() < deadline) {
    if (pid < 0) pid = victim();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (pid > 0) ::kill(pid, signal);
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, pid > 0 ? output : "the victim never appeared\n" + output};
}

TEST(MpiTrain, TwoRanksRepeatBitForBitAndOneRankIsThePlainRun) {
  if (std::string(FFR_MPIEXEC).empty()) GTEST_SKIP() << "built without MPI";
  const fs::path dir = fs::temp_directory_path() / ("ffr_mpi_train_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  for (const char* run : {"a", "b"}) {
    const Outcome two = shell(mpirun(2) + tiny_train(dir / run));
    ASSERT_EQ(two.status, 0) << two.output;
    EXPECT_THAT(two.output, HasSubstr("data-parallel over 2 processes: 2 worlds each")) << two.output;
  }
  EXPECT_EQ(seeded_metrics(dir / "a"), seeded_metrics(dir / "b"));
  const nlohmann::json settings = nlohmann::json::parse(read_text(dir / "a" / "settings.json"));
  EXPECT_EQ(settings.at("processes"), 2);
  EXPECT_EQ(settings.at("settings").at("learn").at("worlds"), 4) << "learn.worlds is the total";
  const std::string header = read_text(dir / "a" / "metrics.csv").substr(0, 400);
  EXPECT_THAT(header, HasSubstr("comm_bytes"));

  const Outcome one = shell(mpirun(1) + tiny_train(dir / "one"));
  ASSERT_EQ(one.status, 0) << one.output;
  const Outcome plain = shell(tiny_train(dir / "plain"));
  ASSERT_EQ(plain.status, 0) << plain.output;
  EXPECT_EQ(seeded_metrics(dir / "one"), seeded_metrics(dir / "plain"));
  EXPECT_NE(seeded_metrics(dir / "a"), seeded_metrics(dir / "plain")) << "the second rank draws its own actions";
  fs::remove_all(dir);
}

TEST(MpiTrain, WorldsThatDoNotDivideAmongTheRanksAreRefusedOnce) {
  if (std::string(FFR_MPIEXEC).empty()) GTEST_SKIP() << "built without MPI";
  const fs::path dir = fs::temp_directory_path() / ("ffr_mpi_divide_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Outcome refused = shell(mpirun(2) + tiny_train(dir / "run", 3000, "--set learn.worlds=3"));
  EXPECT_NE(refused.status, 0) << refused.output;
  const std::string message = "learn.worlds = 3 does not divide among 2 processes";
  EXPECT_THAT(refused.output, HasSubstr(message));
  EXPECT_EQ(refused.output.find(message), refused.output.rfind(message)) << "printed once\n" << refused.output;
  EXPECT_FALSE(fs::exists(dir / "run" / "settings.json"));
  fs::remove_all(dir);
}

TEST(MpiTrain, InterruptingTheLauncherSavesOnceAndTheResumeRejoinsTheUninterruptedRun) {
  if (std::string(FFR_MPIEXEC).empty()) GTEST_SKIP() << "built without MPI";
  const fs::path dir = fs::temp_directory_path() / ("ffr_mpi_stop_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Outcome straight = shell(mpirun(2) + tiny_train(dir / "straight", 30000));
  ASSERT_EQ(straight.status, 0) << straight.output;
  const std::string run = (dir / "run").string();
  const Outcome stopped = interrupt(mpirun(2) + tiny_train(run, 30000), run, 3, SIGINT, [&] { return launcher_pid(run); });
  const std::string saved = "interrupted: checkpoint saved at iteration";
  ASSERT_THAT(stopped.output, HasSubstr(saved));
  EXPECT_EQ(stopped.output.find(saved), stopped.output.rfind(saved)) << "saved once\n" << stopped.output;

  const Outcome wrong = shell(mpirun(1) + std::string(FFR_BINARY) + " train --resume " + run);
  EXPECT_NE(wrong.status, 0);
  EXPECT_THAT(wrong.output, HasSubstr("was trained on 2 processes and resumes on as many (this job has 1)"));
  const Outcome resumed = shell(mpirun(2) + std::string(FFR_BINARY) + " train --resume " + run);
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_EQ(seeded_metrics(run), seeded_metrics(dir / "straight"));
  fs::remove_all(dir);
}

TEST(MpiTrain, ARankKilledMidTrainingStopsTheJobAndTheCheckpointStillResumes) {
  if (std::string(FFR_MPIEXEC).empty()) GTEST_SKIP() << "built without MPI";
  const fs::path dir = fs::temp_directory_path() / ("ffr_mpi_killed_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Outcome straight = shell(mpirun(2) + tiny_train(dir / "straight", 30000));
  ASSERT_EQ(straight.status, 0) << straight.output;
  const std::string run = (dir / "run").string();
  const Outcome killed = interrupt(mpirun(2) + tiny_train(run, 30000), run, 3, SIGKILL, [&] { return rank_pid(1, run); });
  EXPECT_NE(killed.status, 0) << killed.output;
  EXPECT_THAT(killed.output, HasSubstr("process rank 1")) << killed.output;
  EXPECT_THAT(killed.output, HasSubstr("signal 9")) << killed.output;

  const Outcome resumed = shell(mpirun(2) + std::string(FFR_BINARY) + " train --resume " + run);
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_EQ(seeded_metrics(run), seeded_metrics(dir / "straight"));
  fs::remove_all(dir);
}

}  // namespace
