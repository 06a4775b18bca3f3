#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "env/error.hpp"
#include "env/file_io.hpp"

namespace ffr::cli {

void SettingsOptions::add_to(CLI::App& command) {
  command.add_option("--config", config, "Settings file (JSON); defaults for everything not given")
      ->check(CLI::ExistingFile);
  command.add_option("--set", overrides, "Override a setting: section.key=value (repeatable)");
  command.add_option("--task", task,
                     "Task: r2t, r2a, r2phi, or START:TARGET with built-in shape names or shape files");
  command.add_option("--modules", modules, "Number of modules (built-in shapes)")->check(CLI::Range(1, 64));
  command.add_option("--termination", termination, "Termination: distributed, global or fixed")
      ->check(CLI::IsMember({"distributed", "global", "fixed"}));
}

std::vector<std::string> SettingsOptions::all_overrides() const {
  std::vector<std::string> all = overrides;
  if (!task.empty()) {
    const auto colon = task.find(':');
    if (colon == std::string::npos) {
      all.push_back("task.name=" + task);
    } else {
      all.push_back("task.name=custom");
      all.push_back("task.start=" + task.substr(0, colon));
      all.push_back("task.target=" + task.substr(colon + 1));
    }
  }
  if (modules > 0) all.push_back("task.modules=" + std::to_string(modules));
  if (!termination.empty()) all.push_back("episode.termination=" + termination);
  return all;
}

EnvSettings SettingsOptions::resolve() const { return load_env_settings(config, all_overrides()); }

std::vector<EnvSettings> SettingsOptions::resolve_each_task() const {
  if (task.empty()) return {resolve()};
  std::vector<EnvSettings> each;
  SettingsOptions one = *this;
  for (const std::string& name : split_list(task, "--task")) {
    one.task = name;
    each.push_back(one.resolve());
  }
  return each;
}

}  // namespace ffr::cli
