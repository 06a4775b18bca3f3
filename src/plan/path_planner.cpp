#include "plan/path_planner.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <mutex>
#include <string>

#include "core/error.hpp"
#include "core/text.hpp"
#include "env/rng.hpp"
#include "plan/segment_disk.hpp"

namespace ffr {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

/// OMPL seeds every generator from one process-wide sequence that can be fixed only before
/// the first generator exists; the query streams below are reseeded locally anyway, so this
/// only keeps OMPL from seeding itself from the clock, and quietens its progress messages.
void prepare_ompl() {
  static std::once_flag once;
  std::call_once(once, [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(1);
  });
}

std::uint_fast32_t local_seed(std::uint64_t seed, std::uint64_t stream, std::uint64_t role) {
  return static_cast<std::uint_fast32_t>(mix_seed(mix_seed(seed ^ mix_seed(stream)) ^ role) >> 32);
}

/// A planner or simplifier whose own generator is seeded per query.
template <class Base>
class Seeded final : public Base {
 public:
  Seeded(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : Base(si) { this->rng_.setLocalSeed(seed); }
};

class SeededSampler final : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

Vec2 to_vec(const ob::State* state) {
  const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
  return {s->values[0], s->values[1]};
}

/// Exact continuous collision checking: a straight motion is valid iff its segment clears
/// every obstacle disk (OMPL's default validator only samples the segment and can tunnel).
class SegmentMotionValidator final : public ob::MotionValidator {
 public:
  SegmentMotionValidator(ob::SpaceInformation* si, std::vector<Obstacle> obstacles)
      : ob::MotionValidator(si), obstacles_(std::move(obstacles)) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const Vec2 a = to_vec(s1), b = to_vec(s2);
    const bool inside = si_->satisfiesBounds(s2);
    const bool ok = inside && [&] {
      for (const Obstacle& o : obstacles_) {
        if (!segment_clears_disk(a, b, o.centre, o.clearance)) return false;
      }
      return true;
    }();
    (ok ? valid_ : invalid_)++;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    const Vec2 a = to_vec(s1), b = to_vec(s2);
    double fraction = si_->satisfiesBounds(s2) ? 1.0 : 0.0;
    for (const Obstacle& o : obstacles_) fraction = std::min(fraction, segment_clear_fraction(a, b, o.centre, o.clearance));
    if (fraction >= 1.0) {
      valid_++;
      return true;
    }
    // Step back slightly from the contact so that the reported state is itself valid.
    last_valid.second = std::max(0.0, fraction - 1e-6);
    if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, last_valid.second, last_valid.first);
    invalid_++;
    return false;
  }

 private:
  std::vector<Obstacle> obstacles_;
};

ob::PlannerPtr make_planner(const ob::SpaceInformationPtr& si, const PathPlannerSettings& settings,
                            std::uint_fast32_t seed) {
  ob::PlannerPtr planner;
  if (settings.name == "rrtstar") planner = std::make_shared<Seeded<og::RRTstar>>(si, seed);
  else if (settings.name == "prmstar") planner = std::make_shared<Seeded<og::PRMstar>>(si, seed);
  // OMPL reserves the name BITstar for the r-disc variant; the default is k-nearest.
  else if (settings.name == "bitstar") planner = std::make_shared<og::BITstar>(si, "kBITstar");
  else {
    throw Error("setting 'planner.name' = '" + settings.name + "' is unknown: use " + joined(path_planner_names()));
  }
  auto& params = planner->params();
  if (params.hasParam("range")) params.setParam("range", std::to_string(settings.range));
  if (params.hasParam("goal_bias")) params.setParam("goal_bias", std::to_string(settings.goal_bias));
  for (const auto& [key, value] : settings.params) {
    if (!params.hasParam(key)) {
      std::vector<std::string> names;
      params.getParamNames(names);
      std::string known;
      for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
      throw Error("setting 'planner.params." + key + "': planner '" + settings.name +
                  "' has no OMPL parameter '" + key + "' (known: " + known + ")");
    }
    if (!params.setParam(key, value)) {
      throw Error("setting 'planner.params." + key + "' = '" + value + "' is rejected by OMPL planner '" +
                  settings.name + "'");
    }
  }
  return planner;
}

ob::SpaceInformationPtr make_space(const Vec2& lower, const Vec2& upper, std::uint_fast32_t sampler_seed) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  for (int d = 0; d < 2; ++d) {
    bounds.setLow(d, lower[d]);
    bounds.setHigh(d, upper[d]);
  }
  space->setBounds(bounds);
  space->setStateSamplerAllocator(
      [sampler_seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, sampler_seed); });
  return std::make_shared<ob::SpaceInformation>(space);
}

}  // namespace

bool path_is_valid(std::span<const Vec2> path, std::span<const Obstacle> obstacles) {
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    for (const Obstacle& o : obstacles) {
      if (!segment_clears_disk(path[k], path[k + 1], o.centre, o.clearance)) return false;
    }
  }
  return true;
}

void check_planner_settings(const PathPlannerSettings& settings) {
  prepare_ompl();
  const auto si = make_space(Vec2(0, 0), Vec2(1, 1), 1);
  si->setStateValidityChecker([](const ob::State*) { return true; });
  si->setup();
  make_planner(si, settings, 1);
}

std::optional<std::vector<Vec2>> plan_path(const PathRequest& request, const PathPlannerSettings& settings) {
  prepare_ompl();
  const auto si = make_space(request.lower, request.upper, local_seed(settings.seed, request.stream, 1));
  const std::vector<Obstacle>& obstacles = request.obstacles;
  si->setStateValidityChecker([&si, &obstacles](const ob::State* state) {
    if (!si->satisfiesBounds(state)) return false;
    const Vec2 p = to_vec(state);
    for (const Obstacle& o : obstacles) {
      if ((p - o.centre).norm() < o.clearance) return false;
    }
    return true;
  });
  si->setMotionValidator(std::make_shared<SegmentMotionValidator>(si.get(), obstacles));
  si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> start(si->getStateSpace()), goal(si->getStateSpace());
  start[0] = request.from.x();
  start[1] = request.from.y();
  goal[0] = request.to.x();
  goal[1] = request.to.y();
  if (!si->isValid(start.get()) || !si->isValid(goal.get())) return std::nullopt;

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal, 1e-6);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  const ob::PlannerPtr planner = make_planner(si, settings, local_seed(settings.seed, request.stream, 2));
  planner->setProblemDefinition(pdef);
  planner->setup();
  ob::IterationTerminationCondition iterations(static_cast<unsigned>(settings.iterations));
  planner->solve(ob::PlannerTerminationCondition(iterations));
  std::optional<std::vector<Vec2>> result;
  if (pdef->hasExactSolution()) {
    auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
    Seeded<og::PathSimplifier> simplifier(si, local_seed(settings.seed, request.stream, 3));
    simplifier.simplifyMax(path);
    std::vector<Vec2> points;
    for (const ob::State* s : path.getStates()) {
      const Vec2 p = to_vec(s);
      if (points.empty() || (p - points.back()).norm() > 1e-9) points.push_back(p);
    }
    points.front() = request.from;
    points.back() = request.to;
    if (points.size() >= 2 && path_is_valid(points, obstacles)) result = std::move(points);
  }
  planner->clear();
  return result;
}

}  // namespace ffr
