#pragma once
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/named_enum.hpp"

namespace ffr {

/// Physics and latching (SPEC §1). Lengths in module diameters, time in seconds.
struct WorldSettings {
  double radius = 0.5;
  double mass = 1.0;
  double linear_damping = 2.0;  ///< ground friction as linear damping, 1/s
  /// Motor force cap. With the damping above, F = c v_max / (1 - exp(-0.2 c)) brings a free
  /// module from rest to v_max in 0.2 s.
  double f_max = 6.07;
  double v_max = 1.0;  ///< speed cap, clamped after every substep
  double dt = 0.1;     ///< control step
  int substeps = 4;
  int velocity_iterations = 8;
  int position_iterations = 3;
  double c_tol = 0.05;           ///< touching: centre distance <= 2r + c_tol
  double module_friction = 0.0;  ///< Coulomb friction between module shells
  /// Restitution e of module-module contacts (SPEC §1, a consequence of conflicts): 0 is a
  /// dead stop, 1 a perfectly elastic bounce. Applied to contacts closing faster than
  /// 0.1 v_max, so slow pushes stay resting contacts. The default is the `bounce` preset's,
  /// which the dilemma study chose (docs/results.md); `paper` sets 0.
  double restitution = 0.5;
};

/// Optional faults (SPEC §1), off by default, and the impact consequence of conflicts.
struct FaultSettings {
  /// F_break (SPEC §1, impact): a latch breaks when its peak joint force over a control
  /// step exceeds this; 0 = never. A break in the step of a collision with the broken
  /// latch's component is charged to the module that hit (docs/formulas.md). The default
  /// is the `bounce` preset's, which the dilemma study chose (docs/results.md); `paper` sets 0.
  double latch_break_force = 15.0;
  int dead_motor_module = -1;      ///< module whose motor fails; -1 = none
  int dead_motor_step = 0;         ///< control step at which it fails
  double sensor_noise = 0.0;       ///< std. dev. of Gaussian noise on sensed positions
  double message_loss = 0.0;       ///< probability that a termination message is lost
};

/// Which task to run (SPEC §2).
struct TaskSettings {
  /// A named task (r2t, r2a, r2phi), "custom", or the family "random", whose every episode
  /// draws its own pair of shapes from the episode's seed (docs/shapes.md).
  std::string name = "r2t";
  /// custom: a built-in shape name or a shape file; random: the same, which fixes that side,
  /// or "" for a random shape drawn per episode.
  std::string start;
  std::string target;
  int modules = 12;
  /// Training batches whose worlds differ in N (ffr's extension): world k of B gets
  /// N_k = modules + round(k (modules_max - modules) / (B - 1)), evenly from modules to
  /// modules_max, for built-in and random shapes (shape files fix N). A value at or below
  /// `modules` (the default 0) is no range: every world has `modules`. One Env, as in
  /// ffr eval or rollout, plays `modules`.
  int modules_max = 0;
  /// random: the most holes a drawn shape has; each draw takes 0 to this many, uniformly,
  /// and no more than N / 6 (max_random_shape_holes).
  int holes = 1;
  double jitter = 0.02;       ///< start positions jittered uniformly by up to this much
  bool center_target = true;  ///< place the target centroid on the start centroid
};

/// Observation (SPEC §3).
struct ObservationSettings {
  double sensing_radius = 3.0;
  int neighbours = 8;
  /// ffr's extension, not in SPEC §3: two entries after the neighbour slots, the strain
  /// F / F_break of the module's own latch and the largest strain among the latches that
  /// hold onto it, each in [0, 1], read by a load sensor in the connector. They let a
  /// module see a break coming, which the conflict cost charges only after it happened.
  bool latch_strain = false;
};

/// Reward coefficients of equation (1).
struct RewardSettings {
  double c_p = 1.0;
  double c_q = 1.0;
  double c_t = 0.01;
  /// Conflict cost c_c (SPEC §1): R_i - c_c when module i caused a conflict in the step.
  /// 3 is the controller study's recipe with residual control (docs/results.md); the
  /// presets of data/configs/ name their own.
  double c_c = 3.0;
  /// Latch-strain cost c_s (ffr's shaping, not in SPEC): R_i - c_s * clip((F_i / F_break - s0)
  /// / (1 - s0), 0, 1) for a latched module i whose latch carried the peak force F_i in the
  /// step, F_break = faults.latch_break_force; it warns of a break before it happens. 0 = off;
  /// off as well when latches do not break (F_break = 0).
  double c_s = 0.0;
  /// s0: the strain F / F_break at which the latch-strain cost starts, in [0, 1).
  double strain_onset = 0.5;
  /// Latch-break cost c_b (ffr's shaping, not in SPEC): R_j - c_b when a latch onto module j
  /// (j is its parent) gave way under the modules' own pull in the step and split a
  /// component. SPEC §5 names the child the cause, charged c_c; the parent's side pulled
  /// too, and c_b gives it the same signal. A latch broken by a strike charges the striker
  /// only. 0 = off; 3 is the controller study's recipe (docs/results.md, round 7), and the
  /// presets of data/configs/ keep it off.
  double c_b = 3.0;
  /// Away cost c_a (ffr's shaping, not in SPEC): R_i - c_a in every step after which module i
  /// is not complete (SPEC §6: within tau of its goal, with its target links). c_t charges
  /// every module alike; c_a charges lateness to the module that is late. 0 = off; 0.05 is
  /// the controller study's recipe (docs/results.md, round 7), and the presets keep it off.
  double c_a = 0.05;
};

/// Conflict detection (SPEC §5).
struct ConflictSettings {
  double collision_speed = 0.5;  ///< closing-speed threshold as a fraction of v_max
};

/// How an episode ends before T_max (SPEC §7), episode.termination: by the distributed
/// protocol of env/termination.hpp, when every module is complete (a global oracle), or
/// after fixed_steps.
enum class TerminationMode { distributed, global, fixed };
template <>
struct EnumNames<TerminationMode> {
  static constexpr std::pair<std::string_view, TerminationMode> names[] = {
      {"distributed", TerminationMode::distributed}, {"global", TerminationMode::global}, {"fixed", TerminationMode::fixed}};
};

/// Episode length and termination (SPEC §6-7).
struct EpisodeSettings {
  int t_max = 300;
  TerminationMode termination = TerminationMode::distributed;
  int fixed_steps = 300;                    ///< episode length for "fixed"
  double tau = 0.25;                        ///< "at target" distance
};

/// Every environment setting. Each field is a config-file key (section.field) and can be
/// overridden from the command line.
struct EnvSettings {
  WorldSettings world;
  FaultSettings faults;
  TaskSettings task;
  ObservationSettings observation;
  RewardSettings reward;
  ConflictSettings conflicts;
  EpisodeSettings episode;
};

/// Throws Error naming the first out-of-range setting.
void validate(const EnvSettings& settings);

void to_json(nlohmann::json& j, const EnvSettings& s);
/// Strict: unknown keys and wrongly typed values are errors naming the key.
void from_json(const nlohmann::json& j, EnvSettings& s);

/// Applies "section.key=value" overrides to a JSON settings document. The value is parsed
/// as JSON when it can be (numbers, true/false), else taken as a string. Throws Error on
/// an unknown key or a malformed override.
void apply_overrides(nlohmann::json& settings, const std::vector<std::string>& overrides);

/// Settings from an optional JSON file (empty path: defaults), then overrides, then `edit`
/// (a command's own typed flags), then validation. Errors name the file or the key.
EnvSettings load_env_settings(const std::string& path, const std::vector<std::string>& overrides,
                              const std::function<void(EnvSettings&)>& edit = {});

}  // namespace ffr
