#pragma once
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "learn/ppo.hpp"

namespace ffr {

/// What a checkpoint holds besides the networks and optimiser states: enough to resume a
/// run exactly and to check that a policy fits a task.
struct CheckpointInfo {
  std::uint64_t seed = 0;
  int iteration = 0;
  std::int64_t agent_steps = 0;
  double elapsed = 0;
  int observation_size = 0;
  int modules = 0;          ///< the task's module count (the size of per-module parameters)
  nlohmann::json settings;  ///< the run's resolved settings
  std::string rng_state;    ///< the learner's generator (the root's, in a data-parallel run)
  std::vector<nlohmann::json> history;  ///< metrics rows so far
  /// A data-parallel run's other processes' generators, ranks 1, 2, ...: the run resumes on
  /// 1 + their number of processes. Empty for a run of one process.
  std::vector<std::string> other_rng_states;
};

/// Writes the checkpoint atomically (temporary file, then rename).
void write_checkpoint(const std::string& path, const CheckpointInfo& info, const PpoLearner& learner);
/// Opens a checkpoint; throws Error naming the file when it is missing, truncated,
/// corrupt or not an ffr checkpoint.
CheckpointInfo read_checkpoint(const std::string& path, torch::serialize::InputArchive& archive);
/// Loads the networks and optimiser states from an opened checkpoint.
void load_learner(const std::string& path, torch::serialize::InputArchive& archive, PpoLearner& learner);

/// A trained policy's method and learner, sized from its checkpoint's info and settings.
struct CheckpointLearner {
  std::unique_ptr<Method> method;
  std::unique_ptr<PpoLearner> learner;
};
/// Builds them and loads their networks and optimiser states from the opened `archive`.
CheckpointLearner load_checkpoint_learner(const std::string& path, const CheckpointInfo& info,
                                          const RunSettings& settings, torch::serialize::InputArchive& archive);

/// What init_from_checkpoint copied into a new run's learner.
struct InitializedParts {
  bool critics = false;       ///< the critics and their value normalisers
  bool coordination = false;  ///< the method's coordination parameters (APPO's beta, CoPO's LCF)
};

/// Starts `learner` (a new run's, of `method` on `modules` modules with `settings`) from the
/// trained policy at `path` (learn.init_from): its actor always; its critics and value
/// normalisers when the source's method has critics of the same count and input size;
/// its coordination parameters when the algorithm and the module count are also the same.
/// Throws Error naming both sizes when the observation layouts differ, and naming both
/// bases when learn.base differs.
InitializedParts init_from_checkpoint(const std::string& path, const RunSettings& settings, Method& method,
                                      int modules, int observation_size, PpoLearner& learner);

}  // namespace ffr
