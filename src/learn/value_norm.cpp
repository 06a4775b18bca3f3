#include "learn/value_norm.hpp"

#include <algorithm>
#include <cmath>

namespace ffr {

Moments moments_of(const torch::Tensor& x) {
  const torch::Tensor d = x.detach().to(torch::kDouble).flatten();
  if (d.numel() == 0) return {};
  const double mean = d.mean().item<double>();
  return {static_cast<double>(d.numel()), mean, (d - mean).pow(2).sum().item<double>()};
}

Moments merge(const Moments& a, const Moments& b) {
  if (b.count == 0) return a;
  const double total = a.count + b.count;
  const double delta = b.mean - a.mean;
  return {total, a.mean + delta * b.count / total, a.m2 + (b.m2 + delta * delta * a.count * b.count / total)};
}

// Clamped so that near-constant early targets do not blow the normalised values up.
double ValueNormalizer::std() const { return std::sqrt(std::max(variance(), 1e-2)); }

torch::Tensor ValueNormalizer::normalize(const torch::Tensor& x) const { return (x - state_.mean) / std(); }

torch::Tensor ValueNormalizer::denormalize(const torch::Tensor& x) const { return x * std() + state_.mean; }

torch::Tensor ValueNormalizer::state() const {
  return torch::tensor({state_.count, state_.mean, state_.m2}, torch::TensorOptions().dtype(torch::kDouble));
}

void ValueNormalizer::load_state(const torch::Tensor& s) {
  const auto a = s.to(torch::kDouble).contiguous();
  state_ = {a[0].item<double>(), a[1].item<double>(), a[2].item<double>()};
}

}  // namespace ffr
