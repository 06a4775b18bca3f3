#pragma once
#include <memory>
#include <span>

#include "env/controller.hpp"
#include "plan/plan_settings.hpp"
#include "plan/trajectory.hpp"

namespace ffr {

/// Executes a plan's timed trajectories in the simulator with the same actions a policy
/// emits (sigma1, sigma2, delta_link), so its episodes are scored by the same code.
/// Per module and control step, at t = step * dt:
///  * always: velocity command = planned velocity (of the leg or the prelude) +
///    position_gain * position error, clipped to v_max, turned into a force against the
///    ground damping with velocity_gain feedback (as the greedy controller does), so a
///    standing module holds its planned place;
///  * during a leg (driving, or standing for a release leg): release if latched;
///  * after its last leg, at its slot: latch while touching its target parent and not yet
///    latched to it (the env then picks it);
///  * once every module is at its slot with its target parent: zero action.
class TrackingController final : public Controller {
 public:
  TrackingController(std::shared_ptr<const Schedule> schedule, const TrackingSettings& settings);
  void act(const Env& env, std::span<float> actions) override;

 private:
  std::shared_ptr<const Schedule> schedule_;
  TrackingSettings settings_;
};

}  // namespace ffr
