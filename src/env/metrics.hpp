#pragma once
#include <span>
#include <vector>

#include "env/graph.hpp"
#include "env/task.hpp"

namespace ffr {

/// Shape congruence of SPEC §6 under the assignment-free matching of final positions to
/// target slots.
struct Congruence {
  double geometric = 0;    ///< g: fraction of slots whose matched module is within tau
  double topological = 0;  ///< h: Jaccard index of final and matched target links
  double score = 0;        ///< 100 (g + h) / 2
};
Congruence congruence(std::span<const Vec2> positions, const LinkGraph& links, const Task& task,
                      double tau);

/// Per-episode figures reported by every command (SPEC §6).
struct EpisodeMetrics {
  double congruence = 0;   ///< 100 (g + h) / 2
  double geometric = 0;
  double topological = 0;
  double average_time = 0;  ///< AT, seconds
  double conflict_rate = 0; ///< CR, percent of modules that caused a conflict
  int completed = 0;        ///< modules that completed (SPEC §6)
  int conflicts = 0;        ///< conflict events
  int steps = 0;
  bool terminated = false;  ///< ended by the termination criterion, not by T_max
};

/// Tracks each module's completion time t_i (SPEC §6): the first step after which it stays
/// within tau of its goal with exactly its target links.
class CompletionTracker {
 public:
  void reset(int modules);
  /// Records the state after control step `step` (0 = the start).
  void update(int step, ModuleMask complete_now);
  int completed() const;
  /// AT: mean t_i * dt over the modules complete now; 0 when none are.
  double average_time(double dt) const;

 private:
  std::vector<int> since_;
};

/// Modules within tau of their goal whose links equal their target links.
ModuleMask complete_modules(std::span<const Vec2> positions, const LinkGraph& links,
                            const Task& task, double tau);

/// Mean and standard error of the mean of a sample (SEM = s / sqrt(n); 0 for n < 2).
struct MeanSem {
  double mean = 0;
  double sem = 0;
  int n = 0;
};
MeanSem mean_sem(std::span<const double> values);
/// The SEM of several training seeds' own means (one value per seed), NaN for fewer than two
/// seeds: how far a mean pooled over those seeds would move with other seeds.
double seed_sem(std::span<const double> seed_means);

}  // namespace ffr
