#include "env/metrics.hpp"

#include <cmath>
#include <limits>

#include "env/assignment.hpp"

namespace ffr {

Congruence congruence(std::span<const Vec2> positions, const LinkGraph& links, const Task& task,
                      double tau) {
  const int n = task.size();
  const std::vector<Vec2> final_positions(positions.begin(), positions.end());
  const std::vector<int> slot_of = solve_assignment(squared_distance_costs(final_positions, task.target.positions));
  std::vector<int> module_of(n);
  int placed = 0;
  for (int i = 0; i < n; ++i) {
    module_of[slot_of[i]] = i;
    if ((positions[i] - task.target.positions[slot_of[i]]).norm() <= tau) ++placed;
  }
  LinkGraph matched_target(n);
  for (int s = 0; s < n; ++s) {
    const int p = task.target.parents[s];
    if (p >= 0) matched_target.link(module_of[s], module_of[p]);
  }
  Congruence c;
  c.geometric = n == 0 ? 1.0 : static_cast<double>(placed) / n;
  c.topological = jaccard(links, matched_target);
  c.score = 100.0 * (c.geometric + c.topological) / 2.0;
  return c;
}

ModuleMask complete_modules(std::span<const Vec2> positions, const LinkGraph& links, const Task& task,
                            double tau) {
  ModuleMask complete = 0;
  for (int i = 0; i < task.size(); ++i) {
    const bool placed = (positions[i] - task.goal[i]).norm() <= tau;
    if (placed && links.neighbours(i) == task.target_links.neighbours(i)) complete |= module_bit(i);
  }
  return complete;
}

void CompletionTracker::reset(int modules) { since_.assign(modules, -1); }

void CompletionTracker::update(int step, ModuleMask complete_now) {
  for (int i = 0; i < static_cast<int>(since_.size()); ++i) {
    if (!(complete_now & module_bit(i))) since_[i] = -1;
    else if (since_[i] < 0) since_[i] = step;
  }
}

int CompletionTracker::completed() const {
  int count = 0;
  for (int t : since_) count += t >= 0;
  return count;
}

double CompletionTracker::average_time(double dt) const {
  double total = 0;
  int count = 0;
  for (int t : since_) {
    if (t < 0) continue;
    total += t * dt;
    ++count;
  }
  return count == 0 ? 0.0 : total / count;
}

MeanSem mean_sem(std::span<const double> values) {
  MeanSem r;
  r.n = static_cast<int>(values.size());
  if (r.n == 0) return r;
  for (double v : values) r.mean += v;
  r.mean /= r.n;
  if (r.n < 2) return r;
  double squares = 0;
  for (double v : values) squares += (v - r.mean) * (v - r.mean);
  r.sem = std::sqrt(squares / (r.n - 1)) / std::sqrt(static_cast<double>(r.n));
  return r;
}

double seed_sem(std::span<const double> seed_means) {
  return seed_means.size() < 2 ? std::numeric_limits<double>::quiet_NaN() : mean_sem(seed_means).sem;
}

}  // namespace ffr
