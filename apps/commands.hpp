#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "env/settings.hpp"

namespace ffr::cli {

/// Each subcommand registers its options and sets `run` to the work it does once parsed.
using Run = std::function<void()>;

void add_shapes(CLI::App& app, Run& run);
void add_task(CLI::App& app, Run& run);
void add_rollout(CLI::App& app, Run& run);
void add_render(CLI::App& app, Run& run);
void add_train(CLI::App& app, Run& run);
void add_eval(CLI::App& app, Run& run);

/// The settings options every simulating command shares: --config, --set, --task,
/// --modules, --termination. Call resolve() after parsing.
struct SettingsOptions {
  std::string config;
  std::vector<std::string> overrides;
  std::string task;
  int modules = 0;
  std::string termination;

  void add_to(CLI::App& command);
  /// --set overrides followed by the dedicated flags as overrides.
  std::vector<std::string> all_overrides() const;
  /// The file's settings, then --set overrides, then the dedicated flags; validated.
  EnvSettings resolve() const;
};

}  // namespace ffr::cli
