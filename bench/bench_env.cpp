// Environment step cost against a raw Box2D loop of the same world, batched agent-steps/s
// at 1 and 2 threads, and the cost of a reset, where the task family random draws its
// shapes and solves its assignment. docs/benchmarks.md has the figures and the command.
#include <benchmark/benchmark.h>
#include <box2d/box2d.h>

#include <memory>
#include <numbers>
#include <vector>

#include "env/batch_env.hpp"
#include "env/env.hpp"
#include "env/shapes.hpp"
#include "env/task.hpp"

namespace {

using namespace ffr;

/// Settings for steady-state stepping: no resets, no link changes and no latch breaks, so
/// every step has the start's N - 1 latches present, as the raw loop's joints are.
EnvSettings steady_settings() {
  EnvSettings s;
  s.faults.latch_break_force = 0.0;  // the default (bounce) breaks latches under random motor forces
  s.episode.t_max = 1 << 30;
  s.episode.termination = TerminationMode::fixed;
  s.episode.fixed_steps = 1 << 30;
  s.task.jitter = 0.0;  // the raw loop starts from the exact lattice too
  return s;
}

std::shared_ptr<const Task> rectangle_to_triangle(int n) {
  return std::make_shared<const Task>(
      make_task("r2t", make_builtin_shape("rectangle", n), make_builtin_shape("triangle", n), true));
}

/// Random motor commands, link commands on hold; a fixed cycle of them so that drawing
/// random numbers is not part of what is measured.
std::vector<std::vector<float>> motor_actions(int agents, int count) {
  Rng rng(7);
  std::vector<std::vector<float>> all(count, std::vector<float>(static_cast<std::size_t>(agents) * 3));
  for (auto& a : all) {
    for (int i = 0; i < agents; ++i) {
      a[3 * i] = static_cast<float>(uniform(rng, -1, 1));
      a[3 * i + 1] = static_cast<float>(uniform(rng, -1, 1));
      a[3 * i + 2] = 0.0f;
    }
  }
  return all;
}

void raw_box2d(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const EnvSettings s = steady_settings();
  const auto& w = s.world;
  const Configuration start = make_builtin_shape("rectangle", n);
  b2World world(b2Vec2(0, 0));
  world.SetAllowSleeping(false);
  std::vector<b2Body*> bodies;
  b2CircleShape disk;
  disk.m_radius = static_cast<float>(w.radius);
  b2FixtureDef fixture;
  fixture.shape = &disk;
  fixture.density = static_cast<float>(w.mass / (std::numbers::pi * w.radius * w.radius));
  for (int i = 0; i < n; ++i) {
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.fixedRotation = true;
    def.linearDamping = static_cast<float>(w.linear_damping);
    def.position.Set(static_cast<float>(start.positions[i].x()), static_cast<float>(start.positions[i].y()));
    bodies.push_back(world.CreateBody(&def));
    bodies.back()->CreateFixture(&fixture);
  }
  for (int i = 0; i < n; ++i) {
    if (start.parents[i] < 0) continue;
    b2DistanceJointDef def;
    def.bodyA = bodies[i];
    def.bodyB = bodies[start.parents[i]];
    def.minLength = def.length = static_cast<float>(2 * w.radius);
    def.maxLength = static_cast<float>(2 * w.radius + w.c_tol / 2);
    world.CreateJoint(&def);
  }
  const auto actions = motor_actions(n, 256);
  const float h = static_cast<float>(w.dt / w.substeps);
  const float f = static_cast<float>(w.f_max), v_max = static_cast<float>(w.v_max);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& a = actions[k++ % actions.size()];
    for (int sub = 0; sub < w.substeps; ++sub) {
      for (int i = 0; i < n; ++i) bodies[i]->ApplyForceToCenter(b2Vec2(f * a[3 * i], f * a[3 * i + 1]), false);
      world.Step(h, w.velocity_iterations, w.position_iterations);
      for (b2Body* b : bodies) {
        const b2Vec2 v = b->GetLinearVelocity();
        if (v.Length() > v_max) b->SetLinearVelocity((v_max / v.Length()) * v);
      }
    }
  }
  state.counters["agent_steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * n,
                                                       benchmark::Counter::kIsRate);
}

void env_step(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Env env(rectangle_to_triangle(n), steady_settings());
  const auto actions = motor_actions(n, 256);
  std::size_t k = 0;
  for (auto _ : state) env.step(actions[k++ % actions.size()]);
  state.counters["agent_steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * n,
                                                       benchmark::Counter::kIsRate);
  state.counters["latches"] = static_cast<double>(env.links().edge_count());
}

void batch_step(benchmark::State& state) {
  const int n = 20, worlds = 64;
  const int threads = static_cast<int>(state.range(0));
  BatchEnv batch(rectangle_to_triangle(n), steady_settings(), worlds, threads, 1);
  const auto actions = motor_actions(batch.agents(), 64);
  std::size_t k = 0;
  for (auto _ : state) batch.step(actions[k++ % actions.size()]);
  state.counters["agent_steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * batch.agents(),
                                                       benchmark::Counter::kIsRate);
}

/// A reset of r2t (random:0) against one of the family random (random:1), which draws two
/// shapes and solves the assignment per episode; a new seed each time.
void env_reset(benchmark::State& state) {
  EnvSettings settings;
  settings.task.name = state.range(0) == 1 ? "random" : "r2t";
  settings.task.modules = static_cast<int>(state.range(1));
  Env env(std::make_shared<const Task>(make_task(settings.task, settings.world.radius)), settings);
  std::uint64_t seed = 0;
  for (auto _ : state) env.reset(++seed);
}

}  // namespace

BENCHMARK(raw_box2d)->Arg(12)->Arg(20)->Arg(64)->Unit(benchmark::kMicrosecond);
BENCHMARK(env_step)->Arg(12)->Arg(20)->Arg(64)->Unit(benchmark::kMicrosecond);
BENCHMARK(batch_step)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(env_reset)->ArgsProduct({{0, 1}, {12, 20, 64}})->ArgNames({"random", "N"})->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
