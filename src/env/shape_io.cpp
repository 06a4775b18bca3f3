#include "env/shape_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "core/file_io.hpp"

namespace ffr {

using nlohmann::json;

namespace {

/// Where in a shape file a value sits, for error messages: "'foo.json': module 4: ".
struct Place {
  const std::string& source;
  std::string module;

  [[noreturn]] void fail(const std::string& problem) const {
    throw Error("'" + source + "': " + module + problem);
  }
};

void reject_unknown_fields(const json& object, std::initializer_list<std::string_view> known, const Place& place) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(known.begin(), known.end(), key) == known.end()) place.fail("unknown field '" + key + "'");
  }
}

const json& field(const json& object, const std::string& key, const Place& place) {
  const auto found = object.find(key);
  if (found == object.end()) place.fail("missing field '" + key + "'");
  return *found;
}

double finite_number(const json& object, const std::string& key, const Place& place) {
  const json& value = field(object, key, place);
  if (!value.is_number()) place.fail("'" + key + "' must be a number");
  const double number = value.get<double>();
  if (!std::isfinite(number)) place.fail("'" + key + "' must be finite");
  return number;
}

int parent_index(const json& module, const Place& place) {
  const json& value = field(module, "parent", place);
  if (value.is_null()) return kNoParent;
  // Out-of-range indices are left to validate(), which names the valid range.
  if (!value.is_number_integer() || value.get<std::int64_t>() < 0 ||
      value.get<std::int64_t>() > std::numeric_limits<int>::max()) {
    place.fail("'parent' must be null or a module index");
  }
  return value.get<int>();
}

}  // namespace

json configuration_to_json(const Configuration& config) {
  if (config.parents.size() != config.positions.size()) {
    throw Error("configuration '" + config.name + "' has " + std::to_string(config.positions.size()) +
                " positions but " + std::to_string(config.parents.size()) + " parents");
  }
  json modules = json::array();
  for (int i = 0; i < config.size(); ++i) {
    const int parent = config.parents[i];
    modules.push_back({{"x", config.positions[i].x()},
                       {"y", config.positions[i].y()},
                       {"parent", parent == kNoParent ? json(nullptr) : json(parent)}});
  }
  return {{"name", config.name}, {"radius", config.radius}, {"modules", std::move(modules)}};
}

Configuration configuration_from_json(const json& j, const std::string& source) {
  const Place file{source, ""};
  if (!j.is_object()) file.fail("a shape file must be a JSON object");
  reject_unknown_fields(j, {"name", "radius", "modules"}, file);

  Configuration config;
  const json& name = field(j, "name", file);
  if (!name.is_string()) file.fail("'name' must be a string");
  config.name = name.get<std::string>();
  config.radius = finite_number(j, "radius", file);
  if (config.radius <= 0.0) file.fail("'radius' must be positive");

  const json& modules = field(j, "modules", file);
  if (!modules.is_array()) file.fail("'modules' must be an array");
  for (std::size_t i = 0; i < modules.size(); ++i) {
    const Place place{source, "module " + std::to_string(i) + ": "};
    const json& module = modules[i];
    if (!module.is_object()) place.fail("must be an object with 'x', 'y' and 'parent'");
    reject_unknown_fields(module, {"x", "y", "parent"}, place);
    const double x = finite_number(module, "x", place);
    const double y = finite_number(module, "y", place);
    config.positions.emplace_back(x, y);
    config.parents.push_back(parent_index(module, place));
  }

  if (const auto issue = validate(config)) {
    throw Error("'" + source + "' is not a valid configuration: " + issue->message);
  }
  return config;
}

Configuration load_configuration(const std::string& path) { return configuration_from_json(read_json(path), path); }

void save_configuration(const Configuration& config, const std::string& path) {
  write_json_atomic(path, configuration_to_json(config));
}

}  // namespace ffr
