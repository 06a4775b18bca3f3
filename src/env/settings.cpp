#include "env/settings.hpp"

#include <cmath>
#include <sstream>
#include <string_view>

#include "core/error.hpp"
#include "core/file_io.hpp"
#include "core/settings_json.hpp"
#include "env/shapes.hpp"
#include "env/termination.hpp"

namespace ffr {
namespace {

/// The one list of every environment setting (see settings_json.hpp).
struct EnvSettingsFields {
  template <class Settings, class Visit>
  void operator()(Settings& s, Visit&& visit) const {
    visit("world", "radius", s.world.radius);
    visit("world", "mass", s.world.mass);
    visit("world", "linear_damping", s.world.linear_damping);
    visit("world", "f_max", s.world.f_max);
    visit("world", "v_max", s.world.v_max);
    visit("world", "dt", s.world.dt);
    visit("world", "substeps", s.world.substeps);
    visit("world", "velocity_iterations", s.world.velocity_iterations);
    visit("world", "position_iterations", s.world.position_iterations);
    visit("world", "c_tol", s.world.c_tol);
    visit("world", "module_friction", s.world.module_friction);
    visit("world", "restitution", s.world.restitution);
    visit("faults", "latch_break_force", s.faults.latch_break_force);
    visit("faults", "dead_motor_module", s.faults.dead_motor_module);
    visit("faults", "dead_motor_step", s.faults.dead_motor_step);
    visit("faults", "sensor_noise", s.faults.sensor_noise);
    visit("faults", "message_loss", s.faults.message_loss);
    visit("task", "name", s.task.name);
    visit("task", "start", s.task.start);
    visit("task", "target", s.task.target);
    visit("task", "modules", s.task.modules);
    visit("task", "modules_max", s.task.modules_max);
    visit("task", "holes", s.task.holes);
    visit("task", "jitter", s.task.jitter);
    visit("task", "center_target", s.task.center_target);
    visit("observation", "sensing_radius", s.observation.sensing_radius);
    visit("observation", "neighbours", s.observation.neighbours);
    visit("observation", "latch_strain", s.observation.latch_strain);
    visit("reward", "c_p", s.reward.c_p);
    visit("reward", "c_q", s.reward.c_q);
    visit("reward", "c_t", s.reward.c_t);
    visit("reward", "c_c", s.reward.c_c);
    visit("reward", "c_s", s.reward.c_s);
    visit("reward", "strain_onset", s.reward.strain_onset);
    visit("reward", "c_b", s.reward.c_b);
    visit("reward", "c_a", s.reward.c_a);
    visit("conflicts", "collision_speed", s.conflicts.collision_speed);
    visit("episode", "t_max", s.episode.t_max);
    visit("episode", "termination", s.episode.termination);
    visit("episode", "fixed_steps", s.episode.fixed_steps);
    visit("episode", "tau", s.episode.tau);
  }
};

}  // namespace

void to_json(nlohmann::json& j, const EnvSettings& s) { j = settings_to_json(s, EnvSettingsFields{}); }

void from_json(const nlohmann::json& j, EnvSettings& s) { settings_from_json(j, s, EnvSettingsFields{}); }

void require_setting(bool condition, const std::string& key, const std::string& rule, double value) {
  if (!condition) {
    std::ostringstream shown;
    shown << value;
    throw Error("setting '" + key + "' = " + shown.str() + " is out of range: " + rule);
  }
}

void validate(const EnvSettings& s) {
  const auto& w = s.world;
  require_setting(w.radius > 0, "world.radius", "must be > 0", w.radius);
  require_setting(w.mass > 0, "world.mass", "must be > 0", w.mass);
  require_setting(w.linear_damping >= 0, "world.linear_damping", "must be >= 0", w.linear_damping);
  require_setting(w.f_max > 0, "world.f_max", "must be > 0", w.f_max);
  require_setting(w.v_max > 0, "world.v_max", "must be > 0", w.v_max);
  require_setting(w.dt > 0 && w.dt <= 1, "world.dt", "must be in (0, 1]", w.dt);
  require_setting(w.substeps >= 1 && w.substeps <= 64, "world.substeps", "must be in [1, 64]", w.substeps);
  require_setting(w.velocity_iterations >= 1 && w.velocity_iterations <= 100, "world.velocity_iterations",
          "must be in [1, 100]", w.velocity_iterations);
  require_setting(w.position_iterations >= 0 && w.position_iterations <= 100, "world.position_iterations",
          "must be in [0, 100]", w.position_iterations);
  require_setting(w.c_tol > 0 && w.c_tol < w.radius, "world.c_tol", "must be in (0, radius)", w.c_tol);
  require_setting(w.module_friction >= 0, "world.module_friction", "must be >= 0", w.module_friction);
  require_setting(w.restitution >= 0 && w.restitution <= 1, "world.restitution", "must be in [0, 1]", w.restitution);
  const auto& f = s.faults;
  require_setting(f.latch_break_force >= 0, "faults.latch_break_force", "must be >= 0 (0 = off)", f.latch_break_force);
  require_setting(f.dead_motor_module >= -1 && f.dead_motor_module < s.task.modules, "faults.dead_motor_module",
          "must be -1 (none) or a module index below task.modules", f.dead_motor_module);
  require_setting(f.dead_motor_step >= 0, "faults.dead_motor_step", "must be >= 0", f.dead_motor_step);
  require_setting(f.sensor_noise >= 0, "faults.sensor_noise", "must be >= 0", f.sensor_noise);
  require_setting(f.message_loss >= 0 && f.message_loss < 1, "faults.message_loss", "must be in [0, 1)", f.message_loss);
  require_setting(s.task.modules >= 1 && s.task.modules <= 64, "task.modules", "must be in [1, 64]", s.task.modules);
  require_setting(s.task.modules_max >= 0 && s.task.modules_max <= 64, "task.modules_max",
                  "must be in [0, 64] (0 = no range)", s.task.modules_max);
  require_setting(s.task.jitter >= 0 && s.task.jitter < 0.25, "task.jitter", "must be in [0, 0.25)", s.task.jitter);
  require_setting(s.task.holes >= 0 && s.task.holes <= kMaxRandomShapeHoles, "task.holes",
                  "must be in [0, " + std::to_string(kMaxRandomShapeHoles) + "]",
                  s.task.holes);
  require_setting(s.observation.sensing_radius > 0, "observation.sensing_radius", "must be > 0", s.observation.sensing_radius);
  require_setting(s.observation.neighbours >= 0 && s.observation.neighbours <= 63, "observation.neighbours",
          "must be in [0, 63]", s.observation.neighbours);
  for (const auto& [key, value] : {std::pair{"reward.c_p", s.reward.c_p}, std::pair{"reward.c_q", s.reward.c_q},
                                   std::pair{"reward.c_t", s.reward.c_t}}) {
    require_setting(std::isfinite(value), key, "must be finite", value);
  }
  for (const auto& [key, value] : {std::pair{"reward.c_c", s.reward.c_c}, std::pair{"reward.c_s", s.reward.c_s},
                                   std::pair{"reward.c_b", s.reward.c_b}, std::pair{"reward.c_a", s.reward.c_a}}) {
    require_setting(value >= 0 && std::isfinite(value), key, "must be finite and >= 0 (0 = off)", value);
  }
  require_setting(s.reward.strain_onset >= 0 && s.reward.strain_onset < 1, "reward.strain_onset", "must be in [0, 1)",
                  s.reward.strain_onset);
  require_setting(s.conflicts.collision_speed > 0, "conflicts.collision_speed", "must be > 0", s.conflicts.collision_speed);
  require_setting(s.episode.t_max >= 1, "episode.t_max", "must be >= 1", s.episode.t_max);
  require_setting(s.episode.fixed_steps >= 1, "episode.fixed_steps", "must be >= 1", s.episode.fixed_steps);
  require_setting(s.episode.tau > 0, "episode.tau", "must be > 0", s.episode.tau);
}

void apply_overrides(nlohmann::json& settings, const std::vector<std::string>& overrides) {
  for (const std::string& item : overrides) {
    const auto eq = item.find('=');
    const auto dot = item.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot > eq) {
      throw Error("override '" + item + "' must look like section.key=value");
    }
    const std::string section = item.substr(0, dot);
    const std::string key = item.substr(dot + 1, eq - dot - 1);
    const std::string text = item.substr(eq + 1);
    if (!settings.contains(section) || !settings[section].contains(key)) {
      throw Error("unknown setting '" + section + "." + key + "' in override '" + item + "'");
    }
    nlohmann::json value = nlohmann::json::parse(text, nullptr, false);
    if (settings[section][key].is_string() || value.is_discarded() || !value.is_primitive()) value = text;
    settings[section][key] = value;
  }
}

EnvSettings load_env_settings(const std::string& path, const std::vector<std::string>& overrides,
                              const std::function<void(EnvSettings&)>& edit) {
  nlohmann::json j;
  to_json(j, EnvSettings{});
  if (!path.empty()) {
    const nlohmann::json file = read_json(path);
    try {
      EnvSettings from_file;
      from_json(file, from_file);
      to_json(j, from_file);
    } catch (const Error& e) {
      throw Error("'" + path + "': " + e.what());
    }
  }
  apply_overrides(j, overrides);
  EnvSettings s;
  from_json(j, s);
  if (edit) edit(s);
  validate(s);
  return s;
}

}  // namespace ffr
