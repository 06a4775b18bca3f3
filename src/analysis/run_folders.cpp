#include "analysis/run_folders.hpp"

#include <cstdio>
#include <filesystem>

#include "core/error.hpp"
#include "core/text.hpp"
#include "env/observation.hpp"
#include "env/task.hpp"
#include "learn/checkpoint.hpp"
#include "learn/policy.hpp"

namespace ffr {
namespace {

namespace fs = std::filesystem;

/// The run of learn.algo = `algo` with `base`'s settings, in policy_dir(runs, name, ...).
RunRequest named_run(const RunSettings& base, Algorithm algo, const std::string& name, const std::string& runs,
                     std::uint64_t seed) {
  RunRequest run{policy_dir(runs, name, base.env.task.name, seed), base, seed};
  run.settings.learn.algo = algo;
  validate(run.settings.learn);
  return run;
}

}  // namespace

std::string policy_dir(const std::string& policies, const std::string& method, const std::string& task,
                       std::uint64_t seed) {
  return (fs::path(policies) / (method + "-" + task + "-s" + std::to_string(seed))).string();
}

std::string run_checkpoint(const std::string& dir) { return (fs::path(dir) / "checkpoint.pt").string(); }

CheckpointInfo read_run_info(const std::string& dir) {
  torch::serialize::InputArchive archive;
  return read_checkpoint(run_checkpoint(dir), archive);
}

std::string settings_differences(const nlohmann::json& stored, const nlohmann::json& wanted) {
  std::vector<std::string> paths;
  for (const nlohmann::json& change : nlohmann::json::diff(stored, wanted)) {
    paths.push_back(change.at("path").get<std::string>());
  }
  return joined(paths);
}

std::vector<std::string> missing_policies(const PolicySource& source, const EnvSettings& env) {
  std::vector<std::string> missing;
  for (const std::uint64_t seed : source.seeds) {
    const fs::path dir = policy_dir(source.policies, name_of(source.method), env.task.name, seed);
    if (!fs::exists(run_checkpoint(dir.string()))) missing.push_back(dir.filename().string());
  }
  return missing;
}

void check_trained_in(const std::string& dir, const EnvSettings& env) {
  const nlohmann::json trained = run_settings_from_json(read_run_info(dir).settings).env;
  const nlohmann::json wanted = env;
  if (trained == wanted) return;
  throw Error("policy '" + dir + "' was trained in another environment than the one asked for (" +
              settings_differences(trained, wanted) + " differ); give the settings it was trained with, or train it again");
}

std::unique_ptr<PolicyController> load_policy(const std::string& dir, const EnvSettings& env, bool any_module_count) {
  auto policy = std::make_unique<PolicyController>(dir, true, observation_size(env.observation));
  if (any_module_count) return policy;
  const EnvSettings& trained = policy->settings().env;
  // A batch over a range of N (task.modules_max) trained the policy for every N in it.
  const int largest = policy->info().modules;
  const int smallest = trained.task.modules_max > trained.task.modules ? trained.task.modules : largest;
  const int modules = make_task(env.task, env.world.radius).size();
  if (modules < smallest || modules > largest) {
    const std::string trained_for = smallest == largest ? std::to_string(largest) : std::to_string(smallest) +
                                                                                         " to " + std::to_string(largest);
    throw Error("policy '" + dir + "' was trained on task " + trained.task.name + " with " + trained_for +
                " modules but task " + env.task.name + " has " + std::to_string(modules) +
                " (a policy runs only with the number of modules it was trained for)");
  }
  return policy;
}

nlohmann::json policy_key(const PolicyController& policy) {
  const CheckpointInfo& info = policy.info();
  return {{"seed", info.seed}, {"iteration", info.iteration}, {"agent_steps", info.agent_steps}, {"settings", info.settings}};
}

std::string fixed_alpha_method(double alpha) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", alpha == 0.0 ? 0.0 : alpha);  // never "-0"
  return std::string("fixed-alpha") + text;
}

RunRequest method_run(const RunSettings& base, Algorithm method, const std::string& runs, std::uint64_t seed) {
  return named_run(base, method, name_of(method), runs, seed);
}

RunRequest fixed_alpha_run(const RunSettings& base, double alpha, const std::string& runs, std::uint64_t seed) {
  RunSettings settings = base;
  settings.learn.alpha = alpha;
  return named_run(settings, Algorithm::fixed_alpha, fixed_alpha_method(alpha), runs, seed);
}

nlohmann::json final_metrics_row(const std::string& dir) {
  const CheckpointInfo info = read_run_info(dir);
  return info.history.empty() ? nlohmann::json::object() : info.history.back();
}

}  // namespace ffr
