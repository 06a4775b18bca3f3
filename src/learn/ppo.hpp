#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include <torch/torch.h>

#include "env/rng.hpp"
#include "learn/batch.hpp"
#include "learn/behaviour_cloning.hpp"
#include "learn/collective.hpp"
#include "learn/learn_settings.hpp"
#include "learn/method.hpp"
#include "learn/networks.hpp"
#include "learn/value_norm.hpp"

namespace ffr {

/// The per-sample terms of the clipped surrogate (4): -min(rho A, clip(rho, 1 - eps, 1 + eps) A).
torch::Tensor clipped_surrogate_terms(const torch::Tensor& log_probs, const torch::Tensor& old_log_probs,
                                      const torch::Tensor& advantages, double clip);
/// The clipped surrogate (4): the mean of its terms.
torch::Tensor clipped_surrogate_loss(const torch::Tensor& log_probs, const torch::Tensor& old_log_probs,
                                     const torch::Tensor& advantages, double clip);

/// (x - mean) / max(std, 1e-4), with the statistics it used: those of x on every process of
/// `group` together (collective).
struct Standardized {
  torch::Tensor values;
  double mean, std;
};
Standardized standardize(const torch::Tensor& x, const Collective& group = single_process());

/// How an update cuts its samples into minibatches when they are spread over processes:
/// each process cuts its own samples into slices of learn.minibatch / processes, and
/// minibatch j is the union of every process's slice j (a process short of samples adds an
/// empty one), so every process takes the same optimiser steps. Alone, it is the usual cut.
struct MinibatchPlan {
  /// Collective: learns every process's sample count.
  MinibatchPlan(long local_samples, int minibatch, const Collective& group);
  long size;                  ///< the slice length of one process
  std::vector<long> samples;  ///< every process's sample count, in rank order
  int rank = 0;               ///< this process
  long local_samples() const { return samples[static_cast<std::size_t>(rank)]; }
  long count() const;       ///< minibatches per epoch
  long rows(long j) const;  ///< the rows of minibatch j over every process
};

/// The PPO core shared by every method (SPEC §8): the actor, one critic per CriticSpec
/// with its value normaliser, one Adam optimiser over all of them, and the meta step on
/// the method's coordination parameters. With a `group` of several processes, update() is
/// data-parallel: each process passes its own samples, and every process takes the same
/// steps, those of one learner on the union of the samples (docs/scaling.md).
class PpoLearner {
 public:
  PpoLearner(const LearnSettings& settings, Method& method, int observation_size, int critic_input_size,
             const Collective& group = single_process());

  Actor& actor() { return actor_; }
  const std::vector<Mlp>& critics() const { return critics_; }
  std::vector<ValueNormalizer>& normalizers() { return normalizers_; }
  /// Every critic's denormalised values, [critics, S].
  torch::Tensor values(const torch::Tensor& critic_input);

  /// PPO epochs then, for methods that have one, the meta step. Returns loss figures.
  /// Without `train_actor` only the critics learn (learn.critic_warmup): the actor and the
  /// coordination parameters stay as they are.
  nlohmann::json update(const SampleBatch& batch, Rng& rng, const CloningTerm& cloning = {}, bool train_actor = true);

  /// Caps the log-std at the schedule of learn.log_std_decay_steps after `agent_steps`
  /// (nothing when there is no schedule).
  void apply_log_std_schedule(std::int64_t agent_steps);

  /// Gives every process of the group the root's networks (collective), e.g. after a warm
  /// start that each process took with its own generator.
  void broadcast_parameters();
  /// A sum over every network parameter and normaliser statistic, for checking that
  /// processes agree.
  double parameter_checksum() const;

  void save(torch::serialize::OutputArchive& archive) const;
  void load(torch::serialize::InputArchive& archive);

 private:
  std::vector<torch::Tensor> network_parameters() const;
  nlohmann::json meta_step(const SampleBatch& batch, const MinibatchPlan& plan, const Standardized& policy_advantage,
                           const torch::Tensor& global_advantage, Actor& old_actor, Rng& rng);
  /// The elementwise sums of `mine` over the processes, added in rank order.
  std::vector<double> sum_in_rank_order(const std::vector<double>& mine) const;

  LearnSettings s_;
  Method& method_;
  const Collective& group_;
  std::vector<float> reduce_buffer_;  ///< what sum_over_processes sends, kept between calls
  bool exact_meta_gradient_;  ///< the meta step's weights: per sample (eq. 9), or CoPO's factorised mean
  Actor actor_;
  std::vector<Mlp> critics_;
  std::vector<ValueNormalizer> normalizers_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  std::unique_ptr<torch::optim::Adam> meta_optimizer_;
};

/// A random permutation of 0..n-1 from the portable generator (so shuffles replay exactly).
torch::Tensor permutation(long n, Rng& rng);

}  // namespace ffr
