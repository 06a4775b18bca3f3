#pragma once
#include <torch/torch.h>

#include "env/rng.hpp"
#include "learn/networks.hpp"

namespace ffr {

/// Demonstrated decisions: one row per acting module-step.
struct Demonstrations {
  torch::Tensor observations;  ///< n x observation size
  torch::Tensor actions;       ///< n x 3, as the demonstrator emitted them
};

struct CloningStats {
  long samples = 0;
  double loss_before = 0;  ///< mean squared error of the actor's mean, before cloning
  double loss_after = 0;
};

/// The behaviour-cloning term of the PPO loss: the weight now, and the demonstrations.
struct CloningTerm {
  const Demonstrations* demos = nullptr;
  double weight = 0;
};

/// learn.warm_start_bc_coef decayed linearly to 0 at `bc_steps` agent-steps.
double cloning_weight(double coef, std::int64_t bc_steps, std::int64_t agent_steps);

/// Mean squared error of the actor's mean against the clipped demonstrated actions of
/// the rows `idx`.
torch::Tensor cloning_error(Actor& actor, const Demonstrations& demos, const torch::Tensor& idx);

/// Warm start: fits the actor's mean to the demonstrated actions, clipped to the action
/// box as the simulator applies them, by mean squared error over `epochs` shuffled passes
/// (Adam, `lr`). The log-std is left alone, so PPO starts with its usual exploration.
CloningStats clone_behaviour(Actor& actor, const Demonstrations& demos, int epochs, int minibatch, double lr,
                             Rng& rng);

}  // namespace ffr
