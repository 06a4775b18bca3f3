#pragma once
// The one path of a training run, taken by `ffr train` and by every analysis that trains.
#include <atomic>
#include <cstdint>
#include <string>

#include "core/output_folder.hpp"
#include "learn/collective.hpp"
#include "learn/learn_settings.hpp"

namespace ffr {

/// How a training run ended.
struct TrainingOutcome {
  bool finished = false;  ///< the budget is spent; false: stopped, with its checkpoint saved
  int iteration = 0;      ///< iterations done when it returned
};

/// Trains a new run in `dir` with `settings` and `seed`: the networks start from the policy
/// settings.learn.init_from names and the actor is cloned from the demonstrations
/// settings.learn.warm_start names (when they name any), then PPO runs
/// until the budget is spent or `stop` turns true. The checkpoint in `dir` is current
/// either way. `dir` is locked while the run trains (claim_output_dir), and with
/// ExistingOutput::refuse a folder that holds files is refused before anything is written.
/// With show_progress, notes and the progress line go to stderr.
///
/// With a `group` of several processes (`mpirun -np R ffr train`) the run is data-parallel
/// (docs/scaling.md) and the call collective: the root claims and writes `dir`, and a
/// set-up error on any process (learn.worlds or learn.minibatch not divisible by R
/// included) is thrown as RankFailure on every one.
TrainingOutcome train_new_run(const RunSettings& settings, std::uint64_t seed, const std::string& dir,
                              ExistingOutput existing, const std::atomic<bool>& stop, bool show_progress,
                              const Collective& group = single_process());

/// Continues the run saved in `dir` the same way, with `dir` locked; its demonstrations
/// are read again for the decaying cloning term (the clone itself is in the checkpoint).
/// A data-parallel run resumes on as many processes as it was trained on.
TrainingOutcome resume_run(const std::string& dir, const std::atomic<bool>& stop, bool show_progress,
                           const Collective& group = single_process());

}  // namespace ffr
