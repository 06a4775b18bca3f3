#include "plan/plan_settings.hpp"

#include <nlopt.hpp>

#include "core/error.hpp"
#include "core/settings_json.hpp"
#include "plan/path_planner.hpp"

namespace ffr {
namespace {

/// The one list of every scalar planner setting (see core/settings_json.hpp);
/// planner.params is an object of strings and is read beside it.
struct PlanSettingsFields {
  template <class Settings, class Visit>
  void operator()(Settings& s, Visit&& visit) const {
    visit("planner", "name", s.planner.name);
    visit("planner", "iterations", s.planner.iterations);
    visit("planner", "range", s.planner.range);
    visit("planner", "goal_bias", s.planner.goal_bias);
    visit("planner", "seed", s.planner.seed);
    visit("planner", "time_limit", s.planner.time_limit);
    visit("ordering", "park_spacing", s.ordering.park_spacing);
    visit("ordering", "park_clearance", s.ordering.park_clearance);
    visit("ordering", "grid_cell", s.ordering.grid_cell);
    visit("schedule", "cruise_speed", s.schedule.cruise_speed);
    visit("schedule", "arrival_speed", s.schedule.arrival_speed);
    visit("schedule", "arrival_length", s.schedule.arrival_length);
    visit("schedule", "static_margin", s.schedule.static_margin);
    visit("schedule", "pair_margin", s.schedule.pair_margin);
    visit("schedule", "check_dt", s.schedule.check_dt);
    visit("schedule", "start_step", s.schedule.start_step);
    visit("schedule", "release_delay", s.schedule.release_delay);
    visit("schedule", "latch_delay", s.schedule.latch_delay);
    visit("optimizer", "name", s.optimizer.name);
    visit("optimizer", "algorithm", s.optimizer.algorithm);
    visit("optimizer", "maxeval", s.optimizer.maxeval);
    visit("optimizer", "inner_maxeval", s.optimizer.inner_maxeval);
    visit("optimizer", "max_seconds", s.optimizer.max_seconds);
    visit("optimizer", "xtol_rel", s.optimizer.xtol_rel);
    visit("optimizer", "sample_dt", s.optimizer.sample_dt);
    visit("optimizer", "ks_sharpness", s.optimizer.ks_sharpness);
    visit("tracking", "position_gain", s.tracking.position_gain);
    visit("tracking", "velocity_gain", s.tracking.velocity_gain);
  }
};

void require_positive(const std::string& key, double value) { require_setting(value > 0, key, "must be > 0", value); }

}  // namespace

std::vector<std::string> path_planner_names() { return {"rrtstar", "prmstar", "bitstar"}; }

void validate(const PlanSettings& s) {
  require_setting(s.planner.iterations >= 1, "planner.iterations", "must be >= 1", s.planner.iterations);
  require_positive("planner.range", s.planner.range);
  require_positive("planner.time_limit", s.planner.time_limit);
  require_setting(s.planner.goal_bias >= 0 && s.planner.goal_bias <= 1, "planner.goal_bias", "must be in [0, 1]",
          s.planner.goal_bias);
  require_positive("ordering.park_spacing", s.ordering.park_spacing);
  require_positive("ordering.park_clearance", s.ordering.park_clearance);
  require_setting(s.ordering.grid_cell > 0 && s.ordering.grid_cell <= 0.25, "ordering.grid_cell", "must be in (0, 0.25]",
          s.ordering.grid_cell);
  const auto& t = s.schedule;
  require_setting(t.cruise_speed > 0 && t.cruise_speed <= 1, "schedule.cruise_speed", "must be in (0, 1]", t.cruise_speed);
  require_setting(t.arrival_speed > 0 && t.arrival_speed <= t.cruise_speed, "schedule.arrival_speed",
          "must be in (0, schedule.cruise_speed]", t.arrival_speed);
  require_setting(t.arrival_length >= 0, "schedule.arrival_length", "must be >= 0", t.arrival_length);
  require_setting(t.static_margin >= 0, "schedule.static_margin", "must be >= 0", t.static_margin);
  require_setting(t.pair_margin >= 0, "schedule.pair_margin", "must be >= 0", t.pair_margin);
  require_positive("schedule.check_dt", t.check_dt);
  require_positive("schedule.start_step", t.start_step);
  require_setting(t.release_delay >= 0, "schedule.release_delay", "must be >= 0", t.release_delay);
  require_setting(t.latch_delay >= 0, "schedule.latch_delay", "must be >= 0", t.latch_delay);
  const auto& o = s.optimizer;
  if (o.name != "nlopt" && o.name != "none") {
    throw Error("setting 'optimizer.name' = '" + o.name + "' is unknown: use nlopt or none");
  }
  if (static_cast<int>(nlopt_algorithm_from_string(o.algorithm.c_str())) < 0) {
    throw Error("setting 'optimizer.algorithm' = '" + o.algorithm +
                "' is not an NLopt algorithm name (e.g. LD_MMA, LD_CCSAQ, LD_SLSQP, LN_COBYLA)");
  }
  try {
    nlopt::opt probe(o.algorithm.c_str(), 1);
    probe.add_inequality_constraint([](unsigned, const double*, double*, void*) { return 0.0; }, nullptr);
  } catch (const std::invalid_argument&) {
    throw Error("setting 'optimizer.algorithm' = '" + o.algorithm +
                "' takes no inequality constraints: use LD_MMA, LD_CCSAQ, LD_SLSQP or LN_COBYLA");
  }
  require_setting(o.maxeval >= 1, "optimizer.maxeval", "must be >= 1", o.maxeval);
  require_setting(o.inner_maxeval >= 1, "optimizer.inner_maxeval", "must be >= 1", o.inner_maxeval);
  require_positive("optimizer.max_seconds", o.max_seconds);
  require_setting(o.xtol_rel > 0, "optimizer.xtol_rel", "must be > 0", o.xtol_rel);
  require_positive("optimizer.sample_dt", o.sample_dt);
  require_positive("optimizer.ks_sharpness", o.ks_sharpness);
  require_setting(s.tracking.position_gain >= 0, "tracking.position_gain", "must be >= 0", s.tracking.position_gain);
  require_setting(s.tracking.velocity_gain >= 0, "tracking.velocity_gain", "must be >= 0", s.tracking.velocity_gain);
  check_planner_settings(s.planner);
}

void to_json(nlohmann::json& j, const PlanSettings& s) {
  j = settings_to_json(s, PlanSettingsFields{});
  j["planner"]["params"] = s.planner.params;
}

void from_json(const nlohmann::json& j, PlanSettings& s) {
  nlohmann::json scalars = j;
  if (j.is_object() && j.contains("planner") && j["planner"].is_object() && j["planner"].contains("params")) {
    const nlohmann::json& params = j["planner"]["params"];
    if (!params.is_object()) throw Error("setting 'planner.params' must be an object of strings");
    s.planner.params.clear();
    for (const auto& [key, value] : params.items()) {
      if (!value.is_string()) {
        throw Error("setting 'planner.params." + key + "' must be a string, got " + json_text(value));
      }
      s.planner.params[key] = value.get<std::string>();
    }
    scalars["planner"].erase("params");
  }
  settings_from_json(scalars, s, PlanSettingsFields{});
}

}  // namespace ffr
