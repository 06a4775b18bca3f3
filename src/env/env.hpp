#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "env/conflicts.hpp"
#include "env/metrics.hpp"
#include "env/record.hpp"
#include "env/rng.hpp"
#include "env/settings.hpp"
#include "env/task.hpp"
#include "env/termination.hpp"
#include "env/world.hpp"

namespace ffr {

/// Where an environment writes each step's results: slices of caller-owned buffers, so
/// that a batch of environments fills contiguous arrays without copying.
struct EnvOutput {
  std::span<float> observations;        ///< N x observation_size
  std::span<float> rewards;             ///< N: R_i (1)
  std::span<float> mean_field_rewards;  ///< N: R^MF_i (5)
};

/// One self-reconfiguration episode at a time (SPEC §1-7): actions in; observations,
/// rewards, conflicts, metrics and termination out. Nothing is allocated per step (a task
/// family draws its shapes per episode, at reset).
class Env {
 public:
  static constexpr int kActionSize = 3;  ///< sigma1, sigma2, delta_link

  Env(std::shared_ptr<const Task> task, const EnvSettings& settings);
  ~Env();
  Env(Env&&) noexcept;

  /// Points the outputs at caller-owned buffers (by default the Env owns them).
  void attach(const EnvOutput& output);

  /// Starts an episode: rebuilds the world from the jittered start, so an episode
  /// depends only on its seed.
  void reset(std::uint64_t seed);
  /// One control step; `actions` is N x 3, clipped to [-1, 1] here. Ignored once done().
  /// Throws Error, with the episode left as it was, unless check_actions accepts them.
  void step(std::span<const float> actions);
  /// Throws Error naming the module and component unless `actions` holds N x 3 finite
  /// numbers: what step() requires, for callers that must check before stepping anything.
  void check_actions(std::span<const float> actions) const;

  /// Optional: record every frame and event into `record` (nullptr stops recording).
  void record_into(EpisodeRecord* record);
  /// The per-module coordination input observed at obs::kCoordination (alpha, psi, ...).
  void set_coordination(std::span<const float> values);

  int size() const { return task_->size(); }
  int observation_size() const { return observation_size_; }
  /// The episode's task: `task` as constructed, or for a task family (task.name = random)
  /// the one that reset drew from its seed.
  const Task& task() const { return *task_; }
  const EnvSettings& settings() const { return settings_; }
  int step_count() const { return step_; }
  bool done() const { return done_; }
  /// True when the episode ended at T_max rather than by its termination criterion.
  bool truncated() const { return done_ && !terminated_; }

  std::span<const float> observations() const { return out_.observations; }
  std::span<const float> rewards() const { return out_.rewards; }
  std::span<const float> mean_field_rewards() const { return out_.mean_field_rewards; }
  double global_reward() const { return global_reward_; }

  std::span<const Vec2> positions() const { return positions_; }
  /// N_i of SPEC §4 (modules within the sensing radius, true positions) after the last step.
  std::span<const ModuleMask> neighbours() const { return neighbours_; }
  std::span<const Vec2> velocities() const { return velocities_; }
  std::span<const int> parents() const { return world_->parents(); }
  const LinkGraph& links() const { return world_->links(); }
  bool touching(int i, int j) const { return world_->touching(i, j); }
  /// Modules that stopped under the distributed protocol (zero action, latch held).
  ModuleMask terminated_modules() const { return termination_.terminated(); }
  /// Modules that caused at least one conflict this episode.
  ModuleMask conflict_causes() const { return causes_; }
  const std::vector<ConflictEvent>& events() const { return events_; }
  /// Figures of the episode so far (final once done()).
  EpisodeMetrics metrics() const;

  World& world() { return *world_; }

 private:
  void apply_link_action(int i, float command);
  void log_conflict(ConflictKind kind, int cause, int other);
  /// Who caused the break of `broken`'s latch, judged on the links of the step's collisions.
  int impact_cause(const LinkGraph& struck, int broken) const;
  void sense();
  void record_frame();
  ModuleMask local_ok() const;

  std::shared_ptr<const Task> task_;
  EnvSettings settings_;
  TerminationMode termination_mode_;
  int observation_size_;
  std::unique_ptr<World> world_;
  Rng rng_;
  int step_ = 0;
  bool done_ = false;
  bool terminated_ = false;
  double global_reward_ = 0;
  ModuleMask causes_ = 0;
  ModuleMask step_causes_ = 0;  ///< modules that caused a conflict in the current step
  ModuleMask step_break_holders_ = 0;  ///< parents of latches pulled apart into a disintegration this step
  LinkGraph initial_links_;
  DistributedTermination termination_;
  CompletionTracker completion_;
  EpisodeRecord* record_ = nullptr;

  std::vector<float> owned_;  ///< backing store when not attached
  EnvOutput out_;
  std::vector<Vec2> positions_, previous_positions_, velocities_, sensed_;
  std::vector<ModuleMask> neighbours_;
  std::vector<double> latch_strain_;  ///< F / F_break of each module's latch in the step
  std::vector<float> coordination_;
  std::vector<ConflictEvent> events_;
  std::vector<ConflictEvent> step_collisions_;
};

}  // namespace ffr
