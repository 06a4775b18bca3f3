// The files shipped in data/ are what the code would make, and load cleanly.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "env/settings.hpp"
#include "env/shape_io.hpp"
#include "env/shapes.hpp"

namespace {

using namespace ffr;

TEST(Data, CanonicalShapesEqualTheGenerator) {
  for (std::string_view name : builtin_shape_names()) {
    for (int n : {12, 20}) {
      const std::string file = std::string(FFR_SOURCE_DIR) + "/data/shapes/" + std::string(name) + "_" +
                               std::to_string(n) + ".json";
      const Configuration shipped = load_configuration(file);
      const Configuration made = make_builtin_shape(name, n);
      ASSERT_EQ(shipped.size(), n) << file;
      EXPECT_EQ(shipped.parents, made.parents) << file;
      for (int i = 0; i < n; ++i) EXPECT_EQ(shipped.positions[i], made.positions[i]) << file << " module " << i;
    }
  }
}

// The generalist's held-out benchmark (docs/shapes.md): 50 pairs, N from 8 to 32, each
// shape the generator's output for the seed its manifest names, every seed in the range
// reserved for held-out shapes, no seed used twice.
TEST(Data, HoldoutPairsAreTheGeneratorsShapesFromReservedSeeds) {
  const std::string folder = std::string(FFR_SOURCE_DIR) + "/data/tasks/holdout/";
  const nlohmann::json manifest = nlohmann::json::parse(std::ifstream(folder + "holdout.json"));
  const nlohmann::json& pairs = manifest.at("pairs");
  ASSERT_EQ(pairs.size(), 50u);
  std::set<std::uint64_t> seeds;
  std::set<int> sizes;
  int with_holes = 0;
  for (const nlohmann::json& pair : pairs) {
    const int n = pair.at("modules").get<int>();
    sizes.insert(n);
    for (const char* role : {"start", "target"}) {
      const nlohmann::json& shape = pair.at(role);
      const auto seed = shape.at("seed").get<std::uint64_t>();
      const int holes = shape.at("holes").get<int>();
      EXPECT_GE(seed, kHoldoutShapeSeeds) << pair.at("name") << " " << role;
      EXPECT_TRUE(seeds.insert(seed).second) << "seed " << seed << " used twice";
      with_holes += holes > 0;
      const std::string file = folder + shape.at("file").get<std::string>();
      const Configuration shipped = load_configuration(file);
      const Configuration made = make_random_shape(n, seed, holes);
      ASSERT_EQ(shipped.size(), n) << file;
      EXPECT_EQ(shipped.name, made.name) << file;
      EXPECT_EQ(shipped.parents, made.parents) << file;
      EXPECT_EQ(shipped.positions, made.positions) << file;
    }
  }
  EXPECT_EQ(*sizes.begin(), 8);
  EXPECT_EQ(*sizes.rbegin(), 32);
  EXPECT_EQ(sizes.size(), 25u);
  EXPECT_EQ(with_holes, 16) << "every third target, from the third";
}

TEST(Data, DefaultConfigHoldsEveryDefault) {
  const std::string file = std::string(FFR_SOURCE_DIR) + "/data/configs/default.json";
  const EnvSettings loaded = load_env_settings(file, {});
  nlohmann::json a, b;
  to_json(a, loaded);
  to_json(b, EnvSettings{});
  EXPECT_EQ(a, b);
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(file)), b) << "the file names every setting, a new one too";
}

// A preset is a point of the dilemma study: it must name every consequence of conflicts,
// or a change of default would silently move it (the default became bounce after the study).
TEST(Data, EveryConsequencePresetNamesAllThreeConsequences) {
  struct Preset {
    const char* name;
    double break_force, restitution, conflict_cost;
  };
  for (const Preset& preset : {Preset{"paper", 0.0, 0.0, 0.0}, Preset{"impact", 15.0, 0.0, 0.0},
                               Preset{"bounce", 15.0, 0.5, 0.0}, Preset{"cost", 0.0, 0.0, 0.3},
                               Preset{"full", 15.0, 0.5, 0.1}}) {
    const std::string file = std::string(FFR_SOURCE_DIR) + "/data/configs/" + preset.name + ".json";
    std::ifstream in(file);
    const nlohmann::json raw = nlohmann::json::parse(in);
    EXPECT_TRUE(raw.at("faults").contains("latch_break_force")) << file;
    EXPECT_TRUE(raw.at("world").contains("restitution")) << file;
    EXPECT_TRUE(raw.at("reward").contains("c_c")) << file;
    EXPECT_TRUE(raw.at("reward").contains("c_s")) << file;
    const EnvSettings loaded = load_env_settings(file, {});
    EXPECT_EQ(loaded.faults.latch_break_force, preset.break_force) << file;
    EXPECT_EQ(loaded.world.restitution, preset.restitution) << file;
    EXPECT_EQ(loaded.reward.c_c, preset.conflict_cost) << file;
    EXPECT_EQ(loaded.reward.c_s, 0.0) << file << ": the presets predate the strain cost";
  }
}

}  // namespace
