#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "core/file_io.hpp"
#include "env/shape_io.hpp"
#include "env/shapes.hpp"
#include "scratch.hpp"

namespace ffr {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

class ShapeIo : public test::ScratchFolder {
 protected:
  std::string write(const std::string& name, const std::string& text) const {
    write_file_atomic(file(name), text);
    return file(name);
  }

  /// The error message of loading `text` as a shape file; empty when it loads.
  std::string load_error(const std::string& text) const {
    const std::string path = write("shape.json", text);
    try {
      load_configuration(path);
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(path));
      return e.what();
    }
    return "";
  }
};

// Two modules side by side, 1 latched to 0, and a third entry that the tests vary.
std::string three_modules(const std::string& third) {
  return R"({"name": "three", "radius": 0.5, "modules": [
    {"x": 0.0, "y": 0.0, "parent": null},
    {"x": 1.0, "y": 0.0, "parent": 0},
    )" + third + "]}";
}

void expect_same(const Configuration& a, const Configuration& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.radius, b.radius);
  EXPECT_EQ(a.parents, b.parents);
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.positions[i].x(), b.positions[i].x()) << "module " << i;
    EXPECT_EQ(a.positions[i].y(), b.positions[i].y()) << "module " << i;
  }
}

TEST_F(ShapeIo, SavedShapesLoadBackExactly) {
  for (std::string_view name : builtin_shape_names()) {
    for (const int n : {6, 12, 20, 33, 64}) {
      Configuration config = make_builtin_shape(name, n);
      // Offsets with long binary expansions check that positions survive the decimal text.
      config.translate(Vec2(1.0 / 3.0, std::numbers::pi));
      const std::string path = file(std::string(name) + std::to_string(n) + ".json");
      save_configuration(config, path);
      expect_same(load_configuration(path), config);
    }
  }
}

TEST_F(ShapeIo, FileHoldsTheDocumentedFields) {
  const Configuration config = make_builtin_shape("rectangle", 6);
  save_configuration(config, file("rect.json"));
  const json j = read_json(file("rect.json"));
  EXPECT_EQ(j.at("name"), "rectangle");
  EXPECT_EQ(j.at("radius"), 0.5);
  ASSERT_EQ(j.at("modules").size(), 6U);
  for (int i = 0; i < 6; ++i) {
    const json& module = j.at("modules")[i];
    EXPECT_EQ(module.size(), 3U);
    EXPECT_EQ(module.at("x").get<double>(), config.positions[i].x());
    EXPECT_EQ(module.at("y").get<double>(), config.positions[i].y());
    if (config.parents[i] == kNoParent) {
      EXPECT_TRUE(module.at("parent").is_null());
    } else {
      EXPECT_EQ(module.at("parent").get<int>(), config.parents[i]);
    }
  }
}

TEST_F(ShapeIo, ValidHandWrittenFileLoads) {
  const std::string path = write("three.json", three_modules(R"({"x": 2, "y": 0, "parent": 1})"));
  const Configuration config = load_configuration(path);
  EXPECT_EQ(config.name, "three");
  EXPECT_EQ(config.parents, (std::vector<int>{kNoParent, 0, 1}));
  EXPECT_EQ(config.positions[2], Vec2(2.0, 0.0));
}

TEST_F(ShapeIo, MalformedJsonNamesFileAndLine) {
  const std::string message = load_error("{\n  \"name\": \"x\",\n  \"radius\": 0.5\n  \"modules\": []\n}\n");
  EXPECT_THAT(message, HasSubstr("line 4"));
}

TEST_F(ShapeIo, MissingFileIsAnError) {
  try {
    load_configuration(file("absent.json"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(file("absent.json")));
  }
}

TEST_F(ShapeIo, OverlappingModulesAreRejected) {
  const std::string message = load_error(three_modules(R"({"x": 1.5, "y": 0.1, "parent": 1})"));
  EXPECT_THAT(message, HasSubstr("is not a valid configuration"));
  EXPECT_THAT(message, HasSubstr("modules 1 and 2 overlap"));
}

TEST_F(ShapeIo, DisconnectedShapeIsRejected) {
  const std::string message = load_error(three_modules(R"({"x": 5.0, "y": 0.0, "parent": null})"));
  EXPECT_THAT(message, HasSubstr("is not a valid configuration"));
  EXPECT_THAT(message, HasSubstr("module 2 is not linked to module 0"));
}

TEST_F(ShapeIo, SelfParentIsRejected) {
  const std::string message = load_error(three_modules(R"({"x": 2.0, "y": 0.0, "parent": 2})"));
  EXPECT_THAT(message, HasSubstr("module 2 is its own parent"));
}

TEST_F(ShapeIo, MutualParentsAreRejected) {
  const std::string message = load_error(R"({"name": "pair", "radius": 0.5, "modules": [
    {"x": 0.0, "y": 0.0, "parent": 1}, {"x": 1.0, "y": 0.0, "parent": 0}]})");
  EXPECT_THAT(message, HasSubstr("modules 0 and 1 are each other's parent"));
}

TEST_F(ShapeIo, LatchedModulesThatDoNotTouchAreRejected) {
  const std::string message = load_error(three_modules(R"({"x": 2.2, "y": 0.0, "parent": 1})"));
  EXPECT_THAT(message, HasSubstr("module 2 is latched to module 1 but they do not touch"));
}

TEST_F(ShapeIo, ParentOutsideTheModulesIsRejected) {
  const std::string message = load_error(three_modules(R"({"x": 2.0, "y": 0.0, "parent": 7})"));
  EXPECT_THAT(message, HasSubstr("module 2 has parent 7"));
  EXPECT_THAT(message, HasSubstr("0..2"));
}

TEST_F(ShapeIo, EmptyShapeIsRejected) {
  const std::string message = load_error(R"({"name": "none", "radius": 0.5, "modules": []})");
  EXPECT_THAT(message, HasSubstr("configuration has no modules"));
}

TEST_F(ShapeIo, ModuleCountMismatchIsAnError) {
  const std::string path = write("three.json", three_modules(R"({"x": 2.0, "y": 0.0, "parent": 1})"));
  try {
    resolve_shape(path, 12);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'" + path + "' has 3 modules but 12 were asked for"));
  }
}

TEST_F(ShapeIo, WronglyTypedFieldsNameTheFieldAndModule) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {three_modules(R"({"x": "2", "y": 0.0, "parent": 1})"), "module 2: 'x' must be a number"},
      {three_modules(R"({"x": 2.0, "parent": 1})"), "module 2: missing field 'y'"},
      {three_modules(R"({"x": 2.0, "y": 0.0})"), "module 2: missing field 'parent'"},
      {three_modules(R"({"x": 2.0, "y": 0.0, "parent": 1.0})"), "module 2: 'parent' must be null or a module index"},
      {three_modules(R"({"x": 2.0, "y": 0.0, "parent": -1})"), "module 2: 'parent' must be null or a module index"},
      {three_modules(R"({"x": 2.0, "y": 0.0, "parent": "1"})"), "module 2: 'parent' must be null or a module index"},
      {three_modules(R"({"x": 2.0, "y": 0.0, "parnet": 1})"), "module 2: unknown field 'parnet'"},
      {three_modules(R"([2.0, 0.0, 1])"), "module 2: must be an object"},
      {R"({"name": "x", "radius": "0.5", "modules": []})", "'radius' must be a number"},
      {R"({"name": "x", "radius": -0.5, "modules": []})", "'radius' must be positive"},
      {R"({"name": 3, "radius": 0.5, "modules": []})", "'name' must be a string"},
      {R"({"radius": 0.5, "modules": []})", "missing field 'name'"},
      {R"({"name": "x", "radius": 0.5, "modules": {}})", "'modules' must be an array"},
      {R"({"name": "x", "radius": 0.5, "modules": [], "colour": "red"})", "unknown field 'colour'"},
      {R"([1, 2, 3])", "must be a JSON object"},
  };
  for (const auto& [text, expected] : cases) {
    EXPECT_THAT(load_error(text), HasSubstr(expected)) << text;
  }
}

TEST(ShapeJson, NonFiniteNumbersAreRejected) {
  json j = configuration_to_json(make_builtin_shape("triangle", 6));
  j["modules"][3]["y"] = std::numeric_limits<double>::infinity();
  try {
    configuration_from_json(j, "made.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'made.json': module 3: 'y' must be finite"));
  }
}

TEST(ShapeJson, ParsedConfigurationIsValidated) {
  json j = configuration_to_json(make_builtin_shape("triangle", 6));
  j["modules"][4]["x"] = j["modules"][5]["x"];
  j["modules"][4]["y"] = j["modules"][5]["y"];
  try {
    configuration_from_json(j, "made.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'made.json' is not a valid configuration: modules 4 and 5 overlap"));
  }
}

// validate() itself: rule names, modules, order and tolerances.
Configuration pair_at(double distance, int parent_of_1) {
  Configuration config;
  config.positions = {Vec2(0.0, 0.0), Vec2(distance, 0.0)};
  config.parents = {kNoParent, parent_of_1};
  return config;
}

TEST(Validate, AcceptsContactWithinTolerances) {
  EXPECT_FALSE(validate(pair_at(1.0, 0)).has_value());
  EXPECT_FALSE(validate(pair_at(0.995, 0)).has_value());
  EXPECT_FALSE(validate(pair_at(1.045, 0)).has_value());
}

TEST(Validate, ReportsRuleAndModules) {
  const auto overlap = validate(pair_at(0.985, 0));
  ASSERT_TRUE(overlap.has_value());
  EXPECT_EQ(overlap->rule, "overlap");
  EXPECT_EQ(overlap->modules, (std::vector<int>{0, 1}));
  EXPECT_THAT(overlap->message, HasSubstr("centre distance 0.985 < 0.99"));

  const auto gap = validate(pair_at(1.055, 0));
  ASSERT_TRUE(gap.has_value());
  EXPECT_EQ(gap->rule, "latch-gap");
  EXPECT_EQ(gap->modules, (std::vector<int>{1, 0}));

  const auto disconnected = validate(pair_at(1.0, kNoParent));
  ASSERT_TRUE(disconnected.has_value());
  EXPECT_EQ(disconnected->rule, "disconnected");
  EXPECT_EQ(disconnected->modules, (std::vector<int>{1}));

  EXPECT_EQ(validate(pair_at(1.0, 1))->rule, "self-parent");
  EXPECT_EQ(validate(pair_at(1.0, 2))->rule, "parent-range");
  EXPECT_EQ(validate(pair_at(1.0, -2))->rule, "parent-range");

  Configuration mutual = pair_at(1.0, 0);
  mutual.parents[0] = 1;
  EXPECT_EQ(validate(mutual)->rule, "mutual-parent");
  EXPECT_EQ(validate(mutual)->modules, (std::vector<int>{0, 1}));
}

TEST(Validate, ReportsSizeProblems) {
  EXPECT_EQ(validate(Configuration{})->rule, "size");
  Configuration mismatched = pair_at(1.0, 0);
  mismatched.parents.push_back(kNoParent);
  EXPECT_EQ(validate(mismatched)->rule, "size");
  EXPECT_THAT(validate(mismatched)->message, HasSubstr("2 positions but 3 parents"));
  Configuration too_big;
  for (int i = 0; i <= kMaxModules; ++i) {
    too_big.positions.emplace_back(i, 0.0);
    too_big.parents.push_back(i == 0 ? kNoParent : i - 1);
  }
  EXPECT_EQ(validate(too_big)->rule, "size");
  EXPECT_THAT(validate(too_big)->message, HasSubstr("at most 64"));
}

TEST(Validate, ChecksRulesInOrder) {
  // Overlapping, self-latched and disconnected at once: the parent rules come first.
  Configuration config;
  config.positions = {Vec2(0.0, 0.0), Vec2(0.2, 0.0), Vec2(9.0, 0.0)};
  config.parents = {kNoParent, 1, kNoParent};
  EXPECT_EQ(validate(config)->rule, "self-parent");
  config.parents[1] = 0;
  EXPECT_EQ(validate(config)->rule, "overlap");
  config.positions[1] = Vec2(3.0, 0.0);
  EXPECT_EQ(validate(config)->rule, "latch-gap");
  config.positions[1] = Vec2(1.0, 0.0);
  EXPECT_EQ(validate(config)->rule, "disconnected");
}

TEST(Validate, NamesOnlyAFewUnreachedModules) {
  Configuration config;
  for (int i = 0; i < 10; ++i) {
    config.positions.emplace_back(2.0 * i, 0.0);
    config.parents.push_back(kNoParent);
  }
  const auto issue = validate(config);
  ASSERT_TRUE(issue.has_value());
  EXPECT_EQ(issue->modules.size(), 9U);
  EXPECT_THAT(issue->message, HasSubstr("modules 1, 2, 3, 4, 5 and 4 more are not linked to module 0"));
}

}  // namespace
}  // namespace ffr
