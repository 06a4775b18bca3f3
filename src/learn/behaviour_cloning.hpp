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

/// Warm start: fits the actor's mean to the demonstrated actions, clipped to the action
/// box as the simulator applies them, by mean squared error over `epochs` shuffled passes
/// (Adam, `lr`). The log-std is left alone, so PPO starts with its usual exploration.
CloningStats clone_behaviour(Actor& actor, const Demonstrations& demos, int epochs, int minibatch, double lr,
                             Rng& rng);

}  // namespace ffr
