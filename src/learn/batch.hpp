#pragma once
#include <torch/torch.h>

#include <vector>

namespace ffr {

/// One iteration's training samples, flattened over (step, agent) and filtered to the
/// samples where the module was acting.
struct SampleBatch {
  torch::Tensor observations;   ///< [S, obs]
  torch::Tensor raw_actions;    ///< [S, 3] unclipped samples
  torch::Tensor log_probs;      ///< [S] log pi_old(raw action)
  torch::Tensor modules;        ///< [S] int64 module index
  torch::Tensor noise;          ///< [S] coordination noise of the sample's episode
  /// [S, in], what every critic reads; the observations tensor itself when the method's
  /// critics read the observation (the update then gathers its rows once).
  torch::Tensor critic_input;
  std::vector<torch::Tensor> returns;        ///< per critic, [S] (GAE targets)
  std::vector<torch::Tensor> old_values;     ///< per critic, [S] denormalised
  std::vector<torch::Tensor> advantages;     ///< per critic, [S] raw GAE advantages

  long size() const { return observations.size(0); }
};

}  // namespace ffr
