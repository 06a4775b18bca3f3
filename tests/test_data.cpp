// The files shipped in data/ are what the code would make, and load cleanly.
#include <gtest/gtest.h>

#include <fstream>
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

TEST(Data, DefaultConfigHoldsEveryDefault) {
  const EnvSettings loaded = load_env_settings(std::string(FFR_SOURCE_DIR) + "/data/configs/default.json", {});
  nlohmann::json a, b;
  to_json(a, loaded);
  to_json(b, EnvSettings{});
  EXPECT_EQ(a, b);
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
