#pragma once
// The Schelling diagram (SPEC §10): a cooperating (alpha = +1) and a defecting (alpha = -1)
// fixed-alpha policy share one population; for k = 0..N-1 cooperators among the N-1 other
// modules, the focal module's payoff (its return, sum over t of R_i,t) when it cooperates
// and when it defects, pooled over the pairs of policies of several training seeds.
// docs/analysis.md.
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "analysis/experiment.hpp"
#include "env/controller.hpp"

namespace ffr {

struct SchellingOptions {
  RunSettings base;       ///< environment and learner of the two policies (algo, alpha set here)
  /// The run seeds of the policy pairs: each seed's cooperator and defector play every k
  /// among themselves, and the rows pool the seeds.
  std::vector<std::uint64_t> seeds{1};
  /// Folder holding fixed-alpha1-<task>-s<seed> and fixed-alpha-1-<task>-s<seed> for every
  /// seed (e.g. a sweep's runs/), used as they are; "" trains them into <out>/runs.
  std::string from;
  TestEpisodes test{50, 1000};  ///< episodes per k (each played once with the focal module cooperating, once defecting)
  PlannerReference planner;
  std::string out = "runs/schelling";
  std::string invocation;  ///< recorded in the manifest
};

/// A payoff pooled over the policy seeds.
struct PooledPayoff {
  MeanSem episodes;  ///< over every episode of every seed
  double seed_sem = std::numeric_limits<double>::quiet_NaN();  ///< of the seeds' own means; NaN for one seed
  int seeds = 0;                                               ///< policy seeds pooled
};

struct SchellingRow {
  int cooperators = 0;             ///< k, among the other N-1 modules
  PooledPayoff cooperate, defect;  ///< the focal module's return when it cooperates / defects
  /// defect - cooperate, paired by episode (both plays share the start and the others'
  /// roles): what the focal module gains by defecting. A social dilemma has it above 0.
  PooledPayoff defect_gain;
};

struct SchellingResult : AnalysisOutcome {
  std::vector<SchellingRow> rows;  ///< k = 0..N-1
  std::optional<MeanSem> planner;  ///< the mean return of a module under the planner
};

/// The roles of one episode.
struct RoleDraw {
  int focal = 0;
  std::vector<bool> cooperates;  ///< per module
};

/// A uniformly random focal module, and among the others a uniformly random k of them
/// cooperating; the focal module cooperates when `focal_cooperates`. A pure function of the
/// seed, so the two focal roles of one episode seed differ in the focal module's role only.
RoleDraw draw_roles(int modules, int cooperators, bool focal_cooperates, std::uint64_t seed);

/// Two policies in one population: a module that cooperates observes alpha_i = +1 and acts
/// with the cooperator's policy, the others observe -1 and act with the defector's.
class MixedPopulationController final : public Controller {
 public:
  MixedPopulationController(std::unique_ptr<Controller> cooperator, std::unique_ptr<Controller> defector);

  /// The roles of the episodes that follow, one flag per module.
  void set_roles(std::vector<bool> cooperates);
  /// Starts both policies' episodes, then overwrites every module's coordination input with its role's alpha.
  void begin_episode(Env& env, std::uint64_t seed) override;
  void act(const Env& env, std::span<float> actions) override;

 private:
  std::unique_ptr<Controller> cooperator_, defector_;
  std::vector<bool> cooperates_;
  std::vector<float> coordination_, defector_actions_;
};

/// Trains (or reuses, or resumes, or takes from options.from) each seed's two policies, plays
/// every k (each seed's and k's episodes kept in <out>/cells/s<seed>/, so an interrupted
/// diagram continues where it stopped), then writes <out>/schelling.csv,
/// schelling.{gp,png,svg} and manifest.json.
SchellingResult run_schelling(const SchellingOptions& options, const std::atomic<bool>& stop, bool show_progress);

/// k,cooperate_mean,cooperate_sem,defect_mean,defect_sem,defect_gain_mean,defect_gain_sem,
/// cooperate_seed_sem,defect_seed_sem,defect_gain_seed_sem,episodes,seeds (the seed SEMs
/// empty for one seed; episodes per point and role, over all seeds).
std::string schelling_csv(const std::vector<SchellingRow>& rows);

}  // namespace ffr
