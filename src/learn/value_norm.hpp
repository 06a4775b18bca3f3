#pragma once
#include <torch/torch.h>

namespace ffr {

/// Running mean and variance of a critic's targets (value normalisation, SPEC §8): the
/// critic predicts normalised values; GAE uses denormalised ones.
class ValueNormalizer {
 public:
  /// Folds a batch of targets into the statistics (parallel Welford update, in double).
  void update(const torch::Tensor& targets);
  torch::Tensor normalize(const torch::Tensor& x) const;
  torch::Tensor denormalize(const torch::Tensor& x) const;
  double mean() const { return mean_; }
  double variance() const { return count_ > 0 ? m2_ / count_ : 1.0; }
  double count() const { return count_; }
  /// {count, mean, M2} for checkpoints.
  torch::Tensor state() const;
  void load_state(const torch::Tensor& s);

 private:
  double std() const;
  double count_ = 0, mean_ = 0, m2_ = 0;
};

}  // namespace ffr
