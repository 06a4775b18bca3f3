#pragma once
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "env/controller.hpp"
#include "plan/planner.hpp"

namespace ffr {

/// The centralised planner as a Controller: when an episode begins it plans the episode's
/// task with planner.seed = the episode seed, then tracks that plan. Experiments that take
/// any Controller (rollouts, datasets, comparisons) thereby run the planner unchanged.
class PlanningController final : public Controller {
 public:
  explicit PlanningController(PlanSettings settings);

  void begin_episode(Env& env, std::uint64_t seed) override;
  void act(const Env& env, std::span<float> actions) override;

  /// Every plan made so far, one per episode, in episode order.
  const std::vector<PlanResult>& plans() const { return plans_; }

 private:
  PlanSettings settings_;
  std::vector<PlanResult> plans_;
  std::unique_ptr<Controller> tracking_;
};

/// One plan's status and statistics, as written beside its executed episode.
nlohmann::json plan_to_json(const PlanResult& plan);

}  // namespace ffr
