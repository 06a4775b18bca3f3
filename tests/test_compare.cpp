// The comparison table: rows per method and task, the planner's row, missing policies.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "analysis/compare.hpp"
#include "env/error.hpp"
#include "learn/trainer.hpp"

#include "scratch.hpp"

namespace {

using namespace ffr;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return test::scratch_dir("compare", name); }

EnvSettings small_task(const std::string& name) {
  EnvSettings s;
  s.task.name = name;
  s.task.modules = 6;
  s.episode.t_max = 40;
  return s;
}

TEST(Compare, MissingPoliciesAreAllNamed) {
  const fs::path dir = scratch("missing");
  CompareOptions o;
  o.methods = {"appo", "ippo1"};
  o.policies = dir.string();
  o.seeds = {1, 2};
  try {
    run_compare({small_task("r2t")}, o, false);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    for (const char* run : {"appo-r2t-s1", "appo-r2t-s2", "ippo1-r2t-s1", "ippo1-r2t-s2"}) {
      EXPECT_NE(m.find(run), std::string::npos) << m;
    }
  }
}

TEST(Compare, UnknownMethodIsAnError) {
  CompareOptions o;
  o.methods = {"ppo9"};
  EXPECT_THROW(run_compare({small_task("r2t")}, o, false), Error);
}

TEST(Compare, PolicyRowsPoolEpisodesOverSeeds) {
  const fs::path dir = scratch("rows");
  for (const std::uint64_t seed : {1, 2}) {
    RunSettings s;
    s.env = small_task("r2t");
    s.learn.algo = "ippo1";
    s.learn.worlds = 2;
    s.learn.env_threads = 1;
    const std::string run = policy_dir(dir.string(), "ippo1", "r2t", seed);
    fs::create_directories(run);
    Trainer t(s, seed, run);
    t.iterate();
    t.save_checkpoint();
  }
  CompareOptions o;
  o.methods = {"ippo1"};
  o.policies = dir.string();
  o.seeds = {1, 2};
  o.episodes = 3;
  o.planner = false;
  const std::vector<CompareRow> rows = run_compare({small_task("r2t")}, o, false);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].method, "ippo1");
  EXPECT_EQ(rows[0].summary.episodes, 6);
  EXPECT_EQ(rows[0].summary.seeds, 2);
  EXPECT_TRUE(std::isfinite(rows[0].summary.congruence.mean));
  const std::string csv = compare_csv(rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "task,method,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,seeds,planning_cpu_seconds,makespan,solved");
  EXPECT_NE(csv.find("r2t,ippo1,"), std::string::npos);
}

TEST(Compare, PlannerRowSolvesR2tWithoutConflict) {
  EnvSettings s;
  s.task.name = "r2t";
  CompareOptions o;
  o.planner_episodes = 2;
  const std::vector<CompareRow> rows = run_compare({s}, o, false);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].method, "planner:rrtstar");
  EXPECT_EQ(rows[0].solved, 2);
  EXPECT_GE(rows[0].summary.congruence.mean, 95.0);
  EXPECT_EQ(rows[0].summary.conflict_rate.mean, 0.0);
  EXPECT_GT(rows[0].planning_cpu_seconds, 0.0);
  EXPECT_GT(rows[0].makespan, 0.0);
  const std::string md = compare_markdown(rows);
  EXPECT_NE(md.find("| r2t | planner:rrtstar |"), std::string::npos) << md;
}

}  // namespace
