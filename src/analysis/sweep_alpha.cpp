#include "analysis/sweep_alpha.hpp"

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "analysis/csv_fields.hpp"
#include "core/error.hpp"

namespace ffr {
namespace {

namespace fs = std::filesystem;

void check_alphas(const std::vector<double>& alphas) {
  if (alphas.empty()) throw Error("the alpha sweep needs at least one alpha");
  std::set<std::string> names;
  for (const double alpha : alphas) {
    if (!(alpha >= -1 && alpha <= 1)) throw Error("alpha " + std::to_string(alpha) + " is outside [-1, 1]");
    const std::string name = fixed_alpha_method(alpha);
    if (!names.insert(name).second) throw Error("two alphas of the sweep have the same run name, " + name);
  }
}

/// A reference's MC and CR as two horizontal lines in the colours of the MC and CR curves.
void add_references(PlotSpec& plot, const std::string& label, const MetricsSummary& s, int dash) {
  plot.references.push_back({label + " MC", s.congruence.mean, 0, dash});
  plot.references.push_back({label + " CR", s.conflict_rate.mean, 1, dash});
}

std::string reference_label(const SweepReference& r) {
  return r.policy == "appo" ? "APPO (learned α)" : r.policy;
}

PlotSpec sweep_plot(const SweepOptions& o, const SweepResult& r, int modules) {
  PlotSpec plot;
  plot.title = "α sweep on " + o.base.env.task.name + " (N = " + std::to_string(modules) + ", " +
               count_of(o.seeds.size(), "seed") + " × " + count_of(static_cast<std::size_t>(o.test.episodes), "test episode") +
               ")";
  plot.y_from_zero = true;
  plot.x_label = "α, fixed for all modules (dimensionless; −1 defect … +1 cooperate)";
  plot.y_label = "MC: shape congruence (%) · CR: conflict rate (% of modules)";
  PlotSeries mc{"MC", SeriesStyle::band, {}, {}, {}, {}, 0}, cr{"CR", SeriesStyle::band, {}, {}, {}, {}, 1};
  for (const SweepPoint& p : r.points) {
    for (PlotSeries* s : {&mc, &cr}) s->x.push_back(p.alpha);
    mc.y.push_back(p.summary.congruence.mean);
    mc.y_err.push_back(p.summary.congruence.sem);
    cr.y.push_back(p.summary.conflict_rate.mean);
    cr.y_err.push_back(p.summary.conflict_rate.sem);
  }
  plot.series = {mc, cr};
  int dash = 2;
  for (const SweepReference& ref : r.references) add_references(plot, reference_label(ref), ref.summary, dash++);
  return plot;
}

nlohmann::json reference_json(const SweepReference& r) {
  nlohmann::json j = {{"policy", r.policy}, {"summary", summary_to_json(r.summary)}};
  if (r.alpha) j["alpha"] = *r.alpha;
  if (r.abs_alpha) j["abs_alpha"] = *r.abs_alpha;
  return j;
}

}  // namespace

SweepResult run_sweep_alpha(const SweepOptions& o, const std::atomic<bool>& stop, bool show_progress) {
  check_alphas(o.alphas);
  if (o.seeds.empty()) throw Error("the alpha sweep needs at least one seed");
  Experiment ex(o.out, "sweep-alpha", o.invocation, stop, show_progress);
  const std::string runs = (fs::path(o.out) / "runs").string();
  SweepResult result;
  nlohmann::json points = nlohmann::json::array();
  const std::size_t grid = o.alphas.size() * o.seeds.size();
  const std::size_t total = grid + (o.learned ? o.seeds.size() : 0);
  // Run k: the grid alpha-major, then learned APPO seed by seed.
  const auto run_at = [&](std::size_t k) {
    if (k >= grid) return method_run(o.base, Algorithm::appo, runs, o.seeds[k - grid]);
    return fixed_alpha_run(o.base, o.alphas[k / o.seeds.size()], runs, o.seeds[k % o.seeds.size()]);
  };
  // Trains (or reuses, or resumes) run k and evaluates it; nullopt when stopped.
  const auto train_and_test = [&](std::size_t k) -> std::optional<std::vector<EpisodeMetrics>> {
    const RunRequest run = run_at(k);
    ex.note("sweep-alpha: run " + std::to_string(k + 1) + "/" + std::to_string(total) + " " + run.dir);
    if (ex.stopped() || !ex.ensure_trained(run)) return std::nullopt;
    return ex.evaluate_policy(run.dir, o.base.env, o.test, run.dir + "/evaluation.json");
  };
  if (!ex.share(total, [&](std::size_t k) { return train_and_test(k).has_value(); })) {
    return ended_early<SweepResult>(ex);
  }
  // Runs [first, first + seeds) pooled; false when stopped.
  const auto pooled = [&](std::size_t first, MetricsSummary& summary, std::vector<std::string>& dirs) {
    std::vector<std::vector<EpisodeMetrics>> per_seed;
    for (std::size_t k = first; k < first + o.seeds.size(); ++k) {
      auto m = train_and_test(k);
      if (!m) return false;
      per_seed.push_back(std::move(*m));
      dirs.push_back(run_at(k).dir);
    }
    summary = summarize_seeds(per_seed);
    return true;
  };
  // Every run in grid order; false when stopped.
  const auto collect = [&] {
    for (std::size_t a = 0; a < o.alphas.size(); ++a) {
      SweepPoint point{o.alphas[a], {}};
      std::vector<std::string> dirs;
      if (!pooled(a * o.seeds.size(), point.summary, dirs)) return false;
      result.points.push_back(point);
      points.push_back({{"alpha", point.alpha}, {"runs", dirs}, {"summary", summary_to_json(point.summary)}});
    }
    if (!o.learned) return true;
    SweepReference appo{"appo", {}, 0.0, 0.0};
    std::vector<std::string> dirs;
    if (!pooled(grid, appo.summary, dirs)) return false;
    for (const std::string& dir : dirs) {
      const nlohmann::json last = final_metrics_row(dir);
      *appo.alpha += last.value("alpha_mean", 0.0) / static_cast<double>(dirs.size());
      *appo.abs_alpha += last.value("alpha_abs_mean", 0.0) / static_cast<double>(dirs.size());
    }
    result.references.push_back(appo);
    return true;
  };
  const bool collected = collect();
  result.work = ex.counts();
  if (!collected) return result;
  if (o.greedy) result.references.push_back({"greedy", ex.evaluate_controller("greedy", o.base.env, o.test), {}, {}});
  if (o.planner.enabled) {
    result.references.push_back({"planner " + o.planner.settings.planner.name,
                                 ex.evaluate_planner(o.planner, o.base.env, o.test.seed).summary, {}, {}});
  }
  const int modules = make_task(o.base.env.task, o.base.env.world.radius).size();
  nlohmann::json references = nlohmann::json::array();
  for (const SweepReference& r : result.references) references.push_back(reference_json(r));
  const nlohmann::json details = {
      {"settings", run_settings_to_json(o.base)},
      {"alphas", o.alphas},
      {"seeds", o.seeds},
      {"test", {{"episodes", o.test.episodes}, {"seed", o.test.seed}, {"deterministic", true}}},
      {"points", points},
      {"references", references},
      {"planner", o.planner.enabled ? nlohmann::json{{"settings", o.planner.settings}, {"episodes", o.planner.episodes}}
                                    : nlohmann::json()}};
  ex.finish(result, "sweep", sweep_csv(result), sweep_plot(o, result, modules), details);
  return result;
}

std::string sweep_csv(const SweepResult& result) {
  std::ostringstream out;
  out << "policy,alpha,abs_alpha,seeds,episodes,MC,MC_sem,AT,AT_sem,CR,CR_sem," << kSeedSemColumns << '\n';
  const auto row = [&](const std::string& policy, const std::string& alpha, const std::string& abs_alpha,
                       const MetricsSummary& s) {
    out << policy << ',' << alpha << ',' << abs_alpha << ',' << s.seeds << ',' << s.episodes << ','
        << csv_pair(s.congruence) << ',' << csv_pair(s.average_time) << ',' << csv_pair(s.conflict_rate) << ','
        << csv_seed_sems(s) << '\n';
  };
  const auto number = [](const std::optional<double>& x) {
    if (!x) return std::string();
    std::ostringstream text;
    text << *x;
    return text.str();
  };
  for (const SweepPoint& p : result.points) row("fixed-alpha", number(p.alpha), number(std::abs(p.alpha)), p.summary);
  for (const SweepReference& r : result.references) row(r.policy, number(r.alpha), number(r.abs_alpha), r.summary);
  return out.str();
}

}  // namespace ffr
