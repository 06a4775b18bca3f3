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

/// The greedy law's constants for these world settings; `loaded_gain` is the drive of a
/// module that holds children (learn.base_loaded_gain; 1 for the greedy controller itself).
deploy::GreedyParameters greedy_parameters(const WorldSettings& world, double loaded_gain = 1.0);

/// Maps a policy's outputs to the actions the modules execute, row by row:
/// clip(base(observation) + output, -1, 1). One instance per set of settings; act() keeps
/// no state, so it is shared freely.
class ActionMap {
 public:
  /// `loaded_gain`: the greedy base's drive for a module that holds children (see
  /// greedy_parameters).
  ActionMap(BaseController base, double loaded_gain, const EnvSettings& settings);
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
