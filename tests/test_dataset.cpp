// Demonstration datasets: what is recorded is what the simulator did, conflicting
// episodes are dropped and counted, the file reads back, and bad files fail clearly.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "analysis/dataset.hpp"
#include "env/controller.hpp"
#include "env/env.hpp"
#include "core/error.hpp"
#include "env/rng.hpp"
#include "env/task.hpp"

namespace ffr {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

EnvSettings settings_with(int t_max) {
  EnvSettings s;
  s.task.name = "r2t";
  s.task.modules = 12;
  s.episode.t_max = t_max;
  return s;
}

std::shared_ptr<const Task> task_named(const std::string& name, const EnvSettings& s) {
  TaskSettings t = s.task;
  t.name = name;
  return std::make_shared<Task>(make_task(t, s.world.radius));
}

DatasetOptions options_with(int episodes, std::uint64_t seed, const std::string& planner) {
  DatasetOptions o;
  o.episodes = episodes;
  o.seed = seed;
  o.planner = planner;
  return o;
}

/// Plays one episode step by step, independently of the recorder.
struct Replay {
  std::vector<float> obs, actions, rewards;
  std::vector<std::uint8_t> dones;
  int steps = 0;
  bool truncated = false;
  bool conflicts = false;
};

Replay replay(std::shared_ptr<const Task> task, const EnvSettings& s, Controller& controller, std::uint64_t seed) {
  Env env(std::move(task), s);
  std::vector<float> actions(static_cast<std::size_t>(env.size()) * Env::kActionSize);
  Replay r;
  env.reset(seed);
  controller.begin_episode(env, seed);
  while (!env.done()) {
    r.obs.insert(r.obs.end(), env.observations().begin(), env.observations().end());
    controller.act(env, actions);
    r.actions.insert(r.actions.end(), actions.begin(), actions.end());
    env.step(actions);
    r.rewards.insert(r.rewards.end(), env.rewards().begin(), env.rewards().end());
    for (int i = 0; i < env.size(); ++i) {
      r.dones.push_back(env.done() || (env.terminated_modules() & module_bit(i)) ? 1 : 0);
    }
    ++r.steps;
  }
  r.truncated = env.truncated();
  r.conflicts = !env.events().empty();
  return r;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

/// Holds every latch and pushes all modules the same way with out-of-range motor
/// commands (no relative motion, so no conflict), except in every second episode, where
/// all modules let go at the first step: the start is a spanning tree, so that splits it.
class AlternatingController final : public Controller {
 public:
  static constexpr float kPush = 2.0f;

  void begin_episode(Env&, std::uint64_t) override {
    ++episode_;
    first_step_ = true;
  }
  void act(const Env& env, std::span<float> actions) override {
    const bool release = episode_ % 2 == 0 && first_step_;
    for (int i = 0; i < env.size(); ++i) {
      actions[3 * i] = kPush;
      actions[3 * i + 1] = 0.0f;
      actions[3 * i + 2] = release ? -1.0f : 0.25f;
    }
    first_step_ = false;
  }

 private:
  int episode_ = 0;
  bool first_step_ = true;
};

/// Fails mid-episode, as a planner with no solution would.
class FailingController final : public Controller {
 public:
  void act(const Env&, std::span<float>) override {
    if (++calls_ == 3) throw Error("planner found no path");
  }

 private:
  int calls_ = 0;
};

class DatasetFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ffr_dataset_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
    return names;
  }
  /// A small valid dataset of idle episodes, to damage in the error tests.
  std::string small_dataset(const std::string& name) const {
    const EnvSettings s = settings_with(5);
    auto idle = make_controller("idle");
    record_dataset(file(name), {task_named("r2t", s)}, s, *idle, options_with(2, 3, "idle"), false);
    return file(name);
  }

  fs::path dir_;
};

void expect_read_error(const std::string& path, const std::string& fragment) {
  try {
    read_dataset(path);
    ADD_FAILURE() << "reading " << path << " did not fail";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr(fragment));
  }
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

TEST_F(DatasetFile, GreedyRoundTripEqualsReplay) {
  const EnvSettings s = settings_with(300);
  const auto task = task_named("r2t", s);
  GreedyController greedy;
  DatasetOptions o = options_with(3, 11, "greedy");
  o.attributes = {
      {"command", "ffr dataset --planner greedy"}, {"note", ""}, {"unicode", "α ≥ 0"},
      {"time_limit", 1.5}, {"retries", 3}, {"methods", {"a", "b"}}};
  const DatasetStats stats = record_dataset(file("demos.h5"), {task}, s, greedy, o, false);
  EXPECT_EQ(stats.requested, 3);
  EXPECT_EQ(stats.kept + stats.dropped_conflict, 3);
  ASSERT_GE(stats.kept, 1);
  EXPECT_EQ(listing(), std::vector<std::string>{"demos.h5"});  // the temporary file is gone

  const Dataset d = read_dataset(file("demos.h5"));
  const DatasetManifest& m = d.manifest;
  EXPECT_EQ(m.planner, "greedy");
  EXPECT_EQ(m.tasks, std::vector<std::string>{"r2t"});
  EXPECT_EQ(m.seed, 11u);
  EXPECT_EQ(m.episodes_per_task, 3);
  EXPECT_EQ(m.kept, stats.kept);
  EXPECT_EQ(m.dropped_conflict, stats.dropped_conflict);
  EnvSettings stored;
  from_json(m.settings, stored);
  EXPECT_EQ(nlohmann::json(stored), nlohmann::json(s));
  EXPECT_TRUE(m.versions.contains("ffr"));
  EXPECT_EQ(m.attributes.at("command"), "ffr dataset --planner greedy");
  EXPECT_EQ(m.attributes.at("note"), "");
  EXPECT_EQ(m.attributes.at("unicode"), "α ≥ 0");
  EXPECT_DOUBLE_EQ(m.attributes.at("time_limit").get<double>(), 1.5);
  EXPECT_EQ(m.attributes.at("retries"), 3);
  EXPECT_EQ(nlohmann::json::parse(m.attributes.at("methods").get<std::string>()), nlohmann::json({"a", "b"}));

  Env env(task, s);
  EXPECT_EQ(m.obs_size, env.observation_size());
  ASSERT_EQ(static_cast<int>(d.episodes.size()), stats.kept);
  std::int64_t steps = 0;
  std::size_t next_seed = 0;
  for (const DemoEpisode& e : d.episodes) {
    EXPECT_EQ(e.task, "r2t");
    EXPECT_EQ(e.modules, 12);
    EXPECT_EQ(e.obs_size, env.observation_size());
    ASSERT_GT(e.steps, 0);
    const auto rows = static_cast<std::size_t>(e.steps) * 12;
    EXPECT_EQ(e.obs.size(), rows * static_cast<std::size_t>(env.observation_size()));
    EXPECT_EQ(e.actions.size(), rows * 3);
    EXPECT_EQ(e.rewards.size(), rows);
    EXPECT_EQ(e.dones.size(), rows);
    // Kept episodes keep their order among the seeds the run drew.
    while (next_seed < 3 && episode_seed(11, 0, next_seed) != e.seed) ++next_seed;
    ASSERT_LT(next_seed, 3u) << "unexpected seed " << e.seed;
    ++next_seed;

    GreedyController fresh;
    const Replay r = replay(task, s, fresh, e.seed);
    EXPECT_FALSE(r.conflicts);
    EXPECT_EQ(e.steps, r.steps);
    EXPECT_EQ(e.truncated, r.truncated);
    EXPECT_TRUE(same_bits(e.obs, r.obs));
    EXPECT_TRUE(same_bits(e.actions, r.actions));
    EXPECT_TRUE(same_bits(e.rewards, r.rewards));
    EXPECT_EQ(e.dones, r.dones);
    // Once a module is done it stays done, and every module is done after the last step.
    for (std::size_t k = 12; k < e.dones.size(); ++k) EXPECT_GE(e.dones[k], e.dones[k - 12]);
    for (std::size_t k = e.dones.size() - 12; k < e.dones.size(); ++k) EXPECT_EQ(e.dones[k], 1);
    steps += e.steps;
  }
  EXPECT_EQ(stats.kept_steps, steps);
}

TEST_F(DatasetFile, EpisodesWithConflictsAreDroppedAndCounted) {
  EnvSettings s = settings_with(15);
  const auto task = task_named("r2t", s);
  AlternatingController controller;
  const DatasetStats stats =
      record_dataset(file("demos.h5"), {task}, s, controller, options_with(4, 5, "alternating"), false);
  EXPECT_EQ(stats.requested, 4);
  EXPECT_EQ(stats.kept, 2);
  EXPECT_EQ(stats.dropped_conflict, 2);

  const Dataset d = read_dataset(file("demos.h5"));
  EXPECT_EQ(d.manifest.kept, 2);
  EXPECT_EQ(d.manifest.dropped_conflict, 2);
  ASSERT_EQ(d.episodes.size(), 2u);
  EXPECT_EQ(d.episodes[0].seed, episode_seed(5, 0, 0));
  EXPECT_EQ(d.episodes[1].seed, episode_seed(5, 0, 2));
  for (const DemoEpisode& e : d.episodes) {
    EXPECT_EQ(e.steps, 15);
    EXPECT_TRUE(e.truncated);
    // The actions are stored as emitted, not as the Env clipped them.
    for (std::size_t i = 0; i < e.actions.size(); i += 3) ASSERT_EQ(e.actions[i], AlternatingController::kPush);
  }
}

TEST_F(DatasetFile, RandomActionsConflictAndAreDropped) {
  const EnvSettings s = settings_with(40);
  const auto task = task_named("r2t", s);
  auto random = make_controller("random");
  const DatasetStats stats = record_dataset(file("demos.h5"), {task}, s, *random, options_with(4, 2, "random"), false);
  EXPECT_GE(stats.dropped_conflict, 1);
  EXPECT_EQ(stats.kept + stats.dropped_conflict, 4);
  const Dataset d = read_dataset(file("demos.h5"));
  ASSERT_EQ(static_cast<int>(d.episodes.size()), stats.kept);
  for (const DemoEpisode& e : d.episodes) {
    auto fresh = make_controller("random");
    EXPECT_FALSE(replay(task, s, *fresh, e.seed).conflicts);
  }
}

TEST_F(DatasetFile, SeveralTasksInOrderWithTheirSeeds) {
  const EnvSettings s = settings_with(6);
  auto idle = make_controller("idle");
  const DatasetStats stats = record_dataset(file("demos.h5"), {task_named("r2t", s), task_named("r2a", s)}, s, *idle,
                                            options_with(2, 9, "idle"), false);
  EXPECT_EQ(stats.kept, 4);
  const Dataset d = read_dataset(file("demos.h5"));
  EXPECT_EQ(d.manifest.tasks, (std::vector<std::string>{"r2t", "r2a"}));
  ASSERT_EQ(d.episodes.size(), 4u);
  const std::vector<std::string> tasks = {"r2t", "r2t", "r2a", "r2a"};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(d.episodes[k].task, tasks[k]);
    EXPECT_EQ(d.episodes[k].seed, episode_seed(9, k / 2, k % 2));
    EXPECT_EQ(d.episodes[k].steps, 6);
    // Idle modules never terminate: only the end of the episode marks them done.
    for (std::size_t j = 0; j < d.episodes[k].dones.size(); ++j) {
      EXPECT_EQ(d.episodes[k].dones[j], j >= 5 * 12 ? 1 : 0);
    }
  }
}

TEST_F(DatasetFile, RecordingReplacesAnExistingFile) {
  small_dataset("demos.h5");
  const EnvSettings s = settings_with(4);
  auto idle = make_controller("idle");
  record_dataset(file("demos.h5"), {task_named("r2a", s)}, s, *idle, options_with(1, 4, "idle"), false);
  const Dataset d = read_dataset(file("demos.h5"));
  ASSERT_EQ(d.episodes.size(), 1u);
  EXPECT_EQ(d.episodes[0].task, "r2a");
}

TEST_F(DatasetFile, MissingFileIsNamed) { expect_read_error(file("absent.h5"), "no such file"); }

TEST_F(DatasetFile, GarbageFileIsNamed) {
  write_bytes(file("garbage.h5"), "this is not HDF5 at all\n");
  expect_read_error(file("garbage.h5"), "not an HDF5 file");
}

TEST_F(DatasetFile, TruncatedFileIsNamed) {
  const std::string path = small_dataset("demos.h5");
  const std::string bytes = read_bytes(path);
  write_bytes(path, bytes.substr(0, bytes.size() / 2));
  expect_read_error(path, "cannot read dataset");
}

TEST_F(DatasetFile, ForeignHdf5FileIsNamed) {
  // A valid HDF5 file whose format attribute says something else: the attribute text is
  // stored verbatim (uncompressed) in the file, so it can be rewritten in place.
  const std::string path = small_dataset("demos.h5");
  std::string bytes = read_bytes(path);
  const std::size_t at = bytes.find("ffr-demonstrations");
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, 3, "xyz");
  write_bytes(path, bytes);
  expect_read_error(path, "not an ffr demonstration dataset");
}

TEST_F(DatasetFile, FilesThatCrashLibhdf5AreRefused) {
  // Found by fuzzing: libhdf5 1.10 follows corrupt addresses in these files. The first
  // crashes it in every build; whether the second crashes or fails cleanly depends on
  // what the corrupt address points at. Either way the reader must refuse the file.
  const std::string corpus = std::string(FFR_SOURCE_DIR) + "/tests/fuzz/corpus/dataset/";
  ASSERT_TRUE(fs::exists(corpus + "regression-hdf5-segv-H5HG_read.h5"));
  expect_read_error(corpus + "regression-hdf5-segv-H5HG_read.h5", "it crashed the process that read it");
  ASSERT_TRUE(fs::exists(corpus + "regression-hdf5-segv-H5A__close.h5"));
  expect_read_error(corpus + "regression-hdf5-segv-H5A__close.h5", "cannot read dataset");
  // This one made the reader allocate without bound, until the child's budget capped it.
  ASSERT_TRUE(fs::exists(corpus + "regression-hdf5-unbounded-allocation.h5"));
  expect_read_error(corpus + "regression-hdf5-unbounded-allocation.h5", "cannot read dataset");
}

TEST_F(DatasetFile, UnwritablePathIsNamed) {
  write_bytes(file("plain"), "a file, not a folder");
  const EnvSettings s = settings_with(4);
  auto idle = make_controller("idle");
  for (const std::string& path : {file("plain") + "/demos.h5", dir_.string()}) {
    try {
      record_dataset(path, {task_named("r2t", s)}, s, *idle, options_with(1, 1, "idle"), false);
      ADD_FAILURE() << "writing " << path << " did not fail";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(path));
    }
  }
  EXPECT_EQ(listing(), std::vector<std::string>{"plain"});  // no temporary file left behind
}

TEST_F(DatasetFile, FailingControllerLeavesNoFile) {
  const EnvSettings s = settings_with(10);
  FailingController failing;
  EXPECT_THROW(
      {
        try {
          record_dataset(file("demos.h5"), {task_named("r2t", s)}, s, failing, options_with(1, 1, "p"), false);
        } catch (const Error& e) {
          EXPECT_STREQ(e.what(), "planner found no path");
          throw;
        }
      },
      Error);
  EXPECT_TRUE(listing().empty());
}

TEST_F(DatasetFile, BadOptionsAreRejected) {
  const EnvSettings s = settings_with(4);
  const auto task = task_named("r2t", s);
  auto idle = make_controller("idle");
  DatasetOptions no_planner = options_with(1, 1, "");
  EXPECT_THROW(record_dataset(file("a.h5"), {task}, s, *idle, no_planner, false), Error);
  DatasetOptions no_episodes = options_with(0, 1, "idle");
  EXPECT_THROW(record_dataset(file("a.h5"), {task}, s, *idle, no_episodes, false), Error);
  DatasetOptions reserved = options_with(1, 1, "idle");
  reserved.attributes = {{"kept", 7}};
  EXPECT_THROW(record_dataset(file("a.h5"), {task}, s, *idle, reserved, false), Error);
  EXPECT_THROW(record_dataset(file("a.h5"), {}, s, *idle, options_with(1, 1, "idle"), false), Error);
  EXPECT_TRUE(listing().empty());
}

}  // namespace
}  // namespace ffr
