#pragma once
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "env/base_controller.hpp"
#include "env/settings.hpp"

namespace ffr {

/// The learning method, learn.algo (SPEC §8).
enum class Algorithm { appo, ippo1, ippo2, mfppo, copo, fixed_alpha };
template <>
struct EnumNames<Algorithm> {
  static constexpr std::pair<std::string_view, Algorithm> names[] = {
      {"appo", Algorithm::appo},   {"ippo1", Algorithm::ippo1}, {"ippo2", Algorithm::ippo2},
      {"mfppo", Algorithm::mfppo}, {"copo", Algorithm::copo},   {"fixed-alpha", Algorithm::fixed_alpha}};
};

/// The estimator of the meta step, learn.meta_estimator (automatic: the method's own).
enum class MetaEstimator { automatic, copo, exact };
template <>
struct EnumNames<MetaEstimator> {
  static constexpr std::pair<std::string_view, MetaEstimator> names[] = {
      {"auto", MetaEstimator::automatic}, {"copo", MetaEstimator::copo}, {"exact", MetaEstimator::exact}};
};

/// Training settings (SPEC §8). Defaults follow ../docs/learning.md, which gives the
/// provenance of each (CoPO, MAPPO practice) and what was measured here.
struct LearnSettings {
  Algorithm algo = Algorithm::appo;
  /// What the policy's output is added to before it is sent (SPEC §8, residual control).
  /// With greedy the actor's output layer starts at zero, so an untrained policy acts
  /// exactly as the greedy controller. greedy is the controller study's recipe
  /// (docs/results.md); none trains from scratch, as the paper does.
  BaseController base = BaseController::greedy;
  /// With learn.base = greedy: the base's drive for a module that holds children, as a
  /// fraction of the greedy law's, in (0, 1]. 1 is the greedy law; below 1 a module pulls
  /// its subtree less hard against its own latch (docs/learning.md, round 9 of
  /// docs/results.md).
  double base_loaded_gain = 1.0;
  /// With learn.base = greedy: m/s by which the base's desired speed may lead the module's
  /// own speed, >= 0; 0 is the greedy law. Above 0 every module starts from rest with a
  /// softer pull (docs/learning.md, round 13 of docs/results.md).
  double base_speed_lead = 0.0;
  /// With learn.base = greedy: 1/s, the base's desired speed per metre of distance near the
  /// goal, in (0, 1000]; 2 is the greedy law. Above it a module slows down later and settles
  /// sooner (docs/learning.md, round 15 of docs/results.md).
  double base_approach_gain = deploy::kGreedyGain;
  /// With learn.base = greedy: m/s, in [0, 1000], at which the base may close on a module
  /// it is not linked to when they touch, rising by deploy::kClosingCapSlope per metre of gap;
  /// 0 is the greedy law. Above 0 a module slows down before it hits (docs/learning.md,
  /// round 21 of docs/results.md).
  double base_closing_cap = 0.0;
  /// With learn.base = greedy: the fraction, in [0, 1], of the difference between a loaded
  /// module's desired velocity and each linked neighbour's, along their line, that the base
  /// takes off, so it strains its latches less; 0 is the greedy law (docs/learning.md,
  /// round 36 of docs/results.md).
  double base_loaded_hold = 0.0;
  /// With learn.base = greedy: the share, in [0, 1], of learn.base_loaded_hold that a loaded
  /// module keeps while it sits on its target parent; 1 is the whole hold (docs/learning.md,
  /// round 37 of docs/results.md).
  double base_loaded_hold_seated = 1.0;
  double alpha = 0.0;         ///< the frozen alpha of fixed-alpha, in [-1, 1]
  std::int64_t steps = 2'000'000;  ///< budget in agent-steps
  int worlds = 16;            ///< environments stepped together
  int env_threads = 2;
  int torch_threads = 1;
  int hidden = 64;            ///< units per hidden layer
  int layers = 2;
  double log_std_init = -0.5;       ///< motor components
  /// Link component: small, so that an untrained policy mostly holds (|delta| <= 0.5)
  /// instead of latching and releasing at random every step.
  double link_log_std_init = -1.5;
  /// With learn.base = greedy, these replace the two above: the correction's noise starts
  /// small, and the link's smallest, since a link output beyond ±0.5 on top of the base's
  /// hold (0) latches or releases.
  double residual_log_std_init = -1.5;
  double residual_link_log_std_init = -2.5;
  /// A ceiling on the log-std that falls linearly from each component's initial log-std
  /// to log_std_final over this many agent-steps, then stays there (0: no schedule, the
  /// log-std is free). The policy may still lower its noise faster; it cannot keep more.
  std::int64_t log_std_decay_steps = 0;
  double log_std_final = -2.5;
  /// Iterations at the start of a run in which only the critics learn (the actor and the
  /// coordination parameters stay frozen): a critic warmed up on the base's returns before
  /// the actor moves.
  int critic_warmup = 0;
  /// A run folder or checkpoint whose trained networks start this run ("" for none): the
  /// actor always, the critics and value normalisers when the method's critics match, the
  /// coordination parameters when the method and the module count match. Any N or task
  /// with the same observation layout.
  std::string init_from;
  double lr = 3e-4;
  double adam_eps = 1e-5;
  double gamma = 0.99;
  double gamma_global = 0.99;
  double lambda = 0.95;
  double clip = 0.2;
  double value_clip = 0.2;    ///< PPO2 value clipping, in normalised units
  double value_coef = 0.5;
  double entropy_coef = 0.0;
  double max_grad_norm = 10.0;
  int epochs = 4;
  int minibatch = 2048;       ///< agent-steps per minibatch
  double meta_lr = 1e-4;
  int meta_epochs = 5;
  /// auto: the method's own (APPO exact, CoPO copo); copo: the factorised form; exact: the
  /// per-sample form of eq. (9). SPEC §8.1.
  MetaEstimator meta_estimator = MetaEstimator::automatic;
  double lcf_std_init = 0.1;  ///< CoPO's initial LCF standard deviation
  int checkpoint_every = 10;  ///< iterations
  /// Demonstrations (HDF5, docs/datasets.md) to clone before the first iteration; "" for none.
  std::string warm_start;
  int warm_start_epochs = 20;
  double warm_start_lr = 1e-3;
  /// Weight of a behaviour-cloning term added to the PPO loss, decaying linearly to 0 over
  /// warm_start_bc_steps agent-steps; 0: pretraining only.
  double warm_start_bc_coef = 0.0;
  std::int64_t warm_start_bc_steps = 1'000'000;
};

/// Everything a training run is configured by: the environment and the learner.
struct RunSettings {
  EnvSettings env;
  LearnSettings learn;
};

/// Throws Error naming the first setting out of range or unknown.
void validate(const LearnSettings& s);
/// The greedy base's tuning these settings name (learn.base_loaded_gain, base_speed_lead,
/// base_approach_gain, base_closing_cap, base_loaded_hold, base_loaded_hold_seated).
BaseTuning base_tuning(const LearnSettings& s);
/// {"world": ..., ..., "learn": {...}}: the environment's sections plus "learn".
nlohmann::json run_settings_to_json(const RunSettings& s);
RunSettings run_settings_from_json(const nlohmann::json& j);
/// A run's stored settings `j` with each setting added since it was stored given the value
/// that reproduces that run (reward.c_b and c_a: 0, the behaviour before they existed), not today's
/// default, so an old checkpoint still says how it was trained.
nlohmann::json with_settings_added_since(nlohmann::json j);
/// Defaults, then an optional file, then section.key=value overrides, then `edit` (a
/// command's own typed flags); validated.
RunSettings load_run_settings(const std::string& path, const std::vector<std::string>& overrides,
                              const std::function<void(RunSettings&)>& edit = {});

}  // namespace ffr
