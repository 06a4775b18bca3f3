#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/file_io.hpp"

namespace ffr::cli {

void PlanOptions::add_to(CLI::App& command) {
  command.add_option("--planner", planner, "OMPL planner per move: rrtstar, prmstar or bitstar");
  command.add_option("--optimizer", optimizer, "Trajectory refinement: nlopt or none");
  command.add_option("--param", params, "An OMPL parameter of the planner: key=value (repeatable)");
  command.add_option("--plan-config", config, "Planner settings file (JSON)")->check(CLI::ExistingFile);
  command.add_option("--plan-set", overrides, "Override a planner setting: section.key=value (repeatable)");
}

PlanSettings PlanOptions::resolve() const {
  PlanSettings settings;
  if (!config.empty()) from_json(read_json(config), settings);
  nlohmann::json j = settings;
  apply_overrides(j, overrides);
  from_json(j, settings);
  if (!planner.empty()) settings.planner.name = planner;
  if (!optimizer.empty()) settings.optimizer.name = optimizer;
  for (const std::string& p : params) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0) throw Error("--param '" + p + "': expected key=value");
    settings.planner.params[p.substr(0, eq)] = p.substr(eq + 1);
  }
  validate(settings);
  return settings;
}

std::vector<std::string> split_list(const std::string& list, const std::string& flag) {
  std::vector<std::string> items;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = list.find(',', begin);
    const std::string item = list.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    if (item.empty()) throw Error(flag + " '" + list + "': empty item in the comma-separated list");
    items.push_back(item);
    if (comma == std::string::npos) return items;
    begin = comma + 1;
  }
}

}  // namespace ffr::cli
