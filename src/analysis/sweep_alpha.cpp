#include "analysis/sweep_alpha.hpp"

#include <filesystem>
#include <set>
#include <sstream>

#include "env/error.hpp"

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
  if (r.appo) add_references(plot, "APPO (learned α)", *r.appo, 2);
  if (r.planner) add_references(plot, "planner " + o.planner.settings.planner.name, *r.planner, 3);
  return plot;
}

}  // namespace

SweepResult run_sweep_alpha(const SweepOptions& o, const std::atomic<bool>& stop, bool show_progress) {
  check_alphas(o.alphas);
  if (o.seeds.empty()) throw Error("the alpha sweep needs at least one seed");
  Experiment ex(o.out, o.invocation, stop, show_progress);
  const std::string runs = (fs::path(o.out) / "runs").string();
  SweepResult result;
  nlohmann::json points = nlohmann::json::array();
  const std::size_t total = o.alphas.size() * o.seeds.size();
  // Run k of the grid, alpha-major.
  const auto run_at = [&](std::size_t k) {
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
  // Every run in grid order; false when stopped.
  const auto collect = [&] {
    for (std::size_t a = 0; a < o.alphas.size(); ++a) {
      std::vector<EpisodeMetrics> episodes;
      std::vector<std::string> dirs;
      for (std::size_t s = 0; s < o.seeds.size(); ++s) {
        const std::size_t k = a * o.seeds.size() + s;
        const auto m = train_and_test(k);
        if (!m) return false;
        episodes.insert(episodes.end(), m->begin(), m->end());
        dirs.push_back(run_at(k).dir);
      }
      result.points.push_back({o.alphas[a], summarize(episodes, static_cast<int>(o.seeds.size()))});
      points.push_back({{"alpha", o.alphas[a]}, {"runs", dirs}, {"summary", summary_to_json(result.points.back().summary)}});
    }
    return true;
  };
  const bool collected = collect();
  result.work = ex.counts();
  if (!collected) return result;
  if (!o.appo.empty()) {
    ex.use_policy(o.appo);
    result.appo = ex.evaluate_policies({o.appo}, o.base.env, o.test, "reference");
  }
  if (o.planner.enabled) result.planner = ex.evaluate_planner(o.planner, o.base.env, o.test.seed);
  const int modules = make_task(o.base.env.task, o.base.env.world.radius).size();
  const nlohmann::json details = {
      {"analysis", "sweep-alpha"},
      {"settings", run_settings_to_json(o.base)},
      {"alphas", o.alphas},
      {"seeds", o.seeds},
      {"test", {{"episodes", o.test.episodes}, {"seed", o.test.seed}, {"deterministic", true}}},
      {"points", points},
      {"appo", result.appo ? nlohmann::json{{"run", o.appo}, {"summary", summary_to_json(*result.appo)}} : nlohmann::json()},
      {"planner", result.planner ? nlohmann::json{{"settings", o.planner.settings},
                                                  {"episodes", o.planner.episodes},
                                                  {"summary", summary_to_json(*result.planner)}}
                                 : nlohmann::json()}};
  result.plot = ex.write_results("sweep", sweep_csv(result.points), sweep_plot(o, result, modules), details);
  result.work = ex.counts();
  result.complete = true;
  return result;
}

std::string sweep_csv(const std::vector<SweepPoint>& points) {
  std::ostringstream out;
  out << "alpha,seeds,episodes,MC,MC_sem,AT,AT_sem,CR,CR_sem\n";
  for (const SweepPoint& p : points) {
    const MetricsSummary& s = p.summary;
    out << p.alpha << ',' << s.seeds << ',' << s.episodes << ',' << csv_pair(s.congruence) << ','
        << csv_pair(s.average_time) << ',' << csv_pair(s.conflict_rate) << '\n';
  }
  return out.str();
}

}  // namespace ffr
