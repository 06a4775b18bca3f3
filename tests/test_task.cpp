#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "env/env.hpp"
#include "env/shape_io.hpp"
#include "env/shapes.hpp"
#include "env/task.hpp"
#include "scratch.hpp"

namespace ffr {
namespace {

using ::testing::HasSubstr;

double assignment_cost(const Task& task) {
  double total = 0.0;
  for (int i = 0; i < task.size(); ++i) total += (task.start.positions[i] - task.goal[i]).squaredNorm();
  return total;
}

double brute_force_cost(const Configuration& start, const Configuration& target) {
  std::vector<int> slot(static_cast<std::size_t>(start.size()));
  std::iota(slot.begin(), slot.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double total = 0.0;
    for (int i = 0; i < start.size(); ++i) total += (start.positions[i] - target.positions[slot[i]]).squaredNorm();
    best = std::min(best, total);
  } while (std::next_permutation(slot.begin(), slot.end()));
  return best;
}

/// Everything a task promises about its assignment and target topology.
void expect_consistent(const Task& task) {
  const int n = task.size();
  ASSERT_EQ(task.target.size(), n);
  ASSERT_EQ(static_cast<int>(task.slot_of_module.size()), n);
  ASSERT_EQ(static_cast<int>(task.goal.size()), n);
  ASSERT_EQ(static_cast<int>(task.target_parent.size()), n);

  std::vector<int> slots = task.slot_of_module;
  std::sort(slots.begin(), slots.end());
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  ASSERT_EQ(slots, all) << "slots are not a permutation";

  for (int i = 0; i < n; ++i) {
    const int slot = task.slot_of_module[i];
    EXPECT_EQ(task.goal[i], task.target.positions[slot]);
    const int slot_parent = task.target.parents[slot];
    if (slot_parent == kNoParent) {
      EXPECT_EQ(task.target_parent[i], kNoParent);
    } else {
      ASSERT_NE(task.target_parent[i], kNoParent);
      EXPECT_EQ(task.slot_of_module[task.target_parent[i]], slot_parent);
      EXPECT_TRUE(task.target_links.linked(i, task.target_parent[i]));
    }
  }
  const LinkGraph slot_links = LinkGraph::from_parents(task.target.parents);
  EXPECT_EQ(task.target_links.edge_count(), slot_links.edge_count());
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      EXPECT_EQ(task.target_links.linked(i, j), slot_links.linked(task.slot_of_module[i], task.slot_of_module[j]));
    }
  }
}

void expect_error(const auto& action, const std::vector<std::string>& fragments) {
  try {
    action();
    FAIL() << "no error";
  } catch (const Error& e) {
    for (const std::string& fragment : fragments) EXPECT_THAT(e.what(), HasSubstr(fragment));
  }
}

TEST(NamedTasks, JoinTheRectangleToEachTarget) {
  const std::span<const NamedTask> tasks = named_tasks();
  ASSERT_EQ(tasks.size(), 3U);
  EXPECT_EQ(tasks[0].name, "r2t");
  EXPECT_EQ(tasks[0].target, "triangle");
  EXPECT_EQ(tasks[1].name, "r2a");
  EXPECT_EQ(tasks[1].target, "arrow");
  EXPECT_EQ(tasks[2].name, "r2phi");
  EXPECT_EQ(tasks[2].target, "phi");
  for (const NamedTask& task : tasks) EXPECT_EQ(task.start, "rectangle");
}

TEST(MakeTask, NamedTasksAreConsistentAtEverySize) {
  for (const NamedTask& named : named_tasks()) {
    for (const int n : {6, 12, 20, 37, 64}) {
      TaskSettings settings;
      settings.name = std::string(named.name);
      settings.modules = n;
      const Task task = make_task(settings, 0.5);
      SCOPED_TRACE(settings.name + " N=" + std::to_string(n));
      EXPECT_EQ(task.name, named.name);
      EXPECT_EQ(task.size(), n);
      EXPECT_EQ(task.start.name, named.start);
      EXPECT_EQ(task.target.name, named.target);
      EXPECT_NEAR((task.target.centroid() - task.start.centroid()).norm(), 0.0, 1e-9);
      expect_consistent(task);
    }
  }
}

TEST(MakeTask, GoalsArePermutationOfTargetPositions) {
  const Task task = make_task("r2a", make_builtin_shape("rectangle", 20), make_builtin_shape("arrow", 20), true);
  auto less = [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); };
  std::vector<Vec2> goals = task.goal;
  std::vector<Vec2> slots = task.target.positions;
  std::sort(goals.begin(), goals.end(), less);
  std::sort(slots.begin(), slots.end(), less);
  EXPECT_EQ(goals, slots);
}

TEST(MakeTask, TargetCentroidMovesOntoTheStartsOnlyWhenAsked) {
  Configuration start = make_builtin_shape("rectangle", 12);
  start.translate(Vec2(5.0, -3.0));
  const Configuration target = make_builtin_shape("triangle", 12);

  const Task centred = make_task("moved", start, target, true);
  EXPECT_NEAR((centred.target.centroid() - Vec2(5.0, -3.0)).norm(), 0.0, 1e-9);
  expect_consistent(centred);

  const Task in_place = make_task("moved", start, target, false);
  EXPECT_NEAR(in_place.target.centroid().norm(), 0.0, 1e-9);
  EXPECT_EQ(in_place.target.positions, target.positions);
  expect_consistent(in_place);
}

TEST(MakeTask, AssignmentIsMinimalForSixModules) {
  // Built-ins and hand-made shapes, with offsets so that the assignment is not the identity.
  Configuration line;
  line.name = "line";
  for (int i = 0; i < 6; ++i) {
    line.positions.emplace_back(i - 2.5, 0.0);
    line.parents.push_back(i == 0 ? kNoParent : i - 1);
  }
  Configuration zigzag;
  zigzag.name = "zigzag";
  for (int i = 0; i < 6; ++i) {
    zigzag.positions.emplace_back(0.5 * i, i % 2 == 0 ? 0.0 : 0.8660254037844386);
    zigzag.parents.push_back(i == 0 ? kNoParent : i - 1);
  }
  std::vector<Configuration> shapes{line, zigzag};
  for (std::string_view name : builtin_shape_names()) shapes.push_back(make_builtin_shape(name, 6));

  for (const Configuration& start : shapes) {
    for (const Configuration& target : shapes) {
      for (const bool centre : {true, false}) {
        Configuration shifted = target;
        shifted.translate(Vec2(0.7, -0.4));
        const Task task = make_task("custom", start, shifted, centre);
        SCOPED_TRACE(start.name + " -> " + target.name + (centre ? " centred" : ""));
        expect_consistent(task);
        EXPECT_NEAR(assignment_cost(task), brute_force_cost(task.start, task.target), 1e-9);
      }
    }
  }
}

TEST(MakeTask, SizeMismatchIsAnError) {
  expect_error([] { make_task("x", make_builtin_shape("rectangle", 12), make_builtin_shape("triangle", 20), true); },
               {"start 'rectangle' has 12 modules but target 'triangle' has 20"});
}

TEST(MakeTask, InvalidConfigurationIsAnError) {
  Configuration broken = make_builtin_shape("triangle", 6);
  broken.parents[2] = 2;
  expect_error([&] { make_task("x", make_builtin_shape("rectangle", 6), broken, true); },
               {"target 'triangle' is not a valid configuration", "module 2 is its own parent"});
}

TEST(MakeTask, UnknownTaskNameIsAnError) {
  TaskSettings settings;
  settings.name = "r2x";
  expect_error([&] { make_task(settings, 0.5); }, {"unknown task 'r2x'", "r2t, r2a, r2phi", "custom"});
}

TEST(MakeTask, CustomTaskUsesItsShapes) {
  TaskSettings settings;
  settings.name = "custom";
  settings.start = "phi";
  settings.target = "arrow";
  settings.modules = 15;
  const Task task = make_task(settings, 0.5);
  EXPECT_EQ(task.start.name, "phi");
  EXPECT_EQ(task.target.name, "arrow");
  EXPECT_EQ(task.size(), 15);
  expect_consistent(task);
}

TEST(MakeTask, CustomTaskWithUnknownShapeIsAnError) {
  TaskSettings settings;
  settings.name = "custom";
  settings.start = "rectangle";
  settings.target = "hexagon";
  expect_error([&] { make_task(settings, 0.5); }, {"unknown shape 'hexagon'"});
  settings.target = "";
  expect_error([&] { make_task(settings, 0.5); }, {"task.start and task.target"});
}

TEST(MakeTask, BuiltinShapesFollowTheWorldRadius) {
  TaskSettings settings;
  settings.name = "r2phi";
  settings.modules = 20;
  const Task task = make_task(settings, 0.4);
  EXPECT_DOUBLE_EQ(task.start.radius, 0.4);
  EXPECT_DOUBLE_EQ(task.target.radius, 0.4);
  EXPECT_NEAR((task.target.positions[0] - task.target.positions[1]).norm(), 0.8, 1e-9);
  expect_consistent(task);
}

using CustomTaskFiles = test::ScratchFolder;

TEST_F(CustomTaskFiles, ShapeFilesAreLoadedAndChecked) {
  Configuration bent = make_builtin_shape("arrow", 12);
  bent.name = "bent";
  save_configuration(bent, file("bent.json"));

  TaskSettings settings;
  settings.name = "custom";
  settings.start = "rectangle";
  settings.target = file("bent.json");
  settings.modules = 12;
  const Task task = make_task(settings, 0.5);
  EXPECT_EQ(task.target.name, "bent");
  expect_consistent(task);

  // A built-in paired with a file takes the file's module count.
  settings.modules = 20;
  EXPECT_EQ(make_task(settings, 0.5).size(), 12);
  EXPECT_EQ(make_task(settings, 0.5).name, "rectangle:bent");

  // Two files must agree.
  save_configuration(make_builtin_shape("triangle", 20), file("big.json"));
  settings.start = file("big.json");
  expect_error([&] { make_task(settings, 0.5); }, {"has 20 modules but", "has 12"});
  settings.start = "rectangle";

  settings.modules = 12;
  expect_error([&] { make_task(settings, 0.3); }, {"'" + file("bent.json") + "'", "radius"});
}

TaskSettings random_family(int modules) {
  TaskSettings settings;
  settings.name = "random";
  settings.modules = modules;
  return settings;
}

/// The seeds of the two random shapes named in a drawn task's name,
/// "random-n<N>-s<seed>[-h<H>]:random-n<N>-s<seed>[-h<H>]".
std::vector<std::uint64_t> drawn_seeds(const std::string& name) {
  std::vector<std::uint64_t> seeds;
  for (std::size_t at = name.find("-s"); at != std::string::npos; at = name.find("-s", at + 2)) {
    seeds.push_back(std::stoull(name.substr(at + 2)));
  }
  return seeds;
}

TEST(TaskFamily, EachEpisodeSeedDrawsItsOwnValidPairAndTheSameSeedTheSamePair) {
  const TaskSettings settings = random_family(20);
  EXPECT_TRUE(is_task_family(settings));
  EXPECT_FALSE(is_task_family(TaskSettings{}));
  const Task first = draw_task(settings, 0.5, 41);
  const Task again = draw_task(settings, 0.5, 41);
  EXPECT_EQ(first.name, again.name);
  EXPECT_EQ(first.start.positions, again.start.positions);
  EXPECT_EQ(first.goal, again.goal);
  std::set<std::string> names;
  int with_holes = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const Task task = draw_task(settings, 0.5, seed);
    ASSERT_EQ(task.size(), 20);
    expect_consistent(task);
    names.insert(task.name);
    with_holes += task.target_links.edge_count() == 20;
  }
  EXPECT_EQ(names.size(), 200u) << "no two episodes drew the same pair";
  EXPECT_GT(with_holes, 60) << "task.holes = 1: about half the targets have a hole and its loop";
  EXPECT_LT(with_holes, 140);
  EXPECT_EQ(make_task(settings, 0.5).name, "random") << "the family's representative";
}

TEST(TaskFamily, ABuiltinFixesItsSideAndTaskHolesBoundsTheDraws) {
  TaskSettings settings = random_family(14);
  settings.start = "rectangle";
  settings.holes = 0;
  const Configuration rectangle = make_builtin_shape("rectangle", 14);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const Task task = draw_task(settings, 0.5, seed);
    EXPECT_EQ(task.start.positions, rectangle.positions);
    EXPECT_EQ(task.name.rfind("rectangle:random-n14-s", 0), 0u) << task.name;
    EXPECT_EQ(task.target_links.edge_count(), 13) << "no holes, so a tree";
  }
}

using TaskFamilyFiles = test::ScratchFolder;

TEST_F(TaskFamilyFiles, AShapeFileFixesItsSideAndTheModuleCount) {
  save_configuration(make_builtin_shape("arrow", 10), file("arrow.json"));
  TaskSettings settings = random_family(30);
  settings.target = file("arrow.json");
  const Task task = draw_task(settings, 0.5, 3);
  EXPECT_EQ(task.size(), 10);
  EXPECT_EQ(task.name.rfind("random-n10-s", 0), 0u) << task.name;
}

// Training draws its shapes from seeds below kHoldoutShapeSeeds, the benchmark's from above:
// no drawn pair is a held-out pair. Small shapes can still coincide one at a time (there are
// only so many connected shapes of 8 cells); the pair is what is held out.
TEST(TaskFamily, DrawsNeverUseAHeldOutSeedNorGiveAHeldOutPair) {
  const std::string folder = std::string(FFR_SOURCE_DIR) + "/data/tasks/holdout/";
  const nlohmann::json manifest = nlohmann::json::parse(std::ifstream(folder + "holdout.json"));
  std::map<int, std::vector<std::pair<Configuration, Configuration>>> held_out;
  for (const nlohmann::json& pair : manifest.at("pairs")) {
    held_out[pair.at("modules").get<int>()].emplace_back(
        load_configuration(folder + pair.at("start").at("file").get<std::string>()),
        load_configuration(folder + pair.at("target").at("file").get<std::string>()));
  }
  int compared = 0;
  for (const auto& [n, pairs] : held_out) {
    for (std::uint64_t seed = 0; seed < 100; ++seed) {
      const Task task = draw_task(random_family(n), 0.5, seed);
      for (const std::uint64_t shape_seed : drawn_seeds(task.name)) ASSERT_LT(shape_seed, kHoldoutShapeSeeds);
      for (const auto& [start, target] : pairs) {
        const bool same_start = task.start.positions == start.positions;
        Configuration placed = task.target;
        placed.translate(-placed.centroid());
        const bool same_target = placed.positions.size() == target.positions.size() &&
                                 std::equal(placed.positions.begin(), placed.positions.end(), target.positions.begin(),
                                            [](const Vec2& a, const Vec2& b) { return (a - b).norm() < 1e-9; });
        EXPECT_FALSE(same_start && same_target) << task.name << " is a held-out pair";
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 50 * 100);
}

TEST(TaskFamily, AnEnvDrawsAtEachResetAndItsRecordKeepsTheDraw) {
  EnvSettings settings;
  settings.task = random_family(16);
  auto representative = std::make_shared<Task>(make_task(settings.task, settings.world.radius));
  Env env(representative, settings);
  EpisodeRecord record;
  env.record_into(&record);
  env.reset(7);
  const Task drawn = draw_task(settings.task, settings.world.radius, 7);
  EXPECT_EQ(env.task().name, drawn.name);
  EXPECT_EQ(record.task, drawn.name);
  EXPECT_EQ(record.goals, drawn.goal);
  EXPECT_EQ(record.target_parents, drawn.target_parent);
  for (int i = 0; i < env.size(); ++i) {
    EXPECT_LE((env.positions()[i] - drawn.start.positions[i]).norm(), settings.task.jitter * std::sqrt(2.0) + 1e-12);
  }
  env.reset(8);
  EXPECT_NE(env.task().name, drawn.name);
  EXPECT_EQ(env.size(), 16);
}

}  // namespace
}  // namespace ffr
