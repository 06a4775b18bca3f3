#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "env/controller.hpp"
#include "env/env.hpp"
#include "env/invariants.hpp"
#include "env/rng.hpp"
#include "env/shapes.hpp"
#include "env/task.hpp"
#include "env/world.hpp"

namespace ffr {
namespace {

Configuration config(std::vector<Vec2> positions, std::vector<int> parents) {
  Configuration c;
  c.name = "hand";
  c.positions = std::move(positions);
  c.parents = std::move(parents);
  return c;
}

EnvSettings long_run_settings() {
  EnvSettings s;
  s.episode.termination = TerminationMode::fixed;
  s.episode.fixed_steps = 500;  // restart from the (dense) start shape every 500 steps
  s.episode.t_max = 500;
  return s;
}

using Links = RandomLinkDriver::Links;

/// play_checked as a test: a violation is a failure that names the step.
void expect_invariants(Env& env, Controller& controller, long steps, std::uint64_t seed, InvariantRecord& record,
                  const std::string& name) {
  EXPECT_TRUE(ffr::play_checked(env, controller, steps, seed, record, name)) << record.violation;
}

void run_random(const std::string& start_shape, int n, long steps, Links mode, std::uint64_t seed,
                InvariantRecord& worst) {
  const std::string target_shape = start_shape == "triangle" ? "rectangle" : "triangle";
  auto task = std::make_shared<Task>(make_task(start_shape + "->" + target_shape, make_builtin_shape(start_shape, n),
                                               make_builtin_shape(target_shape, n), true));
  Env env(task, long_run_settings());
  RandomLinkDriver controller(mode, seed);
  expect_invariants(env, controller, steps, seed, worst, start_shape + " N=" + std::to_string(n));
}

void report(const char* what, const InvariantRecord& w) {
  std::printf("[ physics  ] %s: %ld steps, min centre distance %.4f, max latched distance %.4f, "
              "max speed %.7f, latched fraction %.2f\n",
              what, w.states, w.min_distance, w.max_latch, w.max_speed,
              w.states == 0 ? 0.0 : static_cast<double>(w.latched) / static_cast<double>(w.states));
}

// 4 x 2 x 11000 + 2 x 6000 = 100 000 control steps in all.
constexpr long kStepsPerRun = 11000;

TEST(PhysicsInvariants, RandomActionsOnEveryBuiltinShapeN12) {
  for (const char* shape : {"rectangle", "triangle", "arrow", "phi"}) {
    for (Links mode : {Links::uniform, Links::sticky}) {
      InvariantRecord worst;
      run_random(shape, 12, kStepsPerRun, mode, mode == Links::uniform ? 1 : 2, worst);
      report((std::string(shape) + (mode == Links::uniform ? " uniform" : " sticky")).c_str(), worst);
      EXPECT_EQ(worst.states, kStepsPerRun + 1) << shape;
      // The runs exercised latching: modules spent a good share of the time latched.
      EXPECT_GT(worst.latched, worst.states) << shape;
      EXPECT_GT(worst.episodes, 0) << shape;
    }
  }
}

TEST(PhysicsInvariants, RandomActionsN20) {
  for (Links mode : {Links::uniform, Links::sticky}) {
    InvariantRecord worst;
    run_random("phi", 20, 6000, mode, 3, worst);
    report(mode == Links::uniform ? "phi N=20 uniform" : "phi N=20 sticky", worst);
    EXPECT_EQ(worst.states, 6001);
  }
}

TEST(PhysicsInvariants, RandomControllerKeepsInvariants) {
  // The toolkit's own RandomController, through Env::step, on a named task.
  EnvSettings settings = long_run_settings();
  settings.task.name = "r2phi";
  auto task = std::make_shared<Task>(make_task(settings.task, settings.world.radius));
  Env env(task, settings);
  RandomController controller;
  InvariantRecord worst;
  expect_invariants(env, controller, 1000, 17, worst, "r2phi random");
  EXPECT_EQ(worst.states, 1001);
}

TEST(PhysicsInvariants, ModulesThatLetGoStillCollide) {
  // Regression: a module that releases its parent and drives straight into it must be
  // stopped by the contact, not pass through (Box2D only finds the pair again once a
  // proxy leaves its fat AABB unless the release re-touches it).
  EnvSettings settings = long_run_settings();
  settings.task.jitter = 0.0;
  const Configuration pair = config({{0, 0}, {1, 0}}, {kNoParent, 0});
  auto task = std::make_shared<Task>(make_task("pair", pair, pair, false));
  Env env(task, settings);
  env.reset(1);
  // One step latched first: the pair must have been through a Box2D step with the joint
  // (which filters out their contact) for the bug to show.
  env.step(std::vector<float>(6, 0.0f));
  std::vector<float> actions{0.0f, 0.0f, 0.0f, -1.0f, 0.0f, -1.0f};  // 1 lets go, pushes into 0
  double closest = 1e9;
  for (int t = 0; t < 20; ++t) {
    env.step(actions);
    actions[5] = 0.0f;
    closest = std::min(closest, (env.positions()[0] - env.positions()[1]).norm());
  }
  EXPECT_EQ(env.parents()[1], kNoParent);
  EXPECT_GE(closest, 1.0 - 0.02);
  EXPECT_LT(env.positions()[1].x(), 1.0);  // 1 drives and pushes 0 ahead of it
  EXPECT_GT(env.positions()[1].x(), env.positions()[0].x() + 0.98);
}

// ---- Motors ----

/// A single free module at the origin in a world whose control step is one substep of
/// the default size (0.1 s / 4), so the speed can be read every 0.025 s.
TEST(Motors, FreeModuleReachesVmaxInAboutPointTwoSeconds) {
  WorldSettings w;
  const double h = w.dt / w.substeps;
  w.dt = h;
  w.substeps = 1;
  World world(w, config({{0, 0}}, {kNoParent}));
  world.set_motor(0, 1.0, 0.0);
  std::vector<ConflictEvent> none;
  double reached = -1;
  std::vector<double> speed;
  for (int k = 1; k <= 20; ++k) {
    world.step(k, 1e9, none);
    speed.push_back(world.velocity(0).norm());
    if (reached < 0 && speed.back() >= 0.99 * w.v_max) reached = k * h;
  }
  // From rest under sigma = (1, 0): SPEC "reaches v_max in about 0.2 s". With the default
  // damping and F_max the discrete speed is 0.54 at 0.1 s, 0.98 at 0.2 s and capped at 0.225 s.
  EXPECT_GE(reached, 0.15);
  EXPECT_LE(reached, 0.25);
  EXPECT_GT(speed[3], 0.4);   // 0.1 s
  EXPECT_LT(speed[3], 0.7);
  EXPECT_GT(speed[7], 0.9);   // 0.2 s
  EXPECT_NEAR(speed[11], w.v_max, 1e-6);  // 0.3 s: held at the cap
  EXPECT_NEAR(speed[19], w.v_max, 1e-6);
  // The speed rises monotonically and the motion is along the force.
  for (std::size_t k = 1; k < speed.size(); ++k) EXPECT_GE(speed[k], speed[k - 1] - 1e-7);
  EXPECT_NEAR(world.velocity(0).y(), 0.0, 1e-9);
  EXPECT_GT(world.position(0).x(), 0.0);
}

TEST(Motors, SameThroughEnvControlSteps) {
  EnvSettings settings = long_run_settings();
  settings.task.jitter = 0.0;
  const Configuration one = config({{0, 0}}, {kNoParent});
  const Configuration goal = config({{10, 0}}, {kNoParent});
  auto task = std::make_shared<Task>(make_task("one", one, goal, false));
  Env env(task, settings);
  env.reset(1);
  const std::vector<float> full{1.0f, 0.0f, 0.0f};
  env.step(full);  // 0.1 s
  const double at_01 = env.velocities()[0].norm();
  env.step(full);  // 0.2 s
  const double at_02 = env.velocities()[0].norm();
  env.step(full);  // 0.3 s
  EXPECT_GT(at_01, 0.4);
  EXPECT_LT(at_01, 0.7);
  EXPECT_GT(at_02, 0.9);
  EXPECT_NEAR(env.velocities()[0].norm(), 1.0, 1e-6);
  // With the motor off the ground damping brings it to rest (no drift).
  const std::vector<float> off{0.0f, 0.0f, 0.0f};
  for (int t = 0; t < 40; ++t) env.step(off);
  EXPECT_LT(env.velocities()[0].norm(), 1e-3);
}

TEST(Motors, CommandsAreClippedToUnitBox) {
  WorldSettings w;
  World a(w, config({{0, 0}}, {kNoParent}));
  World b(w, config({{0, 0}}, {kNoParent}));
  a.set_motor(0, 5.0, -3.0);
  b.set_motor(0, 1.0, -1.0);
  std::vector<ConflictEvent> none;
  a.step(1, 1e9, none);
  b.step(1, 1e9, none);
  EXPECT_EQ(a.velocity(0), b.velocity(0));
}

// ---- Freeform latch ----

TEST(Latch, ChildDrivenTangentiallySlidesAroundItsParent) {
  // Child 1 latched to 0 on its right; each step it pushes at full force perpendicular to
  // the line from its parent (counter-clockwise). The parent idles.
  EnvSettings settings = long_run_settings();
  settings.task.jitter = 0.0;
  const Configuration pair = config({{0, 0}, {1, 0}}, {kNoParent, 0});
  auto task = std::make_shared<Task>(make_task("pair", pair, pair, false));
  Env env(task, settings);
  env.reset(1);
  const auto angle = [&] {
    const Vec2 d = env.positions()[1] - env.positions()[0];
    return std::atan2(d.y(), d.x());
  };
  std::vector<float> actions(6, 0.0f);
  double unwrapped = angle(), previous = angle();
  double min_d = 1e9, max_d = 0;
  for (int t = 0; t < 30; ++t) {
    const Vec2 d = (env.positions()[1] - env.positions()[0]).normalized();
    actions[3] = static_cast<float>(-d.y());
    actions[4] = static_cast<float>(d.x());
    env.step(actions);
    const double a = angle();
    double delta = a - previous;
    if (delta > std::numbers::pi) delta -= 2 * std::numbers::pi;
    if (delta < -std::numbers::pi) delta += 2 * std::numbers::pi;
    EXPECT_GT(delta, 0.0) << "step " << t;  // always counter-clockwise
    unwrapped += delta;
    previous = a;
    const double dist = (env.positions()[1] - env.positions()[0]).norm();
    min_d = std::min(min_d, dist);
    max_d = std::max(max_d, dist);
  }
  EXPECT_EQ(env.parents()[1], 0);
  // 3 s at up to v_max, the line between them 1 long: well over a quarter turn. The parent
  // is tugged round the other way, so the relative speed is at most 2 v_max: under 6 rad.
  EXPECT_GT(unwrapped, std::numbers::pi / 2);
  EXPECT_LT(unwrapped, 6.0);
  // It stays on the shell: between 2r and 2r + c_tol/2 (the joint's limits).
  EXPECT_GE(min_d, 1.0 - 0.01);
  EXPECT_LE(max_d, 1.0 + 0.025 + 0.01);
  // The parent moves much less than the child's path.
  EXPECT_LT(env.positions()[0].norm(), 1.0);
}

TEST(Latch, ChildPullingRadiallyDragsItsParent) {
  EnvSettings settings = long_run_settings();
  settings.task.jitter = 0.0;
  const Configuration pair = config({{0, 0}, {1, 0}}, {kNoParent, 0});
  auto task = std::make_shared<Task>(make_task("pair", pair, pair, false));
  Env env(task, settings);
  env.reset(1);
  const std::vector<float> pull{0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f};
  for (int t = 0; t < 20; ++t) env.step(pull);
  // Both moved +x together, the joint at its maximum length.
  EXPECT_GT(env.positions()[0].x(), 0.3);
  EXPECT_NEAR((env.positions()[1] - env.positions()[0]).norm(), 1.025, 0.01);
  EXPECT_NEAR(env.positions()[0].y(), 0.0, 1e-6);
}

TEST(Latch, LatchNeedsContact) {
  // 1 and 2 both hang on 0; they are 1.73 apart, far beyond 2r + c_tol.
  EnvSettings settings = long_run_settings();
  settings.task.jitter = 0.0;
  const double h = std::numbers::sqrt3 / 2.0;
  const Configuration c = config({{0, 0}, {1, 0}, {-0.5, h}}, {kNoParent, 0, 0});
  auto task = std::make_shared<Task>(make_task("three", c, c, false));
  Env env(task, settings);
  env.reset(1);
  // Module 1 tries to switch: the only other module, 2, is 1.73 away: nothing changes.
  std::vector<float> actions(9, 0.0f);
  actions[5] = 1.0f;
  env.step(actions);
  EXPECT_EQ(env.parents()[1], 0);
  EXPECT_FALSE(env.touching(1, 2));
  EXPECT_TRUE(env.touching(0, 2));
}

}  // namespace
}  // namespace ffr
