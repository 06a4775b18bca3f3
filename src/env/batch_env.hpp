#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "env/env.hpp"
#include "core/thread_pool.hpp"

namespace ffr {

/// B environments stepped together, for learners: observations, actions and rewards of
/// all modules of all worlds live in contiguous row-major buffers (world-major, then
/// module), so one forward pass serves everything. Worlds are sharded over a fixed pool
/// of threads; each world's episodes are seeded by (run seed, world, episode), so results
/// are bit-identical whatever the thread count. A world whose episode ends is reset at
/// once: done(b) says so for one step and final_metrics(b) keeps the finished figures.
///
/// With task.modules_max, worlds differ in N (world_modules): every world has a block of
/// modules() = the largest N slots, its own modules first; the slots beyond its N are
/// padding that never acts (active 0) and reads zeros.
class BatchEnv {
 public:
  /// `first_world`: the run-wide index of world 0 here, for a process that steps worlds
  /// first_world, first_world + 1, ... of `total_worlds` (data-parallel training; 0 = just
  /// these); episode seeds and each world's N follow the run-wide index. `task` serves the
  /// worlds with its N; the others make their own from the settings. Throws Error when
  /// the settings ask for a range of N that the task's shape files fix.
  BatchEnv(std::shared_ptr<const Task> task, const EnvSettings& settings, int worlds,
           int threads, std::uint64_t seed, int first_world = 0, int total_worlds = 0);

  int worlds() const { return static_cast<int>(envs_.size()); }
  /// Slots per world: the largest N of the batch.
  int modules() const { return modules_; }
  int observation_size() const { return observation_size_; }
  int agents() const { return worlds() * modules_; }

  /// Resets every world b to episode `round`, seeded episode_seed(seed, first_world + b, round).
  void reset(std::uint64_t round = 0);
  /// With auto-reset off, a finished world keeps its final state (Env::step ignores it)
  /// until the next reset(); learners that collect whole episodes per round use this.
  void set_auto_reset(bool on) { auto_reset_ = on; }
  /// `actions`: agents() x 3.
  void step(std::span<const float> actions);

  std::span<const float> observations() const { return observations_; }
  std::span<const float> rewards() const { return rewards_; }
  std::span<const float> mean_field_rewards() const { return mean_field_rewards_; }
  std::span<const float> global_rewards() const { return global_rewards_; }
  std::span<const std::uint8_t> dones() const { return dones_; }
  std::span<const std::uint8_t> truncations() const { return truncations_; }
  /// agents(): 1 when the module acts in the next step, 0 when the distributed protocol has
  /// stopped it or its world waits for reset() (auto-reset off). A module's return ends at
  /// a step exactly when dones()[world] is set or it is no longer active.
  std::span<const std::uint8_t> active() const { return active_; }
  const EpisodeMetrics& final_metrics(int world) const { return final_metrics_[world]; }
  /// Episodes finished so far, over all worlds.
  std::int64_t episodes_finished() const { return episodes_finished_; }

  Env& env(int world) { return envs_[world]; }
  const Env& env(int world) const { return envs_[world]; }

 private:
  void step_world(int b, std::span<const float> actions);
  /// Auto-reset: world b starts its next episode, keeping the finished one's last rewards.
  void restart_world(int b);
  void set_active(int b);
  /// World b's own actions: the first N_b rows of its block of `actions`.
  std::span<const float> world_actions(int b, std::span<const float> actions) const;

  int modules_ = 0;
  int observation_size_;
  std::uint64_t seed_;
  int first_world_;
  std::vector<Env> envs_;
  std::vector<std::uint64_t> episode_index_;
  std::vector<float> observations_, rewards_, mean_field_rewards_, global_rewards_;
  std::vector<std::uint8_t> dones_, truncations_, active_;
  std::vector<EpisodeMetrics> final_metrics_;
  std::int64_t episodes_finished_ = 0;
  bool auto_reset_ = true;
  ThreadPool pool_;
};

}  // namespace ffr
