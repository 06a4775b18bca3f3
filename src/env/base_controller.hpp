#pragma once
#include <span>

#include "core/named_enum.hpp"
#include "deploy/greedy_law.hpp"
#include "env/settings.hpp"

namespace ffr {

/// What a policy's output is added to before it is sent (learn.base, SPEC §8): nothing,
/// or the greedy law of the module's own observation (residual control).
enum class BaseController { none, greedy };
template <>
struct EnumNames<BaseController> {
  static constexpr std::pair<std::string_view, BaseController> names[] = {{"none", BaseController::none},
                                                                           {"greedy", BaseController::greedy}};
};

/// How a residual base departs from the greedy law; the defaults are the law itself, as
/// the greedy controller runs it (docs/formulas.md).
struct BaseTuning {
  double loaded_gain = 1.0;  ///< learn.base_loaded_gain: the drive of a module that holds children
  double speed_lead = 0.0;   ///< learn.base_speed_lead: m/s the desired speed may lead the own speed; 0: no limit
  double approach_gain = deploy::kGreedyGain;  ///< learn.base_approach_gain: 1/s, desired speed per metre near the goal
  double closing_cap = 0.0;  ///< learn.base_closing_cap: m/s a module may close on an unlinked one at contact; 0: no cap
  double loaded_hold = 0.0;  ///< learn.base_loaded_hold: share of a loaded module's strain on its links held; 0: none
  double loaded_hold_seated = 1.0;  ///< learn.base_loaded_hold_seated: share of the hold kept on the target parent
};

/// The greedy law's constants for these world settings, tuned by `tuning`.
deploy::GreedyParameters greedy_parameters(const WorldSettings& world, const BaseTuning& tuning = {});

/// Maps a policy's outputs to the actions the modules execute, row by row:
/// clip(base(observation) + output, -1, 1). One instance per set of settings; act() keeps
/// no state, so it is shared freely.
class ActionMap {
 public:
  /// `tuning`: how the greedy base departs from the greedy law (see greedy_parameters).
  ActionMap(BaseController base, const BaseTuning& tuning, const EnvSettings& settings);
  /// `observations`: rows x observation size; `outputs` and `actions`: rows x 3. `actions`
  /// may be `outputs` itself.
  void apply(std::span<const float> observations, std::span<const float> outputs, std::span<float> actions) const;
  BaseController base() const { return base_; }

 private:
  BaseController base_;
  deploy::GreedyParameters greedy_;
  std::size_t neighbours_;
  std::size_t observation_size_;
};

}  // namespace ffr
