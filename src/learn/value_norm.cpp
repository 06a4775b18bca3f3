#include "learn/value_norm.hpp"

#include <algorithm>
#include <cmath>

namespace ffr {

void ValueNormalizer::update(const torch::Tensor& targets) {
  const torch::Tensor x = targets.detach().to(torch::kDouble).flatten();
  const double n = static_cast<double>(x.numel());
  if (n == 0) return;
  const double batch_mean = x.mean().item<double>();
  const double batch_m2 = (x - batch_mean).pow(2).sum().item<double>();
  const double total = count_ + n;
  const double delta = batch_mean - mean_;
  mean_ += delta * n / total;
  m2_ += batch_m2 + delta * delta * count_ * n / total;
  count_ = total;
}

// Clamped so that near-constant early targets do not blow the normalised values up.
double ValueNormalizer::std() const { return std::sqrt(std::max(variance(), 1e-2)); }

torch::Tensor ValueNormalizer::normalize(const torch::Tensor& x) const { return (x - mean_) / std(); }

torch::Tensor ValueNormalizer::denormalize(const torch::Tensor& x) const { return x * std() + mean_; }

torch::Tensor ValueNormalizer::state() const {
  return torch::tensor({count_, mean_, m2_}, torch::TensorOptions().dtype(torch::kDouble));
}

void ValueNormalizer::load_state(const torch::Tensor& s) {
  const auto a = s.to(torch::kDouble).contiguous();
  count_ = a[0].item<double>();
  mean_ = a[1].item<double>();
  m2_ = a[2].item<double>();
}

}  // namespace ffr
