#include "learn/method.hpp"

#include <algorithm>

#include "learn/method_factories.hpp"

namespace ffr {

void Method::begin_episode(std::span<float> coordination, std::span<float> noise, Rng&) {
  std::fill(coordination.begin(), coordination.end(), 0.0f);
  std::fill(noise.begin(), noise.end(), 0.0f);
}

void Method::critic_input(const RolloutState& state, int k, std::span<float> input) const {
  const auto o = state.observations.subspan(static_cast<std::size_t>(k) * state.observation_size, state.observation_size);
  std::copy(o.begin(), o.end(), input.begin());
}

float reward_for(RewardSignal signal, float own, float mean_field, float global, bool has_neighbours) {
  switch (signal) {
    case RewardSignal::own: return own;
    case RewardSignal::mean_field: return mean_field;
    case RewardSignal::mean_field_or_own: return has_neighbours ? mean_field : own;
    case RewardSignal::global: return global;
  }
  return own;
}

std::unique_ptr<Method> make_method(const LearnSettings& s, int modules) {
  switch (s.algo) {
    case Algorithm::ippo1: return make_ippo1();
    case Algorithm::ippo2: return make_ippo2();
    case Algorithm::mfppo: return make_mfppo();
    case Algorithm::copo: return make_copo(s.lcf_std_init);
    case Algorithm::appo: return make_appo(modules, std::nullopt);
    case Algorithm::fixed_alpha: return make_appo(modules, s.alpha);
  }
  __builtin_unreachable();
}

}  // namespace ffr
