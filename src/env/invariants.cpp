#include "env/invariants.hpp"

#include <algorithm>
#include <vector>

#include "env/env.hpp"

namespace ffr {
namespace {

bool violated(InvariantRecord& record, const std::string& what) {
  record.violation = what;
  return false;
}

bool in_percent(double x) { return x >= 0.0 && x <= 100.0; }

}  // namespace

bool check_state(const Env& env, InvariantRecord& record, const InvariantTolerances& tolerances) {
  const int n = env.size();
  const WorldSettings& w = env.settings().world;
  const auto p = env.positions();
  const auto v = env.velocities();
  const auto parents = env.parents();
  for (int i = 0; i < n; ++i) {
    const std::string module = "module " + std::to_string(i);
    if (!p[i].allFinite() || !v[i].allFinite()) return violated(record, module + " has a non-finite state");
    const double speed = v[i].norm();
    record.max_speed = std::max(record.max_speed, speed);
    if (speed > w.v_max + tolerances.speed) return violated(record, module + " moves at " + std::to_string(speed));
    const int parent = parents[i];
    if (parent < kNoParent || parent >= n || parent == i) {
      return violated(record, module + " has parent " + std::to_string(parent));
    }
    if (parent >= 0) {
      ++record.latched;
      // One connector each: a latched pair is one edge, never latched both ways.
      if (parents[parent] == i) {
        return violated(record, module + " and module " + std::to_string(parent) + " are each other's parent");
      }
      const double d = (p[i] - p[parent]).norm();
      record.max_latch = std::max(record.max_latch, d);
      if (d > 2 * w.radius + w.c_tol) {
        return violated(record, module + " is latched to " + std::to_string(parent) + " at " + std::to_string(d));
      }
    }
    for (int j = i + 1; j < n; ++j) {
      const double d = (p[i] - p[j]).norm();
      record.min_distance = std::min(record.min_distance, d);
      if (d < 2 * w.radius - tolerances.overlap) {
        return violated(record, module + " overlaps module " + std::to_string(j) + ": centre distance " +
                                           std::to_string(d));
      }
    }
  }
  // The link graph is exactly the parent pointers (each row of delta has at most one 1).
  if (!(env.links() == LinkGraph::from_parents(parents))) {
    return violated(record, "the link graph does not match the parents");
  }
  ++record.states;
  return true;
}

bool check_metrics(const Env& env, InvariantRecord& record) {
  const EpisodeMetrics m = env.metrics();
  const EpisodeSettings& e = env.settings().episode;
  const double longest = e.t_max * env.settings().world.dt;
  const bool ok = in_percent(m.congruence) && in_percent(100.0 * m.geometric) && in_percent(100.0 * m.topological) &&
                  in_percent(m.conflict_rate) && m.average_time >= 0.0 && m.average_time <= longest + 1e-9 &&
                  m.completed >= 0 && m.completed <= env.size() && m.conflicts >= 0 && m.steps >= 1 &&
                  m.steps <= e.t_max;
  if (!ok) {
    return violated(record,
                    "metrics out of range: MC " + std::to_string(m.congruence) + ", AT " + std::to_string(m.average_time) +
                        ", CR " + std::to_string(m.conflict_rate) + ", " + std::to_string(m.completed) +
                        " completed, " + std::to_string(m.steps) + " steps");
  }
  ++record.episodes;
  return true;
}

void RandomLinkDriver::act(const Env& env, std::span<float> actions) {
  for (int i = 0; i < env.size(); ++i) {
    float* a = &actions[static_cast<std::size_t>(Env::kActionSize * i)];
    a[0] = static_cast<float>(uniform(rng_, -1.0, 1.0));
    a[1] = static_cast<float>(uniform(rng_, -1.0, 1.0));
    if (links_ == Links::uniform) {
      a[2] = static_cast<float>(uniform(rng_, -1.0, 1.0));
    } else {
      const double u = uniform(rng_, 0.0, 1.0);
      a[2] = u < 0.10 ? 1.0f : u < 0.12 ? -1.0f : 0.0f;
    }
  }
}

bool play_checked(Env& env, Controller& controller, long steps, std::uint64_t seed, InvariantRecord& record,
                  const std::string& name, const InvariantTolerances& tolerances) {
  std::vector<float> actions(static_cast<std::size_t>(env.size()) * Env::kActionSize);
  std::uint64_t episode = 0;
  const auto begin = [&] {
    const std::uint64_t s = episode_seed(seed, 0, episode);
    env.reset(s);
    controller.begin_episode(env, s);
  };
  const auto failed = [&](const std::string& where) {
    record.violation = name + " " + where + ": " + record.violation;
    return false;
  };
  begin();
  if (!check_state(env, record, tolerances)) return failed("at reset");
  for (long t = 0; t < steps; ++t) {
    controller.act(env, actions);
    env.step(actions);
    if (!check_state(env, record, tolerances)) return failed("step " + std::to_string(t));
    if (env.done()) {
      if (!check_metrics(env, record)) return failed("step " + std::to_string(t));
      ++episode;
      begin();
    }
  }
  return true;
}

}  // namespace ffr
