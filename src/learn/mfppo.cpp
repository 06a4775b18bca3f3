// MFPPO (SPEC §8): own reward, a critic that also sees the neighbourhood's mean
// observation and mean action; the actor is unchanged.
#include <algorithm>
#include <bit>

#include "env/env.hpp"
#include "learn/method_factories.hpp"

namespace ffr {
namespace {

class Mfppo final : public Method {
 public:
  std::vector<CriticSpec> critics() const override { return {{"V", RewardSignal::own}}; }
  int critic_input_size(int observation_size) const override { return 2 * observation_size + Env::kActionSize; }
  bool critic_input_reads_actions() const override { return true; }
  bool critic_input_is_observation() const override { return false; }

  void critic_input(const RolloutState& state, int k, std::span<float> input) const override {
    const int obs = state.observation_size;
    Method::critic_input(state, k, input);
    std::fill(input.begin() + obs, input.end(), 0.0f);
    const ModuleMask m = state.neighbours[k];
    const int count = mask_count(m);
    if (count == 0) return;
    const int world_first = (k / state.modules) * state.modules;
    for (ModuleMask rest = m; rest != 0; rest &= rest - 1) {
      const int j = world_first + std::countr_zero(rest);
      const float* oj = state.observations.data() + static_cast<std::ptrdiff_t>(j) * obs;
      for (int x = 0; x < obs; ++x) input[obs + x] += oj[x] / static_cast<float>(count);
      const float* aj = state.actions.data() + static_cast<std::ptrdiff_t>(j) * Env::kActionSize;
      for (int x = 0; x < Env::kActionSize; ++x) input[2 * obs + x] += aj[x] / static_cast<float>(count);
    }
  }
};

}  // namespace

std::unique_ptr<Method> make_mfppo() { return std::make_unique<Mfppo>(); }

}  // namespace ffr
