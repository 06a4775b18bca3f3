#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "env/batch_env.hpp"
#include "env/task.hpp"
#include "learn/behaviour_cloning.hpp"
#include "learn/checkpoint.hpp"
#include "learn/collective.hpp"
#include "learn/learn_settings.hpp"
#include "learn/method.hpp"
#include "learn/ppo.hpp"

namespace ffr {

/// A training run (SPEC §8): each iteration resets every world to a fresh episode
/// (seeded by run seed, world, iteration), collects it to the end with one batched forward
/// pass per step, computes GAE per critic, and updates. Because an iteration starts from
/// nothing but the seed, a checkpoint at an iteration boundary resumes exactly.
///
/// With a `group` of several processes the run is data-parallel (docs/scaling.md): each
/// process steps its share of the learn.worlds worlds (the same episodes as one process
/// would), and the update combines what it computes over the batch, so every process holds
/// the same networks. The root alone writes the run folder. Every member function below is
/// then collective unless it says otherwise.
class Trainer {
 public:
  /// A new run writing into `dir`. Throws Error when learn.worlds or learn.minibatch does
  /// not divide among the group's processes.
  Trainer(const RunSettings& settings, std::uint64_t seed, std::string dir,
          const Collective& group = single_process());
  ~Trainer();
  /// Continues the run whose checkpoint is in `dir`; throws Error when it was trained on
  /// another number of processes than the group's.
  static std::unique_ptr<Trainer> resume(const std::string& dir, const Collective& group = single_process());

  /// Trains until the step budget is spent or `stop` turns true; checkpoints every
  /// learn.checkpoint_every iterations, at the end and on stop. A stop during an
  /// iteration's rollout drops that iteration (on every process, once any has seen it), so
  /// the checkpoint is that of the last iteration done. Returns true if finished.
  bool run(const std::atomic<bool>& stop, bool show_progress);

  /// Behaviour cloning of the actor before the first iteration (learn.warm_start); keeps
  /// the demonstrations for the decaying cloning term. Throws Error when their observation
  /// size is not the task's.
  CloningStats warm_start(Demonstrations demos);
  /// Starts the networks from the trained policy at `path` before the first iteration
  /// (learn.init_from; init_from_checkpoint says what is copied).
  InitializedParts init_from(const std::string& path);
  /// The demonstrations of the cloning term alone (a resumed run: the clone is in its
  /// checkpoint, the demonstrations are not).
  void set_demonstrations(Demonstrations demos);

  /// One iteration: collect, GAE, update. Returns its metrics row.
  nlohmann::json iterate();
  /// The same, unless `stop` turns true during the rollout on some process: then nothing
  /// of the iteration is kept, the generator included, and the result is empty.
  std::optional<nlohmann::json> iterate_unless(const std::atomic<bool>& stop);
  /// Writes `dir`/checkpoint.pt atomically.
  void save_checkpoint() const;

  std::int64_t agent_steps() const { return agent_steps_; }
  int iteration() const { return iteration_; }
  const std::vector<nlohmann::json>& history() const { return history_; }
  PpoLearner& learner() { return *learner_; }
  Method& method() { return *method_; }
  const RunSettings& settings() const { return settings_; }

 private:
  struct Buffers;
  // One rollout of every world to its end (collect), in the order it happens.
  // Returns the rollout length: the steps stored, until every world ended its episode;
  // -1 when `stop` turned true first.
  int collect(Buffers& buf, const std::atomic<bool>& stop);
  void begin_rollout(Buffers& buf);
  bool any_world_running() const;
  void store_state(Buffers& buf, int t) const;
  /// The actor's mean action at stored state t for `agents` (indices, in order), [agents, 3].
  torch::Tensor policy_mean(Buffers& buf, int t, std::span<long> agents) const;
  void sample_actions(Buffers& buf, int t);
  void step_worlds(Buffers& buf, int t);
  void write_critic_inputs(Buffers& buf, int last) const;
  /// The rollout's figures over every process; nullopt when some process was stopped.
  std::optional<nlohmann::json> summarise_rollout(const Buffers& buf, int steps, std::size_t samples) const;
  /// Rewrites metrics.csv atomically, serialising only the rows new since the last call.
  void write_metrics();

  RunSettings settings_;
  std::uint64_t seed_;
  std::string dir_;
  const Collective& group_;
  std::shared_ptr<const Task> task_;
  std::unique_ptr<Method> method_;
  std::unique_ptr<BatchEnv> env_;
  std::unique_ptr<PpoLearner> learner_;
  std::unique_ptr<Buffers> buffers_;
  ActionMap action_map_;  ///< the policy's output to the executed action (learn.base)
  Rng rng_;
  int iteration_ = 0;
  std::int64_t agent_steps_ = 0;
  double elapsed_ = 0;
  std::vector<nlohmann::json> history_;
  std::string metrics_csv_;         ///< metrics.csv's text for the first metrics_rows_ rows
  std::size_t metrics_rows_ = 0;
  Demonstrations demos_;
};

/// Throws Error naming the numbers when learn.worlds or learn.minibatch does not divide
/// among `processes` (a data-parallel run gives each the same share of both).
void check_divisible(const LearnSettings& settings, int processes);

/// Gives OpenBLAS `blas_threads` threads (found at run time, so nothing links against it;
/// training keeps it at one) and libtorch `torch_threads` intra-op threads.
/// docs/benchmarks.md measures why.
void configure_threads(int torch_threads, int blas_threads = 1);

/// Keeps memory the process frees in its heap for reuse rather than returning it to the
/// kernel (glibc; elsewhere nothing). An update frees and reallocates batch-sized tensors
/// every minibatch, and faulting their pages in again each time cost APPO a quarter of its
/// iteration on the machines of docs/benchmarks.md. Training calls it; the heap then stays
/// at its peak size.
void retain_freed_memory();

}  // namespace ffr
