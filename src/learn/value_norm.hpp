#pragma once
#include <torch/torch.h>

namespace ffr {

/// A sample's count, mean and sum of squared deviations (M2), in double.
struct Moments {
  double count = 0, mean = 0, m2 = 0;
};
/// The moments of every element of `x`.
Moments moments_of(const torch::Tensor& x);
/// The moments of the union of two samples (Chan et al.'s parallel update); `a` alone when
/// `b` is empty.
Moments merge(const Moments& a, const Moments& b);

/// Running mean and variance of a critic's targets (value normalisation, SPEC §8): the
/// critic predicts normalised values; GAE uses denormalised ones.
class ValueNormalizer {
 public:
  /// Folds a batch of targets into the statistics (parallel Welford update, in double).
  void update(const torch::Tensor& targets) { update(moments_of(targets)); }
  /// The same from the batch's moments (over every process of a data-parallel run).
  void update(const Moments& batch) { state_ = merge(state_, batch); }
  torch::Tensor normalize(const torch::Tensor& x) const;
  torch::Tensor denormalize(const torch::Tensor& x) const;
  double mean() const { return state_.mean; }
  double variance() const { return state_.count > 0 ? state_.m2 / state_.count : 1.0; }
  double count() const { return state_.count; }
  /// {count, mean, M2} for checkpoints.
  torch::Tensor state() const;
  void load_state(const torch::Tensor& s);

 private:
  double std() const;
  Moments state_;
};

}  // namespace ffr
