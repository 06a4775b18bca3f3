#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/file_io.hpp"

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

namespace {

/// `resolve(one)` for each task of a comma-separated --task list, `one` being `options` with that task alone.
template <class Resolve>
auto each_task(const SettingsOptions& options, const Resolve& resolve) {
  std::vector<decltype(resolve(options))> each;
  if (options.task.empty()) {
    each.push_back(resolve(options));
    return each;
  }
  SettingsOptions one = options;
  for (const std::string& name : split_list(options.task, "--task")) {
    one.task = name;
    each.push_back(resolve(one));
  }
  return each;
}

}  // namespace

std::vector<EnvSettings> SettingsOptions::resolve_each_task() const {
  return each_task(*this, [](const SettingsOptions& one) { return one.resolve(); });
}

std::vector<RunSettings> SettingsOptions::resolve_each_run(const std::vector<std::string>& extra) const {
  return each_task(*this, [&](const SettingsOptions& one) {
    std::vector<std::string> all = one.all_overrides();
    all.insert(all.end(), extra.begin(), extra.end());
    return load_run_settings(one.config, all);
  });
}

}  // namespace ffr::cli
