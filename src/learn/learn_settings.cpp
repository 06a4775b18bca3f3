#include "learn/learn_settings.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "core/file_io.hpp"
#include "core/settings_json.hpp"

namespace ffr {
namespace {

struct LearnSettingsFields {
  template <class Settings, class Visit>
  void operator()(Settings& s, Visit&& visit) const {
    auto& l = s.learn;
    visit("learn", "algo", l.algo);
    visit("learn", "alpha", l.alpha);
    visit("learn", "base", l.base);
    visit("learn", "base_loaded_gain", l.base_loaded_gain);
    visit("learn", "base_speed_lead", l.base_speed_lead);
    visit("learn", "base_approach_gain", l.base_approach_gain);
    visit("learn", "base_closing_cap", l.base_closing_cap);
    visit("learn", "base_loaded_hold", l.base_loaded_hold);
    visit("learn", "base_loaded_hold_seated", l.base_loaded_hold_seated);
    visit("learn", "steps", l.steps);
    visit("learn", "worlds", l.worlds);
    visit("learn", "env_threads", l.env_threads);
    visit("learn", "torch_threads", l.torch_threads);
    visit("learn", "hidden", l.hidden);
    visit("learn", "layers", l.layers);
    visit("learn", "log_std_init", l.log_std_init);
    visit("learn", "link_log_std_init", l.link_log_std_init);
    visit("learn", "residual_log_std_init", l.residual_log_std_init);
    visit("learn", "residual_link_log_std_init", l.residual_link_log_std_init);
    visit("learn", "critic_warmup", l.critic_warmup);
    visit("learn", "log_std_decay_steps", l.log_std_decay_steps);
    visit("learn", "log_std_final", l.log_std_final);
    visit("learn", "init_from", l.init_from);
    visit("learn", "lr", l.lr);
    visit("learn", "adam_eps", l.adam_eps);
    visit("learn", "gamma", l.gamma);
    visit("learn", "gamma_global", l.gamma_global);
    visit("learn", "lambda", l.lambda);
    visit("learn", "clip", l.clip);
    visit("learn", "value_clip", l.value_clip);
    visit("learn", "value_coef", l.value_coef);
    visit("learn", "entropy_coef", l.entropy_coef);
    visit("learn", "max_grad_norm", l.max_grad_norm);
    visit("learn", "epochs", l.epochs);
    visit("learn", "minibatch", l.minibatch);
    visit("learn", "meta_lr", l.meta_lr);
    visit("learn", "meta_epochs", l.meta_epochs);
    visit("learn", "warm_start", l.warm_start);
    visit("learn", "warm_start_epochs", l.warm_start_epochs);
    visit("learn", "warm_start_lr", l.warm_start_lr);
    visit("learn", "warm_start_bc_coef", l.warm_start_bc_coef);
    visit("learn", "warm_start_bc_steps", l.warm_start_bc_steps);
    visit("learn", "meta_estimator", l.meta_estimator);
    visit("learn", "lcf_std_init", l.lcf_std_init);
    visit("learn", "checkpoint_every", l.checkpoint_every);
  }
};

void require(bool ok, const std::string& key, const std::string& rule, double value) {
  require_setting(ok, "learn." + key, rule, value);
}

}  // namespace

void validate(const LearnSettings& s) {
  require(s.critic_warmup >= 0, "critic_warmup", "must be >= 0", s.critic_warmup);
  require(s.log_std_decay_steps >= 0, "log_std_decay_steps", "must be >= 0", static_cast<double>(s.log_std_decay_steps));
  require(s.log_std_final >= -20 && s.log_std_final <= 2, "log_std_final", "must be in [-20, 2]", s.log_std_final);
  if (!s.warm_start.empty() && s.base != BaseController::none) {
    throw Error("setting 'learn.warm_start' clones absolute actions and cannot start a residual policy "
                "(learn.base = " + name_of(s.base) + "): use one or the other");
  }
  require(s.base_loaded_gain > 0 && s.base_loaded_gain <= 1, "base_loaded_gain", "must be in (0, 1]",
          s.base_loaded_gain);
  require(s.base_speed_lead >= 0 && s.base_speed_lead <= 1e3, "base_speed_lead", "must be in [0, 1000] m/s",
          s.base_speed_lead);
  require(s.base_approach_gain > 0 && s.base_approach_gain <= 1e3, "base_approach_gain", "must be in (0, 1000] 1/s",
          s.base_approach_gain);
  require(s.base_closing_cap >= 0 && s.base_closing_cap <= 1e3, "base_closing_cap", "must be in [0, 1000] m/s",
          s.base_closing_cap);
  require(s.base_loaded_hold >= 0 && s.base_loaded_hold <= 1, "base_loaded_hold", "must be in [0, 1]",
          s.base_loaded_hold);
  require(s.base_loaded_hold_seated >= 0 && s.base_loaded_hold_seated <= 1, "base_loaded_hold_seated",
          "must be in [0, 1]", s.base_loaded_hold_seated);
  for (const auto& [key, departs] : {std::pair{"base_loaded_gain", s.base_loaded_gain != 1.0},
                                     std::pair{"base_speed_lead", s.base_speed_lead != 0.0},
                                     std::pair{"base_approach_gain", s.base_approach_gain != deploy::kGreedyGain},
                                     std::pair{"base_closing_cap", s.base_closing_cap != 0.0},
                                     std::pair{"base_loaded_hold", s.base_loaded_hold != 0.0},
                                     std::pair{"base_loaded_hold_seated", s.base_loaded_hold_seated != 1.0}}) {
    if (departs && s.base != BaseController::greedy) {
      throw Error(std::string("setting 'learn.") + key + "' tunes the greedy base and needs learn.base = greedy (it is " +
                  name_of(s.base) + ")");
    }
  }
  require(s.alpha >= -1 && s.alpha <= 1, "alpha", "must be in [-1, 1]", s.alpha);
  require(s.steps >= 1, "steps", "must be >= 1", static_cast<double>(s.steps));
  require(s.worlds >= 1 && s.worlds <= 4096, "worlds", "must be in [1, 4096]", s.worlds);
  require(s.env_threads >= 1 && s.env_threads <= 256, "env_threads", "must be in [1, 256]", s.env_threads);
  require(s.torch_threads >= 1 && s.torch_threads <= 256, "torch_threads", "must be in [1, 256]", s.torch_threads);
  require(s.hidden >= 1 && s.hidden <= 4096, "hidden", "must be in [1, 4096]", s.hidden);
  require(s.layers >= 1 && s.layers <= 8, "layers", "must be in [1, 8]", s.layers);
  require(s.lr > 0, "lr", "must be > 0", s.lr);
  require(s.adam_eps > 0, "adam_eps", "must be > 0", s.adam_eps);
  require(s.gamma > 0 && s.gamma <= 1, "gamma", "must be in (0, 1]", s.gamma);
  require(s.gamma_global > 0 && s.gamma_global <= 1, "gamma_global", "must be in (0, 1]", s.gamma_global);
  require(s.lambda >= 0 && s.lambda <= 1, "lambda", "must be in [0, 1]", s.lambda);
  require(s.clip > 0 && s.clip < 1, "clip", "must be in (0, 1)", s.clip);
  require(s.value_clip > 0, "value_clip", "must be > 0", s.value_clip);
  require(s.value_coef >= 0, "value_coef", "must be >= 0", s.value_coef);
  require(s.entropy_coef >= 0, "entropy_coef", "must be >= 0", s.entropy_coef);
  require(s.max_grad_norm > 0, "max_grad_norm", "must be > 0", s.max_grad_norm);
  require(s.epochs >= 1, "epochs", "must be >= 1", s.epochs);
  require(s.minibatch >= 1, "minibatch", "must be >= 1", s.minibatch);
  require(s.meta_lr > 0, "meta_lr", "must be > 0", s.meta_lr);
  require(s.meta_epochs >= 0, "meta_epochs", "must be >= 0", s.meta_epochs);
  require(s.lcf_std_init > 0, "lcf_std_init", "must be > 0", s.lcf_std_init);
  require(s.checkpoint_every >= 1, "checkpoint_every", "must be >= 1", s.checkpoint_every);
  require(s.warm_start_epochs >= 1, "warm_start_epochs", "must be >= 1", s.warm_start_epochs);
  require(s.warm_start_lr > 0, "warm_start_lr", "must be > 0", s.warm_start_lr);
  require(s.warm_start_bc_coef >= 0, "warm_start_bc_coef", "must be >= 0", s.warm_start_bc_coef);
  require(s.warm_start_bc_steps >= 1, "warm_start_bc_steps", "must be >= 1",
          static_cast<double>(s.warm_start_bc_steps));
}

nlohmann::json run_settings_to_json(const RunSettings& s) {
  nlohmann::json j = s.env;
  j.update(settings_to_json(s, LearnSettingsFields{}));
  return j;
}

RunSettings run_settings_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw Error("settings must be a JSON object");
  RunSettings s;
  nlohmann::json env = j;
  env.erase("learn");
  from_json(env, s.env);
  nlohmann::json learn = nlohmann::json::object();
  if (j.contains("learn")) {
    learn["learn"] = j["learn"];
    // learn.horizon was a setting nothing read (an iteration runs every episode to its
    // end); the checkpoints and run folders written while it existed still name it.
    if (learn["learn"].is_object()) learn["learn"].erase("horizon");
  }
  settings_from_json(learn, s, LearnSettingsFields{});
  return s;
}

BaseTuning base_tuning(const LearnSettings& s) {
  return {s.base_loaded_gain, s.base_speed_lead, s.base_approach_gain, s.base_closing_cap, s.base_loaded_hold,
          s.base_loaded_hold_seated};
}

nlohmann::json with_settings_added_since(nlohmann::json j) {
  struct Added {
    const char* section;
    const char* key;
    double before;
  };
  static constexpr Added kAdded[] = {{"reward", "c_b", 0.0}, {"reward", "c_a", 0.0}};
  for (const Added& a : kAdded) {
    if (j.is_object() && j.contains(a.section) && j[a.section].is_object() && !j[a.section].contains(a.key)) {
      j[a.section][a.key] = a.before;
    }
  }
  return j;
}

RunSettings load_run_settings(const std::string& path, const std::vector<std::string>& overrides,
                              const std::function<void(RunSettings&)>& edit) {
  nlohmann::json j = run_settings_to_json(RunSettings{});
  if (!path.empty()) {
    try {
      j = run_settings_to_json(run_settings_from_json(read_json(path)));
    } catch (const Error& e) {
      throw Error(std::string(e.what()).starts_with("malformed JSON") ? e.what() : "'" + path + "': " + e.what());
    }
  }
  apply_overrides(j, overrides);
  RunSettings s = run_settings_from_json(j);
  if (edit) edit(s);
  validate(s.env);
  validate(s.learn);
  return s;
}

}  // namespace ffr
