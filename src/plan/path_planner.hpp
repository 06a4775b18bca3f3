#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "env/configuration.hpp"
#include "plan/plan_settings.hpp"

namespace ffr {

/// A module standing still while another moves: the mover's centre must stay at least
/// `clearance` from `centre`.
struct Obstacle {
  int module = 0;
  Vec2 centre = Vec2::Zero();
  double clearance = 1.0;
};

/// One single-module query in the plane: from `from` to `to` inside the box
/// [lower, upper] around the standing modules. `stream` picks the query's random streams.
struct PathRequest {
  Vec2 from = Vec2::Zero();
  Vec2 to = Vec2::Zero();
  std::vector<Obstacle> obstacles;
  Vec2 lower = Vec2::Zero();
  Vec2 upper = Vec2::Zero();
  std::uint64_t stream = 0;
};

/// Plans one path with the configured OMPL planner in a RealVectorStateSpace(2) with an
/// exact segment-versus-disk motion validator, then simplifies it. Only an exact solution
/// counts: nullopt when the planner found none within its iterations. The result starts at
/// `from`, ends at `to` and passes path_is_valid. With rrtstar the result depends only on
/// the request and the settings.
std::optional<std::vector<Vec2>> plan_path(const PathRequest& request, const PathPlannerSettings& settings);

/// True when every segment of the polyline keeps its clearance from every obstacle.
bool path_is_valid(std::span<const Vec2> path, std::span<const Obstacle> obstacles);

/// Throws Error for an unknown planner name or an OMPL parameter the planner does not
/// declare or rejects, naming the key and the planner's known parameters.
void check_planner_settings(const PathPlannerSettings& settings);

}  // namespace ffr
