#include "env/record.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/settings_json.hpp"

namespace ffr {
namespace {

/// Positions are stored to 1e-5 of a module diameter: far below what any metric or
/// drawing resolves, and it keeps episode files a third of the size.
double rounded(double x) { return std::round(x * 1e5) / 1e5; }

nlohmann::json mask_to_json(ModuleMask mask) {
  nlohmann::json list = nlohmann::json::array();
  for (ModuleMask m = mask; m != 0; m &= m - 1) list.push_back(std::countr_zero(m));
  return list;
}

template <class T>
T get(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw Error(where + ": missing '" + key + "'");
  if (!converts_exactly<T>(j.at(key))) throw Error(where + ": '" + key + "' has the wrong type or does not fit it");
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw Error(where + ": '" + key + "' has the wrong type");
  }
}

/// `vectors` as two lists of rounded components, under the keys `x` and `y`.
void write_components(nlohmann::json& j, const char* x, const char* y, const std::vector<Vec2>& vectors) {
  nlohmann::json xs = nlohmann::json::array(), ys = nlohmann::json::array();
  for (const Vec2& v : vectors) {
    xs.push_back(rounded(v.x()));
    ys.push_back(rounded(v.y()));
  }
  j[x] = std::move(xs);
  j[y] = std::move(ys);
}

/// A key that older records lack: `fallback` when absent, else read as get() reads.
template <class T>
T get_or(const nlohmann::json& j, const char* key, const std::string& where, T fallback) {
  return j.is_object() && j.contains(key) ? get<T>(j, key, where) : fallback;
}

/// `values` as floats; one that a float cannot hold is refused, not rounded to infinity.
std::vector<float> floats(const std::vector<double>& values, const char* key, const std::string& where) {
  std::vector<float> out;
  for (double v : values) {
    if (!(std::abs(v) <= std::numeric_limits<float>::max())) {
      throw Error(where + ": '" + key + "' holds a number that does not fit a float");
    }
    out.push_back(static_cast<float>(v));
  }
  return out;
}

}  // namespace

void to_json(nlohmann::json& j, const EpisodeMetrics& m) {
  j = {{"congruence", m.congruence},   {"geometric", m.geometric},
       {"topological", m.topological}, {"average_time", m.average_time},
       {"conflict_rate", m.conflict_rate}, {"completed", m.completed},
       {"conflicts", m.conflicts},     {"steps", m.steps},
       {"terminated", m.terminated}};
}

nlohmann::json episode_to_json(const EpisodeRecord& r) {
  nlohmann::json j;
  j["task"] = r.task;
  j["controller"] = r.controller;
  j["seed"] = r.seed;
  j["radius"] = r.radius;
  j["dt"] = r.dt;
  j["modules"] = r.size();
  nlohmann::json goals = nlohmann::json::array();
  for (const Vec2& g : r.goals) goals.push_back({rounded(g.x()), rounded(g.y())});
  j["goals"] = std::move(goals);
  j["target_parents"] = r.target_parents;
  nlohmann::json frames = nlohmann::json::array();
  for (const RecordedFrame& f : r.frames) {
    nlohmann::json frame = {{"step", f.step}, {"parents", f.parents}, {"terminated", mask_to_json(f.terminated)}};
    write_components(frame, "x", "y", f.positions);
    if (!f.velocities.empty()) write_components(frame, "vx", "vy", f.velocities);
    if (!f.rewards.empty()) frame["reward"] = f.rewards;
    if (!f.coordination.empty()) frame["coordination"] = f.coordination;
    frames.push_back(std::move(frame));
  }
  j["frames"] = std::move(frames);
  nlohmann::json events = nlohmann::json::array();
  for (const ConflictEvent& e : r.events) {
    events.push_back({{"step", e.step}, {"kind", to_string(e.kind)}, {"cause", e.cause}, {"other", e.other}});
  }
  j["events"] = std::move(events);
  j["metrics"] = r.metrics;
  return j;
}

EpisodeRecord episode_from_json(const nlohmann::json& j, const std::string& source) {
  EpisodeRecord r;
  r.task = get<std::string>(j, "task", source);
  r.controller = get_or<std::string>(j, "controller", source, "");
  r.seed = get<std::uint64_t>(j, "seed", source);
  r.radius = get<double>(j, "radius", source);
  r.dt = get<double>(j, "dt", source);
  const int n = get<int>(j, "modules", source);
  if (n < 1 || n > kMaxModules) throw Error(source + ": 'modules' must be in [1, 64]");
  const auto goals = get<std::vector<std::array<double, 2>>>(j, "goals", source);
  r.target_parents = get<std::vector<int>>(j, "target_parents", source);
  if (static_cast<int>(goals.size()) != n || static_cast<int>(r.target_parents.size()) != n) {
    throw Error(source + ": 'goals' and 'target_parents' must have one entry per module");
  }
  for (const auto& g : goals) r.goals.emplace_back(g[0], g[1]);
  const auto frames = get<nlohmann::json>(j, "frames", source);
  if (!frames.is_array() || frames.empty()) throw Error(source + ": 'frames' must be a non-empty list");
  for (const nlohmann::json& f : frames) {
    const std::string where = source + ": frame " + std::to_string(r.frames.size());
    RecordedFrame frame;
    frame.step = get<int>(f, "step", where);
    const auto x = get<std::vector<double>>(f, "x", where), y = get<std::vector<double>>(f, "y", where);
    frame.parents = get<std::vector<int>>(f, "parents", where);
    if (static_cast<int>(x.size()) != n || static_cast<int>(y.size()) != n ||
        static_cast<int>(frame.parents.size()) != n) {
      throw Error(where + ": 'x', 'y' and 'parents' must have one entry per module");
    }
    for (int i = 0; i < n; ++i) {
      if (frame.parents[i] < -1 || frame.parents[i] >= n) throw Error(where + ": parent of module " + std::to_string(i) + " is not a module");
      frame.positions.emplace_back(x[i], y[i]);
    }
    const auto vx = get_or<std::vector<double>>(f, "vx", where, {}), vy = get_or<std::vector<double>>(f, "vy", where, {});
    frame.rewards = floats(get_or<std::vector<double>>(f, "reward", where, {}), "reward", where);
    frame.coordination = floats(get_or<std::vector<double>>(f, "coordination", where, {}), "coordination", where);
    const auto one_each_or_none = [n](std::size_t size) { return size == 0 || static_cast<int>(size) == n; };
    if (vx.size() != vy.size() || !one_each_or_none(vx.size()) || !one_each_or_none(frame.rewards.size()) ||
        !one_each_or_none(frame.coordination.size())) {
      throw Error(where + ": 'vx', 'vy', 'reward' and 'coordination' must have one entry per module, or be absent");
    }
    for (std::size_t i = 0; i < vx.size(); ++i) frame.velocities.emplace_back(vx[i], vy[i]);
    for (int i : get<std::vector<int>>(f, "terminated", where)) {
      if (i < 0 || i >= n) throw Error(where + ": terminated module " + std::to_string(i) + " is not a module");
      frame.terminated |= module_bit(i);
    }
    r.frames.push_back(std::move(frame));
  }
  for (const nlohmann::json& e : get<nlohmann::json>(j, "events", source)) {
    const std::string where = source + ": event";
    ConflictEvent event{get<int>(e, "step", where), conflict_kind_from_string(get<std::string>(e, "kind", where)),
                        get<int>(e, "cause", where), get<int>(e, "other", where)};
    if (event.cause < 0 || event.cause >= n || event.other < 0 || event.other >= n) {
      throw Error(where + " at step " + std::to_string(event.step) + " names a module that does not exist");
    }
    r.events.push_back(event);
  }
  const auto m = get<nlohmann::json>(j, "metrics", source);
  const std::string where = source + ": metrics";
  r.metrics = {get<double>(m, "congruence", where), get<double>(m, "geometric", where),
               get<double>(m, "topological", where), get<double>(m, "average_time", where),
               get<double>(m, "conflict_rate", where), get<int>(m, "completed", where),
               get<int>(m, "conflicts", where), get<int>(m, "steps", where), get<bool>(m, "terminated", where)};
  return r;
}

}  // namespace ffr
