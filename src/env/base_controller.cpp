#include "env/base_controller.hpp"

#include <algorithm>

#include "env/env.hpp"
#include "env/observation.hpp"

namespace ffr {

deploy::GreedyParameters greedy_parameters(const WorldSettings& w, const BaseTuning& tuning) {
  return {static_cast<float>(w.v_max),       static_cast<float>(w.mass),
          static_cast<float>(w.linear_damping), static_cast<float>(w.f_max),
          static_cast<float>(2.0 * w.radius + w.c_tol), static_cast<float>(tuning.loaded_gain),
          static_cast<float>(tuning.speed_lead), static_cast<float>(tuning.approach_gain),
          static_cast<float>(tuning.closing_cap), static_cast<float>(tuning.loaded_hold),
          static_cast<float>(tuning.loaded_hold_seated)};
}

ActionMap::ActionMap(BaseController base, const BaseTuning& tuning, const EnvSettings& settings)
    : base_(base),
      greedy_(greedy_parameters(settings.world, tuning)),
      neighbours_(static_cast<std::size_t>(settings.observation.neighbours)),
      observation_size_(static_cast<std::size_t>(observation_size(settings.observation))) {}

void ActionMap::apply(std::span<const float> observations, std::span<const float> outputs,
                      std::span<float> actions) const {
  constexpr std::size_t kAct = Env::kActionSize;
  const std::size_t rows = outputs.size() / kAct;
  for (std::size_t r = 0; r < rows; ++r) {
    const float* out = outputs.data() + r * kAct;
    float* act = actions.data() + r * kAct;
    if (base_ == BaseController::greedy) {
      deploy::residual_action(observations.data() + r * observation_size_, neighbours_, greedy_, out, act);
    } else {
      for (std::size_t c = 0; c < kAct; ++c) act[c] = std::clamp(out[c], -1.0f, 1.0f);
    }
  }
}

}  // namespace ffr
