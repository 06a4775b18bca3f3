#pragma once
// Where an analysis' trained runs live, and the checks that a run fits what it is used
// for. Policies follow the compare convention `<policies>/<method>-<task>-s<seed>`; the
// sweeps ask for runs with RunRequest.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "learn/learn_settings.hpp"

namespace ffr {

class PolicyController;
struct CheckpointInfo;

/// A training run an analysis owns: trained into `dir` with exactly these settings and seed.
struct RunRequest {
  std::string dir;
  RunSettings settings;
  std::uint64_t seed = 1;
};

/// Trained policies in the compare convention (policy_dir: `<policies>/<method>-<task>-s<seed>`).
struct PolicySource {
  std::string policies = "runs/curves";
  Algorithm method = Algorithm::appo;
  std::vector<std::uint64_t> seeds = {1};
  bool train_missing = false;  ///< train absent policies (and finish interrupted ones)
  LearnSettings learn;         ///< their learner settings; learn.algo is set to `method`
  /// When not empty, a policy trained here starts from the run policy_dir(init_from,
  /// method, task, seed) (learn.init_from): a curriculum, say from a smaller N.
  std::string init_from;
};

/// `<policies>/<method>-<task>-s<seed>`: where a method's policy for a task is looked for.
std::string policy_dir(const std::string& policies, const std::string& method, const std::string& task,
                       std::uint64_t seed);

/// `dir`/checkpoint.pt: what makes a folder a trained (or started) run.
std::string run_checkpoint(const std::string& dir);

/// The metadata of the run in folder `dir`; throws Error when its checkpoint is missing or corrupt.
CheckpointInfo read_run_info(const std::string& dir);

/// The paths ("/learn/steps", ...) at which two settings objects differ, as a list for a message.
std::string settings_differences(const nlohmann::json& stored, const nlohmann::json& wanted);

/// The folder names of the policies of `source` for the task of `env` that have no checkpoint.
std::vector<std::string> missing_policies(const PolicySource& source, const EnvSettings& env);

/// Throws Error, naming the settings that differ, when the policy in run folder `dir` was
/// trained in another environment than `env` (after reading both back, so that settings
/// added since the run count as their defaults).
void check_trained_in(const std::string& dir, const EnvSettings& env);

/// The policy in run folder `dir` for deterministic tests on `env`; throws Error when it
/// does not fit: another observation size, or another number of modules unless
/// `any_module_count`.
std::unique_ptr<PolicyController> load_policy(const std::string& dir, const EnvSettings& env,
                                              bool any_module_count = false);

/// What identifies a trained policy in a cache key: its run seed, iteration, agent-steps
/// and training settings.
nlohmann::json policy_key(const PolicyController& policy);

/// `fixed-alpha<alpha>` with alpha at its shortest ("-1", "0.25"): the method part of a
/// fixed-alpha run's folder name, so that the sweep's alpha = +1 and -1 runs serve the
/// Schelling diagram too.
std::string fixed_alpha_method(double alpha);
/// The run of `method` with `base`'s settings and this seed, in policy_dir(runs, ...).
RunRequest method_run(const RunSettings& base, Algorithm method, const std::string& runs, std::uint64_t seed);
/// The fixed-alpha run of `base` with this alpha and seed, in policy_dir(runs, ...).
RunRequest fixed_alpha_run(const RunSettings& base, double alpha, const std::string& runs, std::uint64_t seed);
/// The last metrics row of the run in folder `dir` (its checkpoint's history); {} when empty.
nlohmann::json final_metrics_row(const std::string& dir);

}  // namespace ffr
