// Planning CPU time per task and module count, and the executed plans' figures over ten
// seeds (planner seed s and episode seed s for s = 1..10). docs/planning.md has the
// figures and the command.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "plan/execution.hpp"
#include "plan/planner.hpp"

namespace {

using namespace ffr;

constexpr const char* kTasks[] = {"r2t", "r2a", "r2phi"};

EnvSettings task_settings(int task, int modules) {
  EnvSettings env;
  env.task.name = kTasks[task];
  env.task.modules = modules;
  return env;
}

/// plan_task alone, planner seed 1.
void BM_PlanTask(benchmark::State& state) {
  const EnvSettings env = task_settings(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const Task task = make_task(env.task, env.world.radius);
  const PlanSettings settings;
  PlanResult plan;
  for (auto _ : state) {
    plan = plan_task(task, env, settings);
    benchmark::DoNotOptimize(plan);
  }
  state.SetLabel(std::string(kTasks[state.range(0)]) + " " + std::string(to_string(plan.status)) + " " + plan.reason);
  state.counters["moves"] = plan.stats.moves;
  state.counters["makespan_s"] = plan.stats.makespan_scheduled;
  state.counters["refined_s"] = plan.stats.makespan_optimized;
}

/// Ten seeds: plan with planner.seed = s, execute one episode with seed s. A seed counts as
/// solved when the plan is solved and its episode reaches MC >= 95 with CR = 0.
void BM_PlanAndExecuteTenSeeds(benchmark::State& state) {
  EnvSettings env = task_settings(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  auto task = std::make_shared<const Task>(make_task(env.task, env.world.radius));
  double mc = 0, cr = 0, cpu = 0, cpu_max = 0, makespan = 0, refined = 0, accepted = 0;
  int solved = 0;
  const int seeds = 10;
  for (auto _ : state) {
    mc = cr = cpu = cpu_max = makespan = refined = accepted = 0;
    solved = 0;
    for (int s = 1; s <= seeds; ++s) {
      PlanSettings settings;
      settings.planner.seed = static_cast<std::uint64_t>(s);
      const PlanResult plan = plan_task(*task, env, settings);
      const EpisodeMetrics m =
          execute_plan(plan, task, planner_episode_settings(env), settings, 1, static_cast<std::uint64_t>(s)).front();
      mc += m.congruence / seeds;
      cr += m.conflict_rate / seeds;
      cpu += plan.stats.planning_cpu_seconds / seeds;
      cpu_max = std::max(cpu_max, plan.stats.planning_cpu_seconds);
      makespan += plan.stats.makespan_scheduled / seeds;
      refined += plan.stats.makespan_optimized / seeds;
      accepted += plan.stats.refinement_accepted ? 1 : 0;
      solved += plan.status == PlanStatus::solved && m.congruence >= 95 && m.conflict_rate == 0 ? 1 : 0;
    }
  }
  state.SetLabel(kTasks[state.range(0)]);
  state.counters["seeds_ok"] = solved;
  state.counters["MC"] = mc;
  state.counters["CR"] = cr;
  state.counters["cpu_s"] = cpu;
  state.counters["cpu_max_s"] = cpu_max;
  state.counters["makespan_s"] = makespan;
  state.counters["refined_s"] = refined;
  state.counters["nlopt_accepted"] = accepted;
}

void task_and_size(benchmark::internal::Benchmark* b) {
  for (int task = 0; task < 3; ++task) {
    for (const int n : {12, 20}) b->Args({task, n});
  }
}

BENCHMARK(BM_PlanTask)->Apply(task_and_size)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_PlanAndExecuteTenSeeds)->Apply(task_and_size)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
