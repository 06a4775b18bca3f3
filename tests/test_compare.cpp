// The comparison table: rows per method and task, greedy and planner rows, missing
// policies, policies trained elsewhere, reuse on a rerun.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "analysis/compare.hpp"
#include "core/error.hpp"
#include "learn/trainer.hpp"

#include "scratch.hpp"

namespace {

using namespace ffr;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return test::scratch_dir("compare", name); }

const std::atomic<bool> never{false};

EnvSettings small_task(const std::string& name) {
  EnvSettings s;
  s.task.name = name;
  s.task.modules = 6;
  s.episode.t_max = 40;
  return s;
}

/// Options over `tasks` with policies and results in `dir`, no references.
CompareOptions options(const fs::path& dir, std::vector<EnvSettings> tasks) {
  CompareOptions o;
  o.tasks = std::move(tasks);
  o.policies.policies = (dir / "policies").string();
  o.out = (dir / "out").string();
  o.greedy = false;
  o.planner.enabled = false;
  return o;
}

TEST(Compare, MissingPoliciesAreAllNamed) {
  const fs::path dir = scratch("missing");
  CompareOptions o = options(dir, {small_task("r2t"), small_task("r2a")});
  o.methods = {Algorithm::appo, Algorithm::ippo1};
  o.policies.seeds = {1, 2};
  try {
    run_compare(o, never, false);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    for (const char* run : {"appo-r2t-s1", "appo-r2t-s2", "ippo1-r2t-s1", "ippo1-r2t-s2", "appo-r2a-s2"}) {
      EXPECT_NE(m.find(run), std::string::npos) << m;
    }
  }
}

/// A one-iteration policy of `method` for seeds 1 and 2 under `dir`/policies, trained in `env`.
void tiny_policies(const fs::path& dir, const EnvSettings& env, const std::string& method) {
  for (const std::uint64_t seed : {1, 2}) {
    RunSettings s;
    s.env = env;
    s.learn.algo = parse_name<Algorithm>("method", method);
    s.learn.worlds = 2;
    s.learn.env_threads = 1;
    const std::string run = policy_dir((dir / "policies").string(), method, env.task.name, seed);
    fs::create_directories(run);
    Trainer t(s, seed, run);
    t.iterate();
    t.save_checkpoint();
  }
}

TEST(Compare, PolicyRowsPoolEpisodesOverSeedsThenReuseEverything) {
  const fs::path dir = scratch("rows");
  tiny_policies(dir, small_task("r2t"), "ippo1");
  tiny_policies(dir, small_task("r2t"), "appo");
  CompareOptions o = options(dir, {small_task("r2t")});
  o.methods = {Algorithm::ippo1, Algorithm::appo};
  o.policies.seeds = {1, 2};
  o.test.episodes = 3;
  o.greedy = true;
  const CompareResult first = run_compare(o, never, false);
  ASSERT_TRUE(first.complete);
  ASSERT_EQ(first.rows.size(), 3u);
  EXPECT_EQ(first.rows[0].method, "ippo1");
  EXPECT_EQ(first.rows[0].summary.episodes, 6);
  EXPECT_EQ(first.rows[0].summary.seeds, 2);
  EXPECT_FALSE(first.rows[0].coordination.has_value()) << "IPPO-1 learns no coordination";
  ASSERT_TRUE(first.rows[1].coordination.has_value()) << "APPO's final mean |alpha|";
  EXPECT_GT(*first.rows[1].coordination, 0.0) << "one meta step moved alpha";
  EXPECT_EQ(first.rows[2].method, "greedy");
  EXPECT_EQ(first.rows[2].summary.episodes, 3);
  EXPECT_EQ(first.work.evaluated, 5) << "four policies and greedy";
  EXPECT_EQ(first.work.trained, 0);
  const std::string csv = compare_csv(first.rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "task,method,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,seeds,coordination,planning_cpu_seconds,makespan,solved,"
            "MC_seed_sem,CR_seed_sem,AT_seed_sem");
  // Over two seeds the SEM of the per-seed means is half their difference.
  std::vector<double> seed_mc, seed_cr, seed_at;
  for (const std::uint64_t seed : {1, 2}) {
    const fs::path file = fs::path(o.out) / "evaluations" / ("ippo1-r2t-s" + std::to_string(seed) + "-compare.json");
    ASSERT_TRUE(fs::exists(file)) << file;
    std::ifstream in(file);
    const nlohmann::json episodes = nlohmann::json::parse(in)["result"];
    double mc = 0, cr = 0, at = 0;
    for (const auto& e : episodes) {
      mc += e["congruence"].get<double>() / static_cast<double>(episodes.size());
      cr += e["conflict_rate"].get<double>() / static_cast<double>(episodes.size());
      at += e["average_time"].get<double>() / static_cast<double>(episodes.size());
    }
    seed_mc.push_back(mc);
    seed_cr.push_back(cr);
    seed_at.push_back(at);
  }
  EXPECT_NEAR(first.rows[0].summary.congruence_seed_sem, std::abs(seed_mc[0] - seed_mc[1]) / 2, 1e-9);
  EXPECT_NEAR(first.rows[0].summary.conflict_rate_seed_sem, std::abs(seed_cr[0] - seed_cr[1]) / 2, 1e-9);
  EXPECT_NEAR(first.rows[0].summary.average_time_seed_sem, std::abs(seed_at[0] - seed_at[1]) / 2, 1e-12);
  EXPECT_NE(seed_at[0], seed_at[1]) << "two seeds that differ in AT, so the check above can fail";
  EXPECT_TRUE(std::isnan(first.rows[2].summary.congruence_seed_sem)) << "greedy has no training seeds";
  EXPECT_NE(csv.find("r2t,greedy,"), std::string::npos);
  EXPECT_NE(csv.substr(csv.rfind("r2t,greedy,")).find(",,,,,,,\n"), std::string::npos)
      << "greedy's row leaves the coordination, planner and seed columns empty";
  EXPECT_NE(csv.find("r2t,ippo1,"), std::string::npos);
  for (const char* file : {"table.md", "table.csv", "manifest.json"}) EXPECT_TRUE(fs::exists(fs::path(o.out) / file)) << file;

  const CompareResult again = run_compare(o, never, false);
  ASSERT_TRUE(again.complete);
  EXPECT_EQ(again.work.evaluated, 0);
  EXPECT_EQ(again.work.evaluations_reused, 5);
  EXPECT_EQ(compare_csv(again.rows), csv) << "a rerun reads back the same table";
}

TEST(Compare, PolicyTrainedInAnotherEnvironmentIsRefused) {
  const fs::path dir = scratch("other-env");
  tiny_policies(dir, small_task("r2t"), "ippo1");
  EnvSettings bouncing = small_task("r2t");
  bouncing.world.restitution = 0.25;
  CompareOptions o = options(dir, {bouncing});
  o.methods = {Algorithm::ippo1};
  o.policies.seeds = {1};
  try {
    run_compare(o, never, false);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/world/restitution"), std::string::npos) << e.what();
  }
}

TEST(Compare, MissingPoliciesAreTrainedWhenAsked) {
  const fs::path dir = scratch("train-missing");
  CompareOptions o = options(dir, {small_task("r2t")});
  o.methods = {Algorithm::ippo1};
  o.policies.seeds = {1};
  o.policies.train_missing = true;
  o.policies.learn.worlds = 2;
  o.policies.learn.env_threads = 1;
  o.policies.learn.steps = 1;  // one iteration
  o.test.episodes = 2;
  const CompareResult result = run_compare(o, never, false);
  ASSERT_TRUE(result.complete);
  EXPECT_EQ(result.work.trained, 1);
  EXPECT_TRUE(fs::exists(fs::path(o.policies.policies) / "ippo1-r2t-s1" / "checkpoint.pt"));
}

TEST(Compare, PoliciesTrainedHereStartFromTheInitFolder) {
  const fs::path from = scratch("init-from-start");
  tiny_policies(from, small_task("r2t"), "ippo1");
  const fs::path dir = scratch("init-from");
  CompareOptions o = options(dir, {small_task("r2t")});
  o.methods = {Algorithm::ippo1};
  o.policies.train_missing = true;
  o.policies.init_from = (from / "policies").string();
  o.policies.learn.worlds = 2;
  o.policies.learn.env_threads = 1;
  o.policies.learn.steps = 1;
  o.test.episodes = 2;
  o.policies.seeds = {1, 3};
  try {
    run_compare(o, never, false);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no run to start from for ippo1-r2t-s3"), std::string::npos) << m;
    EXPECT_EQ(m.find("ippo1-r2t-s1"), std::string::npos) << m;
  }
  o.policies.seeds = {1};
  ASSERT_TRUE(run_compare(o, never, false).complete);
  std::ifstream in(fs::path(o.policies.policies) / "ippo1-r2t-s1" / "settings.json");
  const nlohmann::json settings = nlohmann::json::parse(in);
  EXPECT_EQ(settings.at("settings").at("learn").at("init_from").get<std::string>(),
            (from / "policies" / "ippo1-r2t-s1").string());
}

TEST(Compare, PlannerRowSolvesR2tWithoutConflict) {
  EnvSettings s;
  s.task.name = "r2t";
  CompareOptions o = options(scratch("planner"), {s});
  o.planner.enabled = true;
  o.planner.episodes = 2;
  const CompareResult result = run_compare(o, never, false);
  ASSERT_EQ(result.rows.size(), 1u);
  const CompareRow& row = result.rows[0];
  EXPECT_EQ(row.method, "planner:rrtstar");
  ASSERT_TRUE(row.planner.has_value());
  EXPECT_EQ(row.planner->solved, 2);
  EXPECT_GE(row.summary.congruence.mean, 95.0);
  EXPECT_EQ(row.summary.conflict_rate.mean, 0.0);
  EXPECT_GT(row.planner->planning_cpu_seconds, 0.0);
  EXPECT_GT(row.planner->makespan, 0.0);
  const std::string md = compare_markdown(result.rows);
  EXPECT_NE(md.find("| r2t | planner:rrtstar |"), std::string::npos) << md;
}

}  // namespace
