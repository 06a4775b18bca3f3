// The analyses (docs/analysis.md): complete CSVs and figures, reuse of finished runs,
// exact continuation after an interruption, clear errors.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>
#include <utility>

#include "analysis/compare.hpp"
#include "analysis/experiment.hpp"
#include "analysis/generalize.hpp"
#include "analysis/plot.hpp"
#include "analysis/scale.hpp"
#include "analysis/schelling.hpp"
#include "analysis/sweep_alpha.hpp"
#include "analysis/termination_analysis.hpp"
#include "env/env.hpp"
#include "core/error.hpp"
#include "core/file_io.hpp"
#include "env/observation.hpp"
#include "env/shape_io.hpp"
#include "env/shapes.hpp"
#include "learn/trainer.hpp"

#include "scratch.hpp"

namespace {

using namespace ffr;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return test::scratch_dir("analysis", name); }

/// Six modules, 40-step episodes, a small network and two iterations of two worlds.
RunSettings tiny_run() {
  RunSettings s;
  s.env.task.name = "r2t";
  s.env.task.modules = 6;
  s.env.episode.t_max = 40;
  s.learn.worlds = 2;
  s.learn.env_threads = 1;
  s.learn.hidden = 16;
  s.learn.steps = 600;
  return s;
}

bool gnuplot_on_path() {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (!dir.empty() && ::access((fs::path(dir) / "gnuplot").c_str(), X_OK) == 0) return true;
  }
  return false;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// Every row has as many fields as the header, and every field after the first `text`
/// ones is a finite number.
/// The fields of a CSV line, trailing empty ones included.
std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1) {
    fields.push_back(line.substr(start, comma - start));
  }
  fields.push_back(line.substr(start));
  return fields;
}

/// Every row has the header's columns: the first `text` free text, the rest finite numbers,
/// except that the seed SEMs (where the header ends in them) are all empty in a row that
/// pools no trained seeds.
void expect_complete_csv(const std::string& csv, const std::string& header, std::size_t rows, int text = 0) {
  const std::vector<std::string> lines = lines_of(csv);
  ASSERT_EQ(lines.size(), rows + 1) << csv;
  EXPECT_EQ(lines[0], header);
  const std::vector<std::string> names = fields_of(header);
  const std::size_t columns = names.size();
  for (std::size_t r = 1; r < lines.size(); ++r) {
    const std::vector<std::string> fields = fields_of(lines[r]);
    ASSERT_EQ(fields.size(), columns) << lines[r];
    for (std::size_t n = static_cast<std::size_t>(text); n < columns; ++n) {
      // A seed SEM is empty where nothing is pooled over seeds; every other field is a number.
      if (names[n].ends_with("_seed_sem") && fields[n].empty()) continue;
      char* end = nullptr;
      const double value = std::strtod(fields[n].c_str(), &end);
      EXPECT_TRUE(end != fields[n].c_str() && *end == '\0' && std::isfinite(value)) << "row " << r << ": " << lines[r];
    }
  }
}

/// The MC and CR seed SEMs of CSV row `row`, found by the header's names, or nullopt where
/// they are empty.
std::optional<std::pair<double, double>> seed_sems_of(const std::string& csv, std::size_t row) {
  const std::vector<std::string> lines = lines_of(csv);
  const std::vector<std::string> names = fields_of(lines[0]), fields = fields_of(lines[row]);
  const auto column = [&](const char* name) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  const std::size_t mc = column("MC_seed_sem"), cr = column("CR_seed_sem");
  if (mc >= fields.size() || cr >= fields.size() || fields[mc].empty()) return std::nullopt;
  return std::pair{std::stod(fields[mc]), std::stod(fields[cr])};
}

void expect_plot(const fs::path& stem) {
  EXPECT_TRUE(fs::exists(stem.string() + ".gp"));
  if (!gnuplot_on_path()) GTEST_SKIP() << "gnuplot is not on PATH";
  for (const char* ext : {".png", ".svg"}) {
    const fs::path file = stem.string() + ext;
    ASSERT_TRUE(fs::exists(file)) << file;
    EXPECT_GT(fs::file_size(file), 1000u) << file;
  }
}

const std::string kSweepHeader =
    "policy,alpha,abs_alpha,seeds,episodes,MC,MC_sem,AT,AT_sem,CR,CR_sem,MC_seed_sem,CR_seed_sem,AT_seed_sem";

SweepOptions tiny_sweep(const fs::path& out, std::vector<double> alphas) {
  SweepOptions o;
  o.base = tiny_run();
  o.alphas = std::move(alphas);
  o.seeds = {1};
  o.test.episodes = 3;
  o.planner.enabled = false;
  o.out = out.string();
  return o;
}

const std::atomic<bool> never{false};

/// A tiny policy of `method` on r2t, trained for one iteration, in the compare convention
/// under `policies`; returns its run folder.
std::string tiny_policy(const fs::path& policies, const std::string& method) {
  RunSettings s = tiny_run();
  s.learn.algo = parse_name<Algorithm>("method", method);
  const std::string run = policy_dir(policies.string(), method, "r2t", 1);
  fs::create_directories(run);
  Trainer t(s, 1, run);
  t.iterate();
  t.save_checkpoint();
  return run;
}

TEST(SweepAlpha, WritesCsvAndPlotWithReferencesThenReusesEverything) {
  const fs::path out = scratch("sweep");
  SweepOptions o = tiny_sweep(out, {-1, 0.5});
  o.seeds = {1, 2};
  o.learned = true;
  o.planner.enabled = true;
  o.planner.episodes = 1;
  const SweepResult first = run_sweep_alpha(o, never, false);
  ASSERT_TRUE(first.complete);
  EXPECT_EQ(first.work.trained, 6) << "four fixed-alpha runs and two of learned APPO";
  EXPECT_EQ(first.work.evaluated, 8) << "six runs, greedy and the planner";
  ASSERT_EQ(first.references.size(), 3u);
  EXPECT_EQ(first.references[0].policy, "appo");
  EXPECT_EQ(first.references[0].summary.seeds, 2);
  ASSERT_TRUE(first.references[0].abs_alpha.has_value());
  EXPECT_GT(*first.references[0].abs_alpha, 0.0) << "one meta step moved the learned alpha";
  EXPECT_EQ(first.references[1].policy, "greedy");
  EXPECT_EQ(first.references[1].summary.episodes, 3);
  EXPECT_EQ(first.references[2].summary.episodes, 1);
  EXPECT_TRUE(std::isfinite(first.references[2].summary.congruence.mean));
  const std::string csv = read_file((out / "sweep.csv").string());
  expect_complete_csv(csv, kSweepHeader, 5, 3);  // policy and the alpha columns, empty for greedy and planner
  EXPECT_TRUE(lines_of(csv)[1].starts_with("fixed-alpha,-1,1,2,6,")) << "alpha, |alpha|, seeds, episodes pooled";
  EXPECT_TRUE(lines_of(csv)[2].starts_with("fixed-alpha,0.5,0.5,2,6,"));
  EXPECT_TRUE(lines_of(csv)[3].starts_with("appo,"));
  EXPECT_TRUE(lines_of(csv)[4].starts_with("greedy,,,1,3,"));
  EXPECT_TRUE(lines_of(csv)[5].starts_with("planner rrtstar,,,1,1,"));
  // Over two seeds the SEM of the per-seed means is half their difference.
  double seed_mc[2], seed_cr[2];
  for (int seed = 1; seed <= 2; ++seed) {
    const fs::path run = out / "runs" / ("fixed-alpha-1-r2t-s" + std::to_string(seed));
    const nlohmann::json episodes = read_json((run / "evaluation.json").string())["result"];
    ASSERT_EQ(episodes.size(), 3u);
    seed_mc[seed - 1] = seed_cr[seed - 1] = 0;
    for (const auto& e : episodes) {
      seed_mc[seed - 1] += e["congruence"].get<double>() / 3;
      seed_cr[seed - 1] += e["conflict_rate"].get<double>() / 3;
    }
  }
  const auto alpha_minus_one = seed_sems_of(csv, 1);
  ASSERT_TRUE(alpha_minus_one.has_value()) << "two trained seeds pooled";
  EXPECT_NEAR(alpha_minus_one->first, std::abs(seed_mc[0] - seed_mc[1]) / 2, 1e-4);
  EXPECT_NEAR(alpha_minus_one->second, std::abs(seed_cr[0] - seed_cr[1]) / 2, 1e-4);
  EXPECT_TRUE(seed_sems_of(csv, 3).has_value()) << "learned APPO, two seeds";
  EXPECT_FALSE(seed_sems_of(csv, 4).has_value()) << "greedy has no training seeds";
  const nlohmann::json manifest = read_json((out / "manifest.json").string());
  EXPECT_EQ(manifest["analysis"], "sweep-alpha");
  EXPECT_EQ(manifest["runs"].size(), 6u);
  EXPECT_TRUE(manifest.contains("versions"));
  EXPECT_EQ(manifest["references"][2]["summary"]["episodes"], 1);
  const std::string script = read_file((out / "sweep.gp").string());
  for (const char* line : {"'APPO (learned α) MC'", "'greedy CR'", "'planner rrtstar CR'", "'MC (mean ± SEM)'",
                           "filledcurves"}) {
    EXPECT_NE(script.find(line), std::string::npos) << line;
  }

  const fs::path checkpoint = out / "runs" / "fixed-alpha0.5-r2t-s2" / "checkpoint.pt";
  ASSERT_TRUE(fs::exists(checkpoint));
  const auto written = fs::last_write_time(checkpoint);
  const SweepResult second = run_sweep_alpha(o, never, false);
  EXPECT_EQ(second.work.reused, 6);
  EXPECT_EQ(second.work.trained + second.work.resumed + second.work.evaluated, 0);
  EXPECT_EQ(second.work.evaluations_reused, 8);
  EXPECT_EQ(fs::last_write_time(checkpoint), written);
  EXPECT_EQ(read_file((out / "sweep.csv").string()), csv);
  expect_plot(out / "sweep");
}

TEST(SweepAlpha, InterruptedSweepContinuesToTheSameCsv) {
  const fs::path whole = scratch("sweep_whole"), parts = scratch("sweep_parts");
  ASSERT_TRUE(run_sweep_alpha(tiny_sweep(whole, {-1, 1}), never, false).complete);

  // Stopped before anything: nothing is trained and no results are written.
  const std::atomic<bool> stop{true};
  EXPECT_FALSE(run_sweep_alpha(tiny_sweep(parts, {-1, 1}), stop, false).complete);
  EXPECT_FALSE(fs::exists(parts / "sweep.csv"));
  EXPECT_FALSE(fs::exists(parts / "runs"));

  // The first run finished but lost its evaluation; the second was killed after one iteration.
  ASSERT_TRUE(run_sweep_alpha(tiny_sweep(parts, {-1}), never, false).complete);
  fs::remove(parts / "runs" / "fixed-alpha-1-r2t-s1" / "evaluation.json");
  const RunRequest killed = fixed_alpha_run(tiny_run(), 1, (parts / "runs").string(), 1);
  fs::create_directories(killed.dir);
  Trainer partial(killed.settings, killed.seed, killed.dir);
  partial.iterate();
  partial.save_checkpoint();

  const SweepResult resumed = run_sweep_alpha(tiny_sweep(parts, {-1, 1}), never, false);
  ASSERT_TRUE(resumed.complete);
  EXPECT_EQ(resumed.work.reused, 1);
  EXPECT_EQ(resumed.work.resumed, 1);
  EXPECT_EQ(resumed.work.evaluated, 2) << "the lost evaluation and the resumed run's; greedy's is reused";
  EXPECT_EQ(read_file((parts / "sweep.csv").string()), read_file((whole / "sweep.csv").string()));
}

TEST(SweepAlpha, BadGridsAreErrors) {
  const fs::path out = scratch("sweep_bad");
  EXPECT_THROW(run_sweep_alpha(tiny_sweep(out, {0.5, 1.5}), never, false), Error);
  EXPECT_THROW(run_sweep_alpha(tiny_sweep(out, {0.5, 0.5}), never, false), Error);
  EXPECT_THROW(run_sweep_alpha(tiny_sweep(out, {}), never, false), Error);
}

TEST(Experiment, RunFolderWithOtherSettingsIsAnError) {
  const fs::path out = scratch("mismatch");
  Experiment ex(out.string(), "test", "ffr test", never, false);
  RunRequest run = fixed_alpha_run(tiny_run(), 0.5, (out / "runs").string(), 1);
  run.settings.learn.steps = 1;
  ASSERT_TRUE(ex.ensure_trained(run));
  run.settings.learn.alpha = 0.25;
  try {
    ex.ensure_trained(run);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/learn/alpha"), std::string::npos) << e.what();
  }
}

TEST(Experiment, FixedAlphaRunNames) {
  EXPECT_EQ(fixed_alpha_method(-1), "fixed-alpha-1");
  EXPECT_EQ(fixed_alpha_method(1), "fixed-alpha1");
  EXPECT_EQ(fixed_alpha_method(0.25), "fixed-alpha0.25");
  EXPECT_EQ(fixed_alpha_method(-0.0), "fixed-alpha0");
  EXPECT_EQ(fs::path(fixed_alpha_run(tiny_run(), -0.5, "runs", 3).dir).filename(), "fixed-alpha-0.5-r2t-s3");
}

const std::string kSchellingHeader =
    "k,cooperate_mean,cooperate_sem,defect_mean,defect_sem,defect_gain_mean,defect_gain_sem,cooperate_seed_sem,"
    "defect_seed_sem,defect_gain_seed_sem,episodes,seeds";

SchellingOptions tiny_schelling(const fs::path& out) {
  SchellingOptions o;
  o.base = tiny_run();
  o.test.episodes = 2;
  o.planner.enabled = false;
  o.out = out.string();
  return o;
}

TEST(Schelling, WritesTheDiagramThenReusesRunsAndCells) {
  const fs::path out = scratch("schelling");
  SchellingOptions o = tiny_schelling(out);
  o.planner.enabled = true;
  o.planner.episodes = 1;
  const SchellingResult first = run_schelling(o, never, false);
  ASSERT_TRUE(first.complete);
  EXPECT_EQ(first.work.trained, 2);
  EXPECT_EQ(first.work.evaluated, 7) << "six values of k and the planner";
  ASSERT_TRUE(first.planner.has_value());
  EXPECT_EQ(first.planner->n, 1);
  EXPECT_TRUE(std::isfinite(first.planner->mean));
  ASSERT_EQ(first.rows.size(), 6u) << "k = 0..N-1 for N = 6";
  const std::string csv = read_file((out / "schelling.csv").string());
  expect_complete_csv(csv, kSchellingHeader, 6);
  for (const SchellingRow& row : first.rows) {
    EXPECT_EQ(row.cooperate.episodes.n, 2);
    EXPECT_EQ(row.defect.episodes.n, 2);
    EXPECT_EQ(row.cooperate.seeds, 1);
    EXPECT_TRUE(std::isnan(row.cooperate.seed_sem)) << "one seed has no seed SEM";
  }
  EXPECT_TRUE(fs::exists(out / "runs" / "fixed-alpha1-r2t-s1" / "checkpoint.pt"));
  EXPECT_TRUE(fs::exists(out / "runs" / "fixed-alpha-1-r2t-s1" / "checkpoint.pt"));

  const auto written = fs::last_write_time(out / "runs" / "fixed-alpha-1-r2t-s1" / "checkpoint.pt");
  const SchellingResult again = run_schelling(o, never, false);
  EXPECT_EQ(again.work.reused, 2);
  EXPECT_EQ(again.work.trained + again.work.resumed + again.work.evaluated, 0);
  EXPECT_EQ(again.work.evaluations_reused, 7);
  EXPECT_EQ(fs::last_write_time(out / "runs" / "fixed-alpha-1-r2t-s1" / "checkpoint.pt"), written);
  EXPECT_EQ(read_file((out / "schelling.csv").string()), csv);

  // The same policies taken from another folder (as a sweep's runs/) give the same diagram.
  SchellingOptions from = tiny_schelling(scratch("schelling_from"));
  from.from = (out / "runs").string();
  const SchellingResult taken = run_schelling(from, never, false);
  EXPECT_EQ(taken.work.trained, 0);
  EXPECT_EQ(taken.work.reused, 2);
  EXPECT_EQ(read_file(from.out + "/schelling.csv"), csv);
  expect_plot(out / "schelling");
}

TEST(Schelling, PoolsThePolicySeedsPairedByEpisode) {
  const fs::path out = scratch("schelling_seeds");
  SchellingOptions o = tiny_schelling(out);
  o.seeds = {1, 2};
  const SchellingResult result = run_schelling(o, never, false);
  ASSERT_TRUE(result.complete);
  EXPECT_EQ(result.work.trained, 4) << "a cooperator and a defector per seed";
  ASSERT_EQ(result.rows.size(), 6u);
  for (const SchellingRow& row : result.rows) {
    const auto seed_values = [&](std::uint64_t seed, const char* role) {
      const nlohmann::json cell =
          read_json((out / "cells" / ("s" + std::to_string(seed)) / ("k" + std::to_string(row.cooperators) + ".json")).string());
      return cell.at("result").at(role).get<std::vector<double>>();
    };
    const std::vector<double> c1 = seed_values(1, "cooperate"), c2 = seed_values(2, "cooperate");
    const std::vector<double> d1 = seed_values(1, "defect"), d2 = seed_values(2, "defect");
    ASSERT_EQ(c1.size(), 2u);
    const double c_mean1 = (c1[0] + c1[1]) / 2, c_mean2 = (c2[0] + c2[1]) / 2;
    const double g_mean1 = (d1[0] - c1[0] + d1[1] - c1[1]) / 2, g_mean2 = (d2[0] - c2[0] + d2[1] - c2[1]) / 2;
    EXPECT_EQ(row.cooperate.episodes.n, 4);
    EXPECT_EQ(row.cooperate.seeds, 2);
    EXPECT_NEAR(row.cooperate.episodes.mean, (c_mean1 + c_mean2) / 2, 1e-12);
    // Two seeds: the SEM of their means is half their difference.
    EXPECT_NEAR(row.cooperate.seed_sem, std::abs(c_mean1 - c_mean2) / 2, 1e-12);
    EXPECT_NEAR(row.defect_gain.episodes.mean, row.defect.episodes.mean - row.cooperate.episodes.mean, 1e-12);
    EXPECT_NEAR(row.defect_gain.seed_sem, std::abs(g_mean1 - g_mean2) / 2, 1e-12);
  }
  const std::string csv = read_file((out / "schelling.csv").string());
  expect_complete_csv(csv, kSchellingHeader, 6);
  const std::vector<std::string> last = fields_of(lines_of(csv).back());
  EXPECT_EQ(last[last.size() - 2], "4") << "episodes per point and role over both seeds";
  EXPECT_EQ(last.back(), "2") << "seeds";

  SchellingOptions twice = tiny_schelling(scratch("schelling_seed_twice"));
  twice.seeds = {1, 1};
  EXPECT_THROW(run_schelling(twice, never, false), Error);
}

TEST(Schelling, MissingPolicyInFromFolderIsAnError) {
  SchellingOptions o = tiny_schelling(scratch("schelling_missing"));
  o.from = o.out;
  EXPECT_THROW(run_schelling(o, never, false), Error);
}

TEST(Schelling, RoleDrawsPlaceKCooperatorsBesideARandomFocalModule) {
  std::vector<int> focal_counts(6, 0);
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    for (int k = 0; k < 6; ++k) {
      const RoleDraw c = draw_roles(6, k, true, seed), d = draw_roles(6, k, false, seed);
      EXPECT_EQ(std::count(c.cooperates.begin(), c.cooperates.end(), true), k + 1);
      EXPECT_EQ(std::count(d.cooperates.begin(), d.cooperates.end(), true), k);
      EXPECT_EQ(c.focal, d.focal);
      EXPECT_TRUE(c.cooperates[static_cast<std::size_t>(c.focal)]);
      EXPECT_FALSE(d.cooperates[static_cast<std::size_t>(d.focal)]);
      for (int i = 0; i < 6; ++i) {
        if (i != c.focal) {
          EXPECT_EQ(c.cooperates[static_cast<std::size_t>(i)], d.cooperates[static_cast<std::size_t>(i)]);
        }
      }
    }
    ++focal_counts[static_cast<std::size_t>(draw_roles(6, 2, true, seed).focal)];
  }
  for (const int count : focal_counts) EXPECT_GT(count, 0) << "every module is sometimes the focal one";
  EXPECT_THROW(draw_roles(6, 6, true, 1), Error);
}

/// Acts with one constant on every component and sets a coordination input of its own,
/// which the mixed population must overwrite.
class ConstantController final : public Controller {
 public:
  explicit ConstantController(float value) : value_(value) {}
  void begin_episode(Env& env, std::uint64_t) override {
    env.set_coordination(std::vector<float>(static_cast<std::size_t>(env.size()), 0.5f));
  }
  void act(const Env&, std::span<float> actions) override { std::fill(actions.begin(), actions.end(), value_); }

 private:
  float value_;
};

TEST(Schelling, MixedPopulationGivesEachModuleItsRolesAlphaAndPolicy) {
  auto task = std::make_shared<const Task>(make_task(tiny_run().env.task, 0.5));
  Env env(task, tiny_run().env);
  MixedPopulationController mixed(std::make_unique<ConstantController>(0.25f), std::make_unique<ConstantController>(-0.75f));
  std::vector<float> actions(static_cast<std::size_t>(env.size()) * Env::kActionSize);
  const auto coordination = [&](int i) {
    return env.observations()[static_cast<std::size_t>(i * env.observation_size() + obs::kCoordination)];
  };
  for (int k = 0; k < env.size(); ++k) {
    for (const bool focal_cooperates : {true, false}) {
      const RoleDraw roles = draw_roles(env.size(), k, focal_cooperates, 7);
      mixed.set_roles(roles.cooperates);
      env.reset(7);
      mixed.begin_episode(env, 7);
      for (int step = 0; step < 2; ++step) {
        int plus = 0, minus = 0;
        for (int i = 0; i < env.size(); ++i) {
          plus += coordination(i) == 1.0f ? 1 : 0;
          minus += coordination(i) == -1.0f ? 1 : 0;
        }
        EXPECT_EQ(plus, k + (focal_cooperates ? 1 : 0)) << "k " << k << " step " << step;
        EXPECT_EQ(plus + minus, env.size());
        mixed.act(env, actions);
        for (int i = 0; i < env.size(); ++i) {
          const float expected = roles.cooperates[static_cast<std::size_t>(i)] ? 0.25f : -0.75f;
          EXPECT_EQ(coordination(i), expected > 0 ? 1.0f : -1.0f);
          for (int c = 0; c < Env::kActionSize; ++c) {
            EXPECT_EQ(actions[static_cast<std::size_t>(i * Env::kActionSize + c)], expected);
          }
        }
        env.step(actions);
      }
    }
  }
}

/// A folder of policies holding one tiny ippo1 policy on r2t.
fs::path tiny_policies(const std::string& name) {
  const fs::path dir = scratch(name);
  tiny_policy(dir, "ippo1");
  return dir;
}

PolicySource tiny_source(const fs::path& policies) {
  PolicySource source;
  source.policies = policies.string();
  source.method = Algorithm::ippo1;
  return source;
}

const std::string kGeneralizeHeader =
    "train_task,test_task,modules,on_task,controller,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,seeds,MC_seed_sem,"
    "CR_seed_sem,AT_seed_sem";

TEST(Generalize, TestsOnOtherTasksBesideTheOnTaskResult) {
  const fs::path policies = tiny_policies("generalize_policies");
  GeneralizeOptions o;
  o.train = tiny_run().env;
  EnvSettings r2a = o.train;
  r2a.task.name = "r2a";
  o.tests = {single_test_set(r2a), single_test_set(o.train)};
  o.policy = tiny_source(policies);
  o.test.episodes = 2;
  o.planner.enabled = false;
  o.out = (policies / "out").string();
  const GeneralizeResult r = run_generalize(o, never, false);
  ASSERT_TRUE(r.complete);
  ASSERT_EQ(r.rows.size(), 2u) << "the training task once, then r2a";
  EXPECT_TRUE(r.rows[0].on_task);
  EXPECT_EQ(r.rows[1].task, "r2a");
  EXPECT_EQ(r.rows[1].modules, "6");
  EXPECT_EQ(r.rows[1].summary.episodes, 2);
  expect_complete_csv(read_file(o.out + "/generalize.csv"), kGeneralizeHeader, 2, 5);
  expect_plot(fs::path(o.out) / "generalize");
}

TEST(Generalize, AnotherNumberOfModulesIsAClearError) {
  const fs::path policies = tiny_policies("generalize_mismatch");
  GeneralizeOptions o;
  o.train = tiny_run().env;
  EnvSettings bigger = o.train;
  bigger.task.name = "r2a";
  bigger.task.modules = 8;
  o.tests = {single_test_set(bigger)};
  o.policy = tiny_source(policies);
  o.planner.enabled = false;
  o.out = (policies / "out").string();
  try {
    run_generalize(o, never, false);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("6"), std::string::npos) << m;
    EXPECT_NE(m.find("8"), std::string::npos) << m;
    EXPECT_NE(m.find("modules"), std::string::npos) << m;
  }
  // The policy itself checks too: trained for 6 modules, asked to run 8.
  o.train = bigger;
  o.train.task.name = "r2t";
  o.tests = {};
  EXPECT_THROW(run_generalize(o, never, false), Error);
}

/// A held-out benchmark of three random pairs in `folder`: two of 6 modules, one of 8.
void write_holdout(const fs::path& folder) {
  fs::create_directories(folder);
  nlohmann::json pairs = nlohmann::json::array();
  const int modules[] = {6, 8, 6};
  for (int k = 0; k < 3; ++k) {
    const std::string stem = "0" + std::to_string(k);
    save_configuration(make_random_shape(modules[k], 100 + 2 * k, 0), (folder / (stem + "-start.json")).string());
    save_configuration(make_random_shape(modules[k], 101 + 2 * k, 0), (folder / (stem + "-target.json")).string());
    pairs.push_back({{"name", "holdout-" + stem}, {"modules", modules[k]},
                     {"start", {{"file", stem + "-start.json"}}}, {"target", {{"file", stem + "-target.json"}}}});
  }
  write_file_atomic((folder / "holdout.json").string(), nlohmann::json{{"pairs", pairs}}.dump());
}

TEST(Generalize, AGivenPolicyRunsOnEveryNAndTheHeldOutPairsBesideGreedy) {
  const fs::path policies = tiny_policies("generalize_given");
  const fs::path holdout = policies / "holdout";
  write_holdout(holdout);
  const EnvSettings base = tiny_run().env;
  GeneralizeOptions o;
  o.given = {(policies / "ippo1-r2t-s1").string()};
  EnvSettings r2a8 = base;
  r2a8.task.name = "r2a";
  r2a8.task.modules = 8;
  o.tests = {single_test_set(base), single_test_set(r2a8)};
  for (TestSet& set : holdout_test_sets(base, holdout.string())) o.tests.push_back(std::move(set));
  o.test.episodes = 2;
  o.out = (policies / "out").string();
  const GeneralizeResult r = run_generalize(o, never, false);
  ASSERT_TRUE(r.complete);
  EXPECT_EQ(r.train_task, "r2t");
  // r2t N=6 (trained on), r2a N=8, holdout N=6 (2 pairs), N=8 (1 pair), all (3): policy, then greedy.
  ASSERT_EQ(r.rows.size(), 10u);
  const std::pair<std::string, std::string> sets[] = {{"r2t", "6"}, {"r2a", "8"}, {"holdout", "6"}, {"holdout", "8"},
                                                      {"holdout", "6-8"}};
  const int episodes[] = {2, 2, 4, 2, 6};
  for (std::size_t k = 0; k < 5; ++k) {
    for (std::size_t c = 0; c < 2; ++c) {
      const GeneralizeRow& row = r.rows[2 * k + c];
      EXPECT_EQ(std::pair(row.task, row.modules), sets[k]) << "row " << 2 * k + c;
      EXPECT_EQ(row.controller, c == 0 ? "policy" : "greedy");
      EXPECT_EQ(row.reference, c == 1);
      EXPECT_EQ(row.on_task, k == 0);
      EXPECT_EQ(row.summary.episodes, episodes[k]) << "row " << 2 * k + c;
    }
  }
  // The pairs together are their episodes pooled: the all-pairs mean weighs each pair's episodes once.
  const double pooled = (4 * r.rows[4].summary.congruence.mean + 2 * r.rows[6].summary.congruence.mean) / 6;
  EXPECT_NEAR(r.rows[8].summary.congruence.mean, pooled, 1e-9);
  const double pooled_greedy = (4 * r.rows[5].summary.conflict_rate.mean + 2 * r.rows[7].summary.conflict_rate.mean) / 6;
  EXPECT_NEAR(r.rows[9].summary.conflict_rate.mean, pooled_greedy, 1e-9);
  expect_complete_csv(read_file(o.out + "/generalize.csv"), kGeneralizeHeader, 10, 5);
  expect_plot(fs::path(o.out) / "generalize");
}

TEST(Generalize, AMalformedHeldOutManifestIsNamed) {
  const fs::path folder = scratch("generalize_bad_holdout");
  fs::create_directories(folder);
  for (const std::string& text : {std::string("{\"pairs\": [{\"modules\": 6}]}"), std::string("{\"pairs\": []}")}) {
    write_file_atomic((folder / "holdout.json").string(), text);
    try {
      holdout_test_sets(tiny_run().env, folder.string());
      FAIL() << "no error for " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("holdout.json"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(holdout_test_sets(tiny_run().env, (folder / "absent").string()), Error);
}

TEST(Generalize, MissingPoliciesAreNamed) {
  GeneralizeOptions o;
  o.train = tiny_run().env;
  o.policy = tiny_source(scratch("generalize_none"));
  o.policy.seeds = {4};
  o.out = (scratch("generalize_none") / "out").string();
  try {
    run_generalize(o, never, false);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ippo1-r2t-s4"), std::string::npos) << e.what();
  }
}

TEST(Termination, FixedStepsAndTheDistributedPoint) {
  const fs::path policies = tiny_policies("termination_policies");
  TerminationOptions o;
  o.env = tiny_run().env;
  o.policy = tiny_source(policies);
  o.fixed_steps = {10, 25, 60};
  o.test.episodes = 2;
  o.planner.enabled = false;
  o.out = (policies / "out").string();
  const TerminationResult r = run_termination(o, never, false);
  ASSERT_TRUE(r.complete);
  ASSERT_EQ(r.rows.size(), 4u);
  EXPECT_EQ(r.rows[0].summary.steps.mean, 10);
  EXPECT_EQ(r.rows[1].summary.steps.mean, 25);
  EXPECT_EQ(r.rows[2].summary.steps.mean, 60) << "t_max is raised to a longer fixed count";
  EXPECT_EQ(r.rows[3].termination, "distributed");
  EXPECT_LE(r.rows[3].summary.steps.mean, o.env.episode.t_max);
  expect_complete_csv(read_file(o.out + "/termination.csv"),
                      "termination,steps,steps_sem,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,seeds,MC_seed_sem,CR_seed_sem,"
                      "AT_seed_sem",
                      4, 1);
  const TerminationResult again = run_termination(o, never, false);
  EXPECT_EQ(again.work.evaluated, 0);
  EXPECT_EQ(again.work.evaluations_reused, 4);
  o.fixed_steps = {10, 10};
  EXPECT_THROW(run_termination(o, never, false), Error);
  expect_plot(fs::path(o.out) / "termination");
}

TEST(Scale, OtherModuleCountsAndMidEpisodeChangesWithThePlannerReplanning) {
  // APPO trained at 6 modules: at 7 and 8 every module takes the population's mean alpha.
  const fs::path policies = scratch("scale_policies");
  tiny_policy(policies, "appo");
  ScaleOptions o;
  o.env = tiny_run().env;
  o.policy = tiny_source(policies);
  o.policy.method = Algorithm::appo;
  o.modules = {7, 8};
  o.remove = 1;
  o.add = 2;
  o.at_step = 10;
  o.test.episodes = 2;
  o.planner.episodes = 1;
  o.out = (policies / "out").string();
  const ScaleResult r = run_scale(o, never, false);
  ASSERT_TRUE(r.complete);
  ASSERT_EQ(r.rows.size(), 12u) << "2 counts x 3 scenarios x (policy, planner)";
  EXPECT_EQ(r.rows[0].modules, 7);
  EXPECT_EQ(r.rows[0].scenario, "steady");
  EXPECT_EQ(r.rows[0].controller, "appo");
  EXPECT_EQ(r.rows[0].summary.episodes, 2);
  EXPECT_EQ(r.rows[1].controller, "planner:rrtstar");
  EXPECT_EQ(r.rows[1].summary.episodes, 1);
  EXPECT_EQ(r.rows[2].scenario, "remove1-at10");
  EXPECT_EQ(r.rows[4].scenario, "add2-at10");
  for (const ScaleRow& row : r.rows) {
    if (row.scenario != "steady") {
      EXPECT_GE(row.summary.steps.mean, 10) << row.scenario;
    }
  }
  EXPECT_GT(r.rows[3].summary.congruence.mean, 50) << "the planner plans again after a failure";
  EXPECT_GT(r.rows[5].summary.congruence.mean, 50) << "and after modules join";
  expect_complete_csv(read_file(o.out + "/scale.csv"),
                      "modules,scenario,controller,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,seeds,MC_seed_sem,CR_seed_sem,"
                      "AT_seed_sem",
                      12, 3);
  const ScaleResult again = run_scale(o, never, false);
  EXPECT_EQ(again.work.evaluated, 0);
  EXPECT_EQ(again.work.evaluations_reused, 12);
  expect_plot(fs::path(o.out) / "scale");
}

TEST(Scale, ImpossibleCountsAreErrorsBeforeAnyWork) {
  ScaleOptions o;
  o.env = tiny_run().env;
  o.policy = tiny_source(scratch("scale_none"));
  o.out = (scratch("scale_none") / "out").string();
  o.modules = {6};
  o.remove = 1;
  o.at_step = 10;
  try {
    run_scale(o, never, false);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("leaves 5"), std::string::npos) << e.what();
  }
  o.remove = 0;
  o.modules = {8, 8};
  EXPECT_THROW(run_scale(o, never, false), Error);
  o.modules = {8};
  o.add = 1;
  o.at_step = 40;
  EXPECT_THROW(run_scale(o, never, false), Error) << "step 40 is past the 40-step episode";
}

TEST(Plot, WithoutGnuplotTheScriptIsWrittenAndThePlotSkipped) {
  const fs::path out = scratch("no_gnuplot");
  PlotSpec plot;
  plot.title = "t";
  plot.series.push_back({"MC", SeriesStyle::band, {0, 1}, {50, 60}, {1, 2}, {}, 0});
  const std::string saved = std::getenv("PATH") != nullptr ? std::getenv("PATH") : "";
  ::setenv("PATH", out.c_str(), 1);  // an empty folder: no gnuplot there
  const PlotStatus status = write_plot(plot, (out / "figure").string());
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_EQ(status, PlotStatus::gnuplot_missing);
  EXPECT_TRUE(fs::exists(out / "figure.gp"));
  EXPECT_FALSE(fs::exists(out / "figure.png"));
  EXPECT_NE(to_string(status).find("gnuplot"), std::string::npos);
}

}  // namespace
