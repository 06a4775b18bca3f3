#include "plan/tracking_controller.hpp"

#include "env/env.hpp"

#include <algorithm>

namespace ffr {

TrackingController::TrackingController(std::shared_ptr<const Schedule> schedule, const TrackingSettings& settings)
    : schedule_(std::move(schedule)), settings_(settings) {}

void TrackingController::act(const Env& env, std::span<float> actions) {
  const WorldSettings& w = env.settings().world;
  const Task& task = env.task();
  const Schedule& plan = *schedule_;
  const auto parents = env.parents();
  const double t = env.step_count() * w.dt;
  std::fill(actions.begin(), actions.end(), 0.0f);
  bool all_done = true;
  for (int i = 0; i < env.size(); ++i) {
    all_done = all_done && parents[i] == task.target_parent[i] && t >= plan.makespan();
  }
  if (all_done) return;

  for (int i = 0; i < env.size(); ++i) {
    const auto& legs = plan.legs_of_module[i];
    if (legs.empty()) continue;
    const int leg = plan.active_leg(i, t);
    Vec2 command = plan.velocity(i, t) + settings_.position_gain * (plan.position(i, t) - env.positions()[i]);
    if (command.norm() > w.v_max) command *= w.v_max / command.norm();
    const Vec2 force = w.mass * (w.linear_damping * command + settings_.velocity_gain * (command - env.velocities()[i]));
    actions[3 * i] = static_cast<float>(std::clamp(force.x() / w.f_max, -1.0, 1.0));
    actions[3 * i + 1] = static_cast<float>(std::clamp(force.y() / w.f_max, -1.0, 1.0));

    const Leg& last = plan.legs[legs.back()];
    const int target_parent = task.target_parent[i];
    if (leg >= 0 && parents[i] >= 0) {
      actions[3 * i + 2] = -1.0f;
    } else if (leg < 0 && t >= last.end() && last.move.kind == MoveKind::to_slot && target_parent >= 0 &&
               parents[i] != target_parent && env.touching(i, target_parent)) {
      actions[3 * i + 2] = 1.0f;
    }
  }
}

}  // namespace ffr
