#include "plan/trajectory_optimizer.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "plan/scheduler.hpp"

namespace ffr {
namespace {

/// Slack of the pair constraints at the scheduler's timing, in units of length.
constexpr double kStartSlack = 1e-3;
/// Added to every required separation: the constraints see a coarser time grid than the
/// acceptance check.
constexpr double kGridSafety = 0.005;

/// The separation constraint of one pair of modules on the fixed time grid.
struct PairTerm {
  int a = 0, b = 0;
  std::vector<double> required;  ///< frozen from the scheduler's timing, per sample
  double bound = 0;              ///< the aggregate may not exceed max(0, its value there)
};

class TimingProblem {
 public:
  TimingProblem(const Schedule& scheduled, const Task& task, const PlanSettings& settings)
      : base_(scheduled), task_(task), settings_(settings), legs_(static_cast<int>(scheduled.legs.size())) {
    precedences_ = precedences(scheduled, task, settings.schedule);
    const double horizon = scheduled.makespan();
    const int samples = static_cast<int>(std::ceil(horizon / settings.optimizer.sample_dt));
    for (int q = 0; q <= samples; ++q) times_.push_back(std::min(horizon, q * settings.optimizer.sample_dt));
    const double radius = task.start.radius;
    const double reach = 2 * radius + settings.schedule.pair_margin + 1.0;
    for (int a = 0; a < task.size(); ++a) {
      for (int b = a + 1; b < task.size(); ++b) {
        PairTerm term{a, b, {}, 0};
        double closest = 1e300;
        for (const double t : times_) {
          const Vec2 pa = scheduled.position(a, t), pb = scheduled.position(b, t);
          closest = std::min(closest, (pa - pb).norm());
          term.required.push_back(required_separation(scheduled, a, b, t, pa, pb, radius, settings.schedule) +
                                  kGridSafety);
        }
        if (closest > reach || scheduled.legs_of_module[a].empty() || scheduled.legs_of_module[b].empty()) continue;
        pairs_.push_back(std::move(term));
      }
    }
    const std::vector<double> x = warm_start();
    std::vector<double> values(constraint_count());
    constraints(x, values.data(), nullptr);
    // A strictly feasible start: MMA's dual subproblem degenerates on constraints that are
    // exactly active with a zero gradient (two modules standing at their closest).
    for (std::size_t p = 0; p < pairs_.size(); ++p) {
      pairs_[p].bound = std::max(0.0, values[first_pair() + p]) + kStartSlack;
    }
  }

  int variables() const { return 2 * legs_ + 1; }
  int constraint_count() const { return legs_ + static_cast<int>(precedences_.size() + pairs_.size()); }
  std::size_t first_pair() const { return static_cast<std::size_t>(legs_) + precedences_.size(); }

  std::vector<double> warm_start() const {
    std::vector<double> x(variables());
    for (int k = 0; k < legs_; ++k) x[k] = base_.legs[k].start, x[legs_ + k] = base_.legs[k].duration;
    x.back() = base_.makespan();
    return x;
  }

  void bounds(std::vector<double>& lower, std::vector<double>& upper) const {
    lower.assign(variables(), base_.shift_duration);
    upper.assign(variables(), base_.makespan());
    for (int k = 0; k < legs_; ++k) {
      lower[legs_ + k] = base_.legs[k].nominal_duration;
      upper[legs_ + k] = std::max(2 * base_.legs[k].nominal_duration, base_.legs[k].duration);
    }
  }

  Schedule schedule_at(const std::vector<double>& x) const {
    Schedule s = base_;
    for (int k = 0; k < legs_; ++k) s.legs[k].start = x[k], s.legs[k].duration = x[legs_ + k];
    s.index_modules(task_.size());
    return s;
  }

  /// All constraints c(x) <= 0 and, when grad is given, their m x n row-major Jacobian.
  void constraints(const std::vector<double>& x, double* c, double* grad) const {
    const int n = variables();
    if (grad != nullptr) std::fill(grad, grad + static_cast<std::size_t>(constraint_count()) * n, 0.0);
    for (int k = 0; k < legs_; ++k) {
      c[k] = x[k] + x[legs_ + k] - x.back();
      if (grad != nullptr) {
        double* row = grad + static_cast<std::size_t>(k) * n;
        row[k] = 1, row[legs_ + k] = 1, row[n - 1] = -1;
      }
    }
    for (std::size_t p = 0; p < precedences_.size(); ++p) {
      const Precedence& e = precedences_[p];
      const std::size_t r = static_cast<std::size_t>(legs_) + p;
      c[r] = x[e.before] + (e.before_end ? x[legs_ + e.before] : 0) + e.gap - x[e.after] -
             (e.after_end ? x[legs_ + e.after] : 0);
      if (grad != nullptr) {
        double* row = grad + r * n;
        row[e.before] += 1;
        if (e.before_end) row[legs_ + e.before] += 1;
        row[e.after] -= 1;
        if (e.after_end) row[legs_ + e.after] -= 1;
      }
    }
    const Schedule s = schedule_at(x);
    const double rho = settings_.optimizer.ks_sharpness;
    std::vector<double> g(times_.size());
    for (std::size_t p = 0; p < pairs_.size(); ++p) {
      const PairTerm& term = pairs_[p];
      double peak = -1e300;
      for (std::size_t q = 0; q < times_.size(); ++q) {
        const Vec2 d = s.position(term.a, times_[q]) - s.position(term.b, times_[q]);
        g[q] = term.required[q] - d.norm();
        peak = std::max(peak, g[q]);
      }
      double sum = 0;
      for (const double v : g) sum += std::exp(rho * (v - peak));
      const std::size_t r = first_pair() + p;
      c[r] = peak + std::log(sum) / rho - term.bound;
      if (grad == nullptr) continue;
      double* row = grad + r * n;
      for (std::size_t q = 0; q < times_.size(); ++q) {
        const double weight = std::exp(rho * (g[q] - peak)) / sum;
        if (weight < 1e-12) continue;
        const double t = times_[q];
        const Vec2 d = s.position(term.a, t) - s.position(term.b, t);
        const double distance = d.norm();
        if (distance < 1e-12) continue;
        const Vec2 unit = d / distance;
        // g = required - |pa - pb|; a leg's start shifts its position by -v dt, its
        // duration by -v (t - start) / duration.
        for (const auto& [module, sign] : {std::pair{term.a, 1.0}, std::pair{term.b, -1.0}}) {
          const int k = s.moving_leg(module, t);
          if (k < 0) continue;
          const Leg& leg = s.legs[k];
          const double along = unit.dot(leg_velocity(leg, t)) * sign;
          row[k] += weight * along;
          row[legs_ + k] += weight * along * (t - leg.start) / leg.duration;
        }
      }
    }
  }

 private:
  const Schedule& base_;
  const Task& task_;
  const PlanSettings& settings_;
  int legs_;
  std::vector<Precedence> precedences_;
  std::vector<double> times_;
  std::vector<PairTerm> pairs_;
};

struct Callbacks {
  const TimingProblem* problem;
  int evaluations = 0;
};

double makespan_objective(unsigned n, const double* x, double* grad, void* data) {
  ++static_cast<Callbacks*>(data)->evaluations;
  if (grad != nullptr) {
    std::fill(grad, grad + n, 0.0);
    grad[n - 1] = 1;
  }
  return x[n - 1];
}

void all_constraints(unsigned, double* c, unsigned n, const double* x, double* grad, void* data) {
  const auto* callbacks = static_cast<Callbacks*>(data);
  callbacks->problem->constraints(std::vector<double>(x, x + n), c, grad);
}

std::string result_name(nlopt::result r) { return nlopt_result_to_string(static_cast<nlopt_result>(r)); }

}  // namespace

Refinement accept_or_keep(const Schedule& scheduled, Schedule candidate, const std::string& status,
                          const Task& task, const ScheduleSettings& settings) {
  Refinement r;
  r.status = status;
  const auto finite = [](const Leg& leg) { return std::isfinite(leg.start) && std::isfinite(leg.duration); };
  std::string why;
  if (!std::all_of(candidate.legs.begin(), candidate.legs.end(), finite)) {
    why = "non-finite start or duration";
  } else if (const auto violation = find_violation(candidate, task, settings)) {
    why = *violation;
  } else if (candidate.makespan() >= scheduled.makespan() - 1e-6) {
    why = "no shorter makespan";
  }
  std::ostringstream reason;
  if (why.empty()) {
    reason << "accepted: makespan " << scheduled.makespan() << " -> " << candidate.makespan() << " s";
    r.schedule = std::move(candidate);
    r.accepted = true;
  } else {
    reason << "kept the scheduler's trajectories: " << why;
    r.schedule = scheduled;
  }
  r.reason = reason.str();
  return r;
}

Refinement refine_schedule(const Schedule& scheduled, const Task& task, const PlanSettings& settings) {
  if (scheduled.legs.empty()) return accept_or_keep(scheduled, scheduled, "NO_LEGS", task, settings.schedule);
  const TimingProblem problem(scheduled, task, settings);
  const auto n = static_cast<unsigned>(problem.variables());
  Callbacks callbacks{&problem};
  std::vector<double> lower, upper;
  problem.bounds(lower, upper);
  std::vector<double> x = problem.warm_start();
  double value = 0;
  std::string status;
  try {
    nlopt::opt opt(settings.optimizer.algorithm.c_str(), n);
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_min_objective(makespan_objective, &callbacks);
    opt.add_inequality_mconstraint(all_constraints, &callbacks,
                                   std::vector<double>(static_cast<std::size_t>(problem.constraint_count()), 1e-6));
    opt.set_xtol_rel(settings.optimizer.xtol_rel);
    opt.set_maxeval(settings.optimizer.maxeval);
    opt.set_maxtime(settings.optimizer.max_seconds);
    // MMA and CCSA tighten a conservative approximation in inner iterations until it is
    // conservative; bounded, a step on a kink of the separation constraints ends early.
    // Other algorithms ignore the parameter.
    opt.set_param("inner_maxeval", settings.optimizer.inner_maxeval);
    status = result_name(opt.optimize(x, value));
  } catch (const nlopt::roundoff_limited&) {
    status = "ROUNDOFF_LIMITED";  // x holds the last iterate: still worth checking
  } catch (const nlopt::forced_stop&) {
    status = "FORCED_STOP";
  } catch (const std::invalid_argument& e) {
    status = std::string("INVALID_ARGS (") + e.what() + ")";
    x = problem.warm_start();
  } catch (const std::runtime_error& e) {
    status = std::string("FAILURE (") + e.what() + ")";
  }
  Refinement r = accept_or_keep(scheduled, problem.schedule_at(x), status, task, settings.schedule);
  r.evaluations = callbacks.evaluations;
  return r;
}

}  // namespace ffr
