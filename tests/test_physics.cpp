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
#include "env/rng.hpp"
#include "env/shapes.hpp"
#include "env/task.hpp"
#include "env/world.hpp"

namespace ffr {
namespace {

// Tolerance on interpenetration of two modules (centre distance >= 2r - kOverlapTol).
// Box2D resolves contacts softly (linear slop 0.005, Baumgarte 0.2, 3 position iterations),
// so crowds pushed by several motors at once compress their contacts a little. Measured:
// over the 10^5 random steps below (uniform and "sticky" link actions, N = 12 and 20) the
// deepest overlap is 0.048; over 10^6 steps with other seeds it was 0.051, the per-step
// worst overlap falling about tenfold per extra 0.01 (0.03-0.04: 1115 steps, 0.04-0.05:
// 138, 0.05-0.06: 1). 0.07 is therefore safe against a change of trajectories (another
// compiler or the sanitizer build) while still catching real failures: before the
// broad-phase fix in World::release, modules that had just let go of each other passed
// through one another by up to 0.25.
constexpr double kOverlapTol = 0.07;
// Speeds are clamped in single precision after every substep.
constexpr double kSpeedEps = 1e-5;

Configuration config(std::vector<Vec2> positions, std::vector<int> parents) {
  Configuration c;
  c.name = "hand";
  c.positions = std::move(positions);
  c.parents = std::move(parents);
  return c;
}

EnvSettings long_run_settings() {
  EnvSettings s;
  s.episode.termination = "fixed";
  s.episode.fixed_steps = 500;  // restart from the (dense) start shape every 500 steps
  s.episode.t_max = 500;
  return s;
}

/// Worst values seen while checking the invariants.
struct Worst {
  double min_distance = 1e9;    ///< over all pairs
  double max_latch = 0;         ///< centre distance of latched pairs
  double max_speed = 0;
  long steps = 0;
  long latched_steps = 0;       ///< module-steps spent latched
};

/// Checks every invariant of SPEC §1 on the state after a step; returns false (after
/// reporting) on the first violation so that a broken run does not flood the log.
bool check_invariants(const Env& env, Worst& worst, const std::string& where) {
  const int n = env.size();
  const auto& w = env.settings().world;
  const auto p = env.positions();
  const auto v = env.velocities();
  const auto parents = env.parents();
  for (int i = 0; i < n; ++i) {
    if (!p[i].allFinite() || !v[i].allFinite()) {
      ADD_FAILURE() << where << ": module " << i << " has a non-finite state";
      return false;
    }
    const double speed = v[i].norm();
    worst.max_speed = std::max(worst.max_speed, speed);
    if (speed > w.v_max + kSpeedEps) {
      ADD_FAILURE() << where << ": module " << i << " moves at " << speed;
      return false;
    }
    const int parent = parents[i];
    if (parent < kNoParent || parent >= n || parent == i) {
      ADD_FAILURE() << where << ": module " << i << " has parent " << parent;
      return false;
    }
    if (parent >= 0) {
      ++worst.latched_steps;
      // One connector each: a latched pair is one edge, never latched both ways.
      if (parents[parent] == i) {
        ADD_FAILURE() << where << ": modules " << i << " and " << parent << " are each other's parent";
        return false;
      }
      const double d = (p[i] - p[parent]).norm();
      worst.max_latch = std::max(worst.max_latch, d);
      if (d > 2 * w.radius + w.c_tol) {
        ADD_FAILURE() << where << ": latched pair " << i << "-" << parent << " is " << d << " apart";
        return false;
      }
    }
    for (int j = i + 1; j < n; ++j) {
      const double d = (p[i] - p[j]).norm();
      worst.min_distance = std::min(worst.min_distance, d);
      if (d < 2 * w.radius - kOverlapTol) {
        ADD_FAILURE() << where << ": modules " << i << " and " << j << " overlap, centre distance " << d;
        return false;
      }
    }
  }
  // The link graph is exactly the parent pointers (each row of delta has at most one 1).
  if (!(env.links() == LinkGraph::from_parents(parents))) {
    ADD_FAILURE() << where << ": link graph does not match the parents";
    return false;
  }
  ++worst.steps;
  return true;
}

/// Link actions: uniform on [-1, 1] (latch, hold and release about equally often, so the
/// topology churns), or "sticky" (latch 10 %, release 2 %), which grows large latched
/// structures that modules drag around and squeeze.
enum class LinkMode { uniform, sticky };

/// Random actions from the controller's own stream, so that a run depends only on its seed.
class RandomLinkController final : public Controller {
 public:
  RandomLinkController(LinkMode mode, std::uint64_t seed) : mode_(mode), rng_(mix_seed(seed)) {}
  void act(const Env& env, std::span<float> actions) override {
    for (int i = 0; i < env.size(); ++i) {
      actions[3 * i] = static_cast<float>(uniform(rng_, -1.0, 1.0));
      actions[3 * i + 1] = static_cast<float>(uniform(rng_, -1.0, 1.0));
      if (mode_ == LinkMode::uniform) {
        actions[3 * i + 2] = static_cast<float>(uniform(rng_, -1.0, 1.0));
      } else {
        const double u = uniform(rng_, 0.0, 1.0);
        actions[3 * i + 2] = u < 0.10 ? 1.0f : u < 0.12 ? -1.0f : 0.0f;
      }
    }
  }

 private:
  LinkMode mode_;
  Rng rng_;
};

/// Plays `steps` control steps of `controller`, episode e reset with episode_seed(seed, 0, e),
/// checking the invariants at every reset and after every step; stops at the first violation.
void play_checked(Env& env, Controller& controller, long steps, std::uint64_t seed, Worst& worst,
                  const std::string& name) {
  std::vector<float> actions(static_cast<std::size_t>(env.size()) * Env::kActionSize);
  std::uint64_t episode = 0;
  const auto begin = [&] {
    const std::uint64_t s = episode_seed(seed, 0, episode);
    env.reset(s);
    controller.begin_episode(env, s);
  };
  begin();
  if (!check_invariants(env, worst, name + " at reset")) return;
  for (long t = 0; t < steps; ++t) {
    controller.act(env, actions);
    env.step(actions);
    if (!check_invariants(env, worst, name + " step " + std::to_string(t))) return;
    if (env.done()) {
      ++episode;
      begin();
    }
  }
}

void run_random(const std::string& start_shape, int n, long steps, LinkMode mode, std::uint64_t seed,
                Worst& worst) {
  const std::string target_shape = start_shape == "triangle" ? "rectangle" : "triangle";
  auto task = std::make_shared<Task>(make_task(start_shape + "->" + target_shape, make_builtin_shape(start_shape, n),
                                               make_builtin_shape(target_shape, n), true));
  Env env(task, long_run_settings());
  RandomLinkController controller(mode, seed);
  play_checked(env, controller, steps, seed, worst, start_shape + " N=" + std::to_string(n));
}

void report(const char* what, const Worst& w) {
  std::printf("[ physics  ] %s: %ld steps, min centre distance %.4f, max latched distance %.4f, "
              "max speed %.7f, latched fraction %.2f\n",
              what, w.steps, w.min_distance, w.max_latch, w.max_speed,
              w.steps == 0 ? 0.0 : static_cast<double>(w.latched_steps) / static_cast<double>(w.steps));
}

// 4 x 2 x 11000 + 2 x 6000 = 100 000 control steps in all.
constexpr long kStepsPerRun = 11000;

TEST(PhysicsInvariants, RandomActionsOnEveryBuiltinShapeN12) {
  for (const char* shape : {"rectangle", "triangle", "arrow", "phi"}) {
    for (LinkMode mode : {LinkMode::uniform, LinkMode::sticky}) {
      Worst worst;
      run_random(shape, 12, kStepsPerRun, mode, mode == LinkMode::uniform ? 1 : 2, worst);
      report((std::string(shape) + (mode == LinkMode::uniform ? " uniform" : " sticky")).c_str(), worst);
      EXPECT_EQ(worst.steps, kStepsPerRun + 1) << shape;
      // The runs exercised latching: modules spent a good share of the time latched.
      EXPECT_GT(worst.latched_steps, worst.steps) << shape;
    }
  }
}

TEST(PhysicsInvariants, RandomActionsN20) {
  for (LinkMode mode : {LinkMode::uniform, LinkMode::sticky}) {
    Worst worst;
    run_random("phi", 20, 6000, mode, 3, worst);
    report(mode == LinkMode::uniform ? "phi N=20 uniform" : "phi N=20 sticky", worst);
    EXPECT_EQ(worst.steps, 6001);
  }
}

TEST(PhysicsInvariants, RandomControllerKeepsInvariants) {
  // The toolkit's own RandomController, through Env::step, on a named task.
  EnvSettings settings = long_run_settings();
  settings.task.name = "r2phi";
  auto task = std::make_shared<Task>(make_task(settings.task, settings.world.radius));
  Env env(task, settings);
  RandomController controller;
  Worst worst;
  play_checked(env, controller, 1000, 17, worst, "r2phi random");
  EXPECT_EQ(worst.steps, 1001);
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
