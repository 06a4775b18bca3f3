#include "learn/method.hpp"

#include <algorithm>

#include "env/error.hpp"
#include "learn/methods.hpp"

namespace ffr {

void Method::begin_episode(std::span<float> coordination, std::span<float> noise, Rng&) {
  std::fill(coordination.begin(), coordination.end(), 0.0f);
  std::fill(noise.begin(), noise.end(), 0.0f);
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
  if (s.algo == "ippo1") return make_ippo1();
  if (s.algo == "ippo2") return make_ippo2();
  if (s.algo == "mfppo") return make_mfppo();
  if (s.algo == "copo") return make_copo(s.lcf_std_init);
  if (s.algo == "appo") return make_appo(modules, std::nullopt);
  if (s.algo == "fixed-alpha") return make_appo(modules, s.alpha);
  throw Error("unknown algorithm '" + s.algo + "' (use appo, ippo1, ippo2, mfppo, copo or fixed-alpha)");
}

}  // namespace ffr
