// The files shipped in data/ are what the code would make, and load cleanly.
#include <gtest/gtest.h>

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

}  // namespace
