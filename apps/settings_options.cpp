#include <charconv>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/file_io.hpp"
#include "learn/policy.hpp"

namespace ffr::cli {

void SettingsOptions::add_to(CLI::App& command) {
  command.add_option("--config", config, "Settings file (JSON); defaults for everything not given")
      ->check(CLI::ExistingFile);
  command.add_option("--set", overrides, "Override a setting: section.key=value (repeatable)");
  command.add_option("--task", task,
                     "Task: r2t, r2a, r2phi, random (each episode draws its own pair of random shapes), or "
                     "START:TARGET with built-in shape names, shape files or random (drawn per episode)");
  command.add_option("--modules", modules, "Number of modules (built-in shapes)")->check(CLI::Range(1, 64));
  command.add_option("--termination", termination, "Termination: " + name_choices<TerminationMode>())
      ->check(names_of<TerminationMode>());
}

void refuse_integer_overflow(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    const std::string type = option->get_type_name();
    const auto is = [&](const std::string& name) { return type == name || type.rfind(name + ":", 0) == 0; };
    const bool is_unsigned = is("UINT");
    if (!is_unsigned && !is("INT")) continue;
    option->check(CLI::Validator(
        [is_unsigned](const std::string& text) -> std::string {
          if (is_unsigned && !text.empty() && text.front() == '-') return "Value " + text + " must not be negative";
          // Anything else from_chars cannot read is left to CLI11's own conversion and message.
          const char* const last = text.data() + text.size();
          std::int64_t as_signed = 0;
          std::uint64_t as_unsigned = 0;
          const std::errc error = is_unsigned ? std::from_chars(text.data(), last, as_unsigned).ec
                                              : std::from_chars(text.data(), last, as_signed).ec;
          return error == std::errc::result_out_of_range ? "Value " + text + " does not fit in 64 bits" : "";
        },
        ""));
  }
  for (CLI::App* command : app.get_subcommands(std::function<bool(CLI::App*)>{})) refuse_integer_overflow(*command);
}

CLI::Option* OverwriteOption::add_to(CLI::App& command) {
  return command.add_flag("--overwrite", overwrite, "Write into --out even when it already holds results (they are replaced)");
}

void SettingsOptions::apply(EnvSettings& env) const {
  if (!task.empty()) {
    const auto colon = task.find(':');
    if (colon == std::string::npos) {
      env.task.name = task;
    } else {
      // A "random" side makes the task the random family, with the other side fixed.
      const std::string start = task.substr(0, colon), target = task.substr(colon + 1);
      const bool family = start == "random" || target == "random";
      env.task.name = family ? "random" : "custom";
      env.task.start = start == "random" ? "" : start;
      env.task.target = target == "random" ? "" : target;
    }
  }
  if (modules > 0) env.task.modules = modules;
  if (!termination.empty()) env.episode.termination = parse_name<TerminationMode>("--termination:", termination);
}

EnvSettings SettingsOptions::resolve() const {
  return load_env_settings(config, overrides, [this](EnvSettings& env) { apply(env); });
}

EnvSettings SettingsOptions::resolve_over_policy(const std::string& checkpoint) const {
  if (!config.empty()) return resolve();
  nlohmann::json base = PolicyController(checkpoint, true, 0).settings().env;
  apply_overrides(base, overrides);
  EnvSettings env;
  from_json(base, env);
  apply(env);
  validate(env);
  return env;
}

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

RunSettings SettingsOptions::resolve_run(const std::function<void(LearnSettings&)>& learn) const {
  return load_run_settings(config, overrides, [&](RunSettings& run) {
    apply(run.env);
    if (learn) learn(run.learn);
  });
}

std::vector<RunSettings> SettingsOptions::resolve_each_run(const std::function<void(LearnSettings&)>& learn) const {
  return each_task(*this, [&](const SettingsOptions& one) { return one.resolve_run(learn); });
}

}  // namespace ffr::cli
