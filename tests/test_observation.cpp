#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "env/env.hpp"
#include "core/error.hpp"
#include "env/observation.hpp"
#include "env/shapes.hpp"
#include "env/task.hpp"

namespace ffr {
namespace {

// Module 0 at the origin, latched to 1; 2 is latched to 0; 0's target parent is 4.
//   1 at (1, 0)      distance 1
//   2 at (0, 2)      distance 2
//   3 at (-2.5, 0)   distance 2.5
//   4 at (5, 0)      distance 5, beyond d = 3
//   5 at (0, -2.9)   distance 2.9
struct HandState {
  std::vector<Vec2> positions{{0, 0}, {1, 0}, {0, 2}, {-2.5, 0}, {5, 0}, {0, -2.9}};
  std::vector<Vec2> velocities{{0.1, -0.2}, {0.5, 0}, {0, 0}, {0, 0.3}, {0, 0}, {-1, 0}};
  std::vector<int> parents{1, kNoParent, 0, kNoParent, 3, 4};
  std::vector<Vec2> goals{{0.1, 0.2}, {1, 0}, {3, 3}, {-2.5, 0.3}, {5, 0}, {0, 0}};
  std::vector<int> target_parents{4, kNoParent, 1, 2, kNoParent, 4};
  std::vector<float> coordination{0.25f, -0.5f, 0, 0, 0, 0.75f};

  SensedState view() const { return {positions, velocities, parents, goals, target_parents, coordination}; }
};

std::vector<float> observe(const HandState& h, const ObservationSettings& s, double tau = 0.25) {
  std::vector<float> out(h.positions.size() * observation_size(s), -7.0f);  // garbage to be overwritten
  write_observations(h.view(), s, tau, out);
  return out;
}

TEST(Observation, SizeIsOwnBlockPlusKSlots) {
  ObservationSettings s;
  EXPECT_EQ(observation_size(s), 13 + 8 * 8);
  s.neighbours = 2;
  EXPECT_EQ(observation_size(s), 13 + 2 * 8);
  s.neighbours = 0;
  EXPECT_EQ(observation_size(s), 13);
}

TEST(Observation, OwnBlock) {
  const HandState h;
  const ObservationSettings s;
  const std::vector<float> out = observe(h, s);
  const float* o = out.data();  // module 0
  EXPECT_FLOAT_EQ(o[obs::kGoal], 0.1f);
  EXPECT_FLOAT_EQ(o[obs::kGoal + 1], 0.2f);
  EXPECT_FLOAT_EQ(o[obs::kVelocity], 0.1f);
  EXPECT_FLOAT_EQ(o[obs::kVelocity + 1], -0.2f);
  EXPECT_FLOAT_EQ(o[obs::kCoordination], 0.25f);
  EXPECT_EQ(o[obs::kLatched], 1.0f);
  EXPECT_FLOAT_EQ(o[obs::kParent], 1.0f);  // parent 1 at (1, 0)
  EXPECT_FLOAT_EQ(o[obs::kParent + 1], 0.0f);
  // Target parent 4 is 5 away, beyond d = 3: vector and flag are zero.
  EXPECT_EQ(o[obs::kTargetParent], 0.0f);
  EXPECT_EQ(o[obs::kTargetParent + 1], 0.0f);
  EXPECT_EQ(o[obs::kTargetParentNear], 0.0f);
  EXPECT_EQ(o[obs::kParentIsTarget], 0.0f);
  EXPECT_EQ(o[obs::kAtTarget], 1.0f);  // |(0.1, 0.2)| = 0.224 <= tau

  const int size = observation_size(s);
  const float* o1 = out.data() + size;  // module 1: free, root slot, on its goal
  EXPECT_EQ(o1[obs::kLatched], 0.0f);
  EXPECT_EQ(o1[obs::kParent], 0.0f);
  EXPECT_EQ(o1[obs::kParent + 1], 0.0f);
  EXPECT_EQ(o1[obs::kTargetParentNear], 0.0f);
  EXPECT_EQ(o1[obs::kParentIsTarget], 1.0f);  // free and meant to be free
  EXPECT_EQ(o1[obs::kAtTarget], 1.0f);
  EXPECT_FLOAT_EQ(o1[obs::kCoordination], -0.5f);

  const float* o2 = out.data() + 2 * size;  // module 2: target parent 1 at distance sqrt(5)
  EXPECT_FLOAT_EQ(o2[obs::kTargetParent], 1.0f);
  EXPECT_FLOAT_EQ(o2[obs::kTargetParent + 1], -2.0f);
  EXPECT_EQ(o2[obs::kTargetParentNear], 1.0f);
  EXPECT_EQ(o2[obs::kParentIsTarget], 0.0f);  // latched to 0, not 1
  EXPECT_EQ(o2[obs::kAtTarget], 0.0f);
  EXPECT_FLOAT_EQ(o2[obs::kParent], 0.0f);
  EXPECT_FLOAT_EQ(o2[obs::kParent + 1], -2.0f);

  const float* o3 = out.data() + 3 * size;  // module 3: 0.3 from its goal, target parent 2
  EXPECT_EQ(o3[obs::kAtTarget], 0.0f);
  EXPECT_EQ(o3[obs::kTargetParentNear], 0.0f);  // |(2.5, 2)| = 3.2 > 3
  EXPECT_EQ(o3[obs::kTargetParent], 0.0f);

  const float* o5 = out.data() + 5 * size;  // module 5: latched to its target parent 4
  EXPECT_EQ(o5[obs::kParentIsTarget], 1.0f);
  EXPECT_EQ(o5[obs::kTargetParentNear], 0.0f);  // 4 is |(5, 2.9)| = 5.78 away
  EXPECT_FLOAT_EQ(o5[obs::kParent], 5.0f);      // the parent vector is not limited to d
  EXPECT_FLOAT_EQ(o5[obs::kParent + 1], 2.9f);
}

// The hand state's latches: 0 -> 1, 2 -> 0, 4 -> 3, 5 -> 4.
TEST(Observation, LatchStrainEntriesFollowTheNeighbourSlots) {
  const HandState h;
  ObservationSettings s;
  s.neighbours = 2;
  s.latch_strain = true;
  ASSERT_EQ(observation_size(s), 13 + 2 * 8 + 2);
  const std::vector<double> strain{0.4, 0.9, 1.7, 0.0, 0.2, 0.3};  // 1 and 3 are free: ignored
  std::vector<float> out(h.positions.size() * observation_size(s), -7.0f);
  SensedState state = h.view();
  state.latch_strain = strain;
  write_observations(state, s, 0.25, out);
  const auto at = [&](int module, int entry) { return out[module * observation_size(s) + 13 + 16 + entry]; };
  EXPECT_FLOAT_EQ(at(0, obs::kStrainOwn), 0.4f);
  EXPECT_FLOAT_EQ(at(0, obs::kStrainChildren), 1.0f) << "2's latch read 1.7: it gave way, the sensor saturates";
  EXPECT_EQ(at(1, obs::kStrainOwn), 0.0f) << "free";
  EXPECT_FLOAT_EQ(at(1, obs::kStrainChildren), 0.4f);
  EXPECT_FLOAT_EQ(at(2, obs::kStrainOwn), 1.0f);
  EXPECT_EQ(at(2, obs::kStrainChildren), 0.0f) << "nothing holds onto 2";
  EXPECT_FLOAT_EQ(at(3, obs::kStrainChildren), 0.2f);
  EXPECT_FLOAT_EQ(at(4, obs::kStrainOwn), 0.2f);
  EXPECT_FLOAT_EQ(at(4, obs::kStrainChildren), 0.3f);

  // The rest of the vector is the one without the strains.
  ObservationSettings plain = s;
  plain.latch_strain = false;
  const std::vector<float> without = observe(h, plain);
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < observation_size(plain); ++k) {
      EXPECT_EQ(out[i * observation_size(s) + k], without[i * observation_size(plain) + k]) << i << " " << k;
    }
  }
}

TEST(Observation, EnvReportsTheStrainOfALatchPulledApart) {
  EnvSettings settings;
  settings.task.name = "r2t";
  settings.observation.latch_strain = true;
  auto task = std::make_shared<Task>(make_task(settings.task, settings.world.radius));
  Env env(task, settings);
  env.reset(2);
  const int n = env.size();
  const int size = env.observation_size();
  const int offset = strain_offset(settings.observation);
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(env.observations()[i * size + offset + obs::kStrainOwn], 0.0f) << "no step yet";
  }
  // Every module drives along +x except module `child`, which drives along -x: its latch is
  // pulled apart, and its parent reads the same strain among the latches on it.
  int child = -1;
  for (int i = 0; i < n && child < 0; ++i) child = env.parents()[i] >= 0 ? i : -1;
  ASSERT_GE(child, 0);
  const int parent = env.parents()[child];
  std::vector<float> actions(3 * n, 0.0f);
  for (int i = 0; i < n; ++i) actions[3 * i] = i == child ? -1.0f : 1.0f;
  env.step(actions);
  const float own = env.observations()[child * size + offset + obs::kStrainOwn];
  ASSERT_EQ(env.parents()[child], parent) << "the latch held through the first step";
  EXPECT_GT(own, 0.5f) << "full motor force against the rest pulls it near F_break";
  EXPECT_LE(own, 1.0f);
  EXPECT_GE(env.observations()[parent * size + offset + obs::kStrainChildren], own);
  settings.faults.latch_break_force = 0;  // latches that never break carry no strain reading
  Env unbreakable(task, settings);
  unbreakable.reset(2);
  unbreakable.step(actions);
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(unbreakable.observations()[i * size + offset + obs::kStrainOwn], 0.0f);
    EXPECT_EQ(unbreakable.observations()[i * size + offset + obs::kStrainChildren], 0.0f);
  }
}

TEST(Observation, TargetParentExactlyAtSensingRadiusIsSeen) {
  HandState h;
  h.positions[4] = {3, 0};
  const std::vector<float> out = observe(h, ObservationSettings{});
  EXPECT_EQ(out[obs::kTargetParentNear], 1.0f);
  EXPECT_FLOAT_EQ(out[obs::kTargetParent], 3.0f);
}

TEST(Observation, NeighbourSlotsNearestFirstWithinD) {
  const HandState h;
  const ObservationSettings s;  // K = 8, d = 3
  const std::vector<float> out = observe(h, s);
  const auto slot = [&](int k) { return out.data() + obs::kOwnSize + k * obs::kNeighbourSize; };
  // Module 0 sees 1 (1), 2 (2), 3 (2.5), 5 (2.9); 4 is out of range.
  const std::vector<Vec2> expected_rel{{1, 0}, {0, 2}, {-2.5, 0}, {0, -2.9}};
  const std::vector<Vec2> expected_vel{{0.4, 0.2}, {-0.1, 0.2}, {-0.1, 0.5}, {-1.1, 0.2}};
  for (int k = 0; k < 4; ++k) {
    EXPECT_FLOAT_EQ(slot(k)[0], static_cast<float>(expected_rel[k].x())) << "slot " << k;
    EXPECT_FLOAT_EQ(slot(k)[1], static_cast<float>(expected_rel[k].y())) << "slot " << k;
    EXPECT_FLOAT_EQ(slot(k)[2], static_cast<float>(expected_vel[k].x())) << "slot " << k;
    EXPECT_FLOAT_EQ(slot(k)[3], static_cast<float>(expected_vel[k].y())) << "slot " << k;
    EXPECT_EQ(slot(k)[7], 1.0f) << "slot " << k;
  }
  // Flags: slot 0 is module 1 (my parent), slot 1 is module 2 (my child).
  EXPECT_EQ(slot(0)[4], 1.0f);
  EXPECT_EQ(slot(0)[5], 0.0f);
  EXPECT_EQ(slot(0)[6], 0.0f);
  EXPECT_EQ(slot(1)[4], 0.0f);
  EXPECT_EQ(slot(1)[5], 1.0f);
  EXPECT_EQ(slot(1)[6], 0.0f);
  for (int k = 2; k < 4; ++k) {
    EXPECT_EQ(slot(k)[4], 0.0f);
    EXPECT_EQ(slot(k)[5], 0.0f);
    EXPECT_EQ(slot(k)[6], 0.0f);
  }
  // Empty slots are all zeros.
  for (int k = 4; k < 8; ++k) {
    for (int c = 0; c < obs::kNeighbourSize; ++c) EXPECT_EQ(slot(k)[c], 0.0f) << "slot " << k << " field " << c;
  }
}

TEST(Observation, TargetParentFlagInNeighbourSlot) {
  const HandState h;
  const ObservationSettings s;
  const std::vector<float> out = observe(h, s);
  const int size = observation_size(s);
  // Module 2 at (0, 2): neighbours 0 (2), 1 (sqrt 5 = 2.236); its target parent is 1, its
  // parent is 0. 3 is |(-2.5, -2)| = 3.2 away, 5 is 4.9 away.
  const float* row = out.data() + 2 * size;
  const float* s0 = row + obs::kOwnSize;
  const float* s1 = s0 + obs::kNeighbourSize;
  EXPECT_FLOAT_EQ(s0[1], -2.0f);  // module 0
  EXPECT_EQ(s0[4], 1.0f);         // is my parent
  EXPECT_EQ(s0[6], 0.0f);
  EXPECT_FLOAT_EQ(s1[0], 1.0f);   // module 1
  EXPECT_FLOAT_EQ(s1[1], -2.0f);
  EXPECT_EQ(s1[4], 0.0f);
  EXPECT_EQ(s1[5], 0.0f);
  EXPECT_EQ(s1[6], 1.0f);  // is my target parent
  EXPECT_EQ(s1[7], 1.0f);
  EXPECT_EQ(s1[obs::kNeighbourSize + 7], 0.0f);  // only two present
}

TEST(Observation, AtMostKNeighbours) {
  const HandState h;
  ObservationSettings s;
  s.neighbours = 2;
  const std::vector<float> out = observe(h, s);
  ASSERT_EQ(out.size(), 6u * observation_size(s));
  // Module 0 keeps its two nearest: 1 then 2.
  const float* s0 = out.data() + obs::kOwnSize;
  const float* s1 = s0 + obs::kNeighbourSize;
  EXPECT_FLOAT_EQ(s0[0], 1.0f);
  EXPECT_FLOAT_EQ(s1[1], 2.0f);
  EXPECT_EQ(s0[7], 1.0f);
  EXPECT_EQ(s1[7], 1.0f);
  // The next row starts right after: module 1's own block.
  EXPECT_FLOAT_EQ(out[observation_size(s) + obs::kVelocity], 0.5f);

  // K = 0 leaves only the own block.
  s.neighbours = 0;
  const std::vector<float> own = observe(h, s);
  EXPECT_EQ(own.size(), 6u * obs::kOwnSize);
  EXPECT_FLOAT_EQ(own[obs::kGoal + 1], 0.2f);
}

TEST(Observation, NearestFirstWhateverTheIndexOrder) {
  // Five modules at distances 2.8, 0.5, 1.5, 2.1, 1.0 from module 0 and K = 3: slots hold
  // modules 2, 5, 3 in that order (0.5, 1.0, 1.5), whatever order they are scanned in.
  HandState h;
  h.positions = {{0, 0}, {2.8, 0}, {0, 0.5}, {-1.5, 0}, {0, -2.1}, {1, 0}};
  ObservationSettings s;
  s.neighbours = 3;
  const std::vector<float> out = observe(h, s);
  const float* slot = out.data() + obs::kOwnSize;
  EXPECT_FLOAT_EQ(slot[1], 0.5f);
  EXPECT_FLOAT_EQ(slot[obs::kNeighbourSize], 1.0f);
  EXPECT_FLOAT_EQ(slot[2 * obs::kNeighbourSize], -1.5f);
}

TEST(Observation, EnvObservationsAndCoordinationInput) {
  EnvSettings settings;
  settings.task.jitter = 0.0;
  auto task = std::make_shared<Task>(make_task(settings.task, settings.world.radius));
  Env env(task, settings);
  env.reset(1);
  const int n = env.size(), size = env.observation_size();
  ASSERT_EQ(size, observation_size(settings.observation));
  ASSERT_EQ(env.observations().size(), static_cast<std::size_t>(n) * size);
  for (int i = 0; i < n; ++i) EXPECT_EQ(env.observations()[i * size + obs::kCoordination], 0.0f);

  std::vector<float> alpha(n);
  for (int i = 0; i < n; ++i) alpha[i] = 0.1f * static_cast<float>(i) - 0.5f;
  env.set_coordination(alpha);
  for (int i = 0; i < n; ++i) EXPECT_EQ(env.observations()[i * size + obs::kCoordination], alpha[i]);
  // The input is kept across steps (it is per episode, set by the learner).
  const std::vector<float> idle(3 * n, 0.0f);
  env.step(idle);
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(env.observations()[i * size + obs::kCoordination], alpha[i]);
    // The rest of the own block reflects the state after the step.
    const Vec2 to_goal = task->goal[i] - env.positions()[i];
    EXPECT_FLOAT_EQ(env.observations()[i * size + obs::kGoal], static_cast<float>(to_goal.x()));
    EXPECT_FLOAT_EQ(env.observations()[i * size + obs::kVelocity + 1], static_cast<float>(env.velocities()[i].y()));
    EXPECT_EQ(env.observations()[i * size + obs::kLatched], env.parents()[i] >= 0 ? 1.0f : 0.0f);
  }
}

TEST(Observation, CoordinationInputOfTheWrongSizeThrows) {
  EnvSettings settings;
  auto task = std::make_shared<Task>(make_task(settings.task, settings.world.radius));
  Env env(task, settings);
  const std::vector<float> too_many(static_cast<std::size_t>(env.size()) + 1, 0.5f);
  const std::vector<float> too_few(static_cast<std::size_t>(env.size()) - 1, 0.5f);
  EXPECT_THROW(env.set_coordination(too_many), Error);
  EXPECT_THROW(env.set_coordination(too_few), Error);
  for (int i = 0; i < env.size(); ++i) {
    EXPECT_EQ(env.observations()[static_cast<std::size_t>(i) * env.observation_size() + obs::kCoordination], 0.0f);
  }
}

TEST(Observation, EnvMatchesWriteObservationsOnItsOwnState) {
  EnvSettings settings;
  settings.task.name = "r2phi";
  auto task = std::make_shared<Task>(make_task(settings.task, settings.world.radius));
  Env env(task, settings);
  env.reset(9);
  const int n = env.size();
  std::vector<float> actions(3 * n);
  for (int i = 0; i < n; ++i) {
    actions[3 * i] = i % 2 == 0 ? 0.5f : -0.5f;
    actions[3 * i + 1] = 0.25f;
    actions[3 * i + 2] = 0.0f;
  }
  for (int t = 0; t < 5; ++t) env.step(actions);
  const std::vector<Vec2> positions(env.positions().begin(), env.positions().end());
  const std::vector<Vec2> velocities(env.velocities().begin(), env.velocities().end());
  const std::vector<float> zeros(n, 0.0f);
  const SensedState state{positions, velocities, env.parents(), task->goal, task->target_parent, zeros};
  std::vector<float> expected(static_cast<std::size_t>(n) * env.observation_size());
  write_observations(state, settings.observation, settings.episode.tau, expected);
  ASSERT_EQ(expected.size(), env.observations().size());
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_EQ(env.observations()[k], expected[k]) << k;
}

TEST(Observation, BoundsHoldOnTheHandStateAndAlongNoisyEpisodes) {
  ObservationSettings s;
  s.sensing_radius = 2.9;  // not a float: float(d) is the bound
  s.latch_strain = true;
  const ObservationBounds b = observation_bounds(s);
  ASSERT_EQ(b.low.size(), static_cast<std::size_t>(observation_size(s)));
  int unbounded = 0;
  for (std::size_t k = 0; k < b.low.size(); ++k) unbounded += std::isinf(b.low[k]) ? 1 : 0;
  EXPECT_EQ(unbounded, 6 + 2 * s.neighbours) << "goal, velocity, parent vector and each slot's relative velocity";
  EXPECT_EQ(b.high[obs::kTargetParent], static_cast<float>(s.sensing_radius));
  EXPECT_EQ(b.low[obs::kOwnSize + obs::kSlotPosition + 1], -static_cast<float>(s.sensing_radius));
  EXPECT_EQ(b.high[obs::kOwnSize + obs::kNeighbourSize + obs::kSlotPresent], 1.0f);
  EXPECT_EQ(b.low[strain_offset(s) + obs::kStrainChildren], 0.0f);
  EXPECT_EQ(b.high[strain_offset(s) + obs::kStrainOwn], 1.0f);

  const auto within = [&](std::span<const float> rows, const std::string& where) {
    const std::size_t size = b.low.size();
    for (std::size_t k = 0; k < rows.size(); ++k) {
      ASSERT_GE(rows[k], b.low[k % size]) << where << " entry " << k % size;
      ASSERT_LE(rows[k], b.high[k % size]) << where << " entry " << k % size;
    }
  };
  HandState h;
  h.positions[5] = {0, -2.9};  // exactly at d
  within(observe(h, s), "hand state");

  EnvSettings settings;
  settings.task.name = "r2phi";
  settings.observation = s;
  settings.faults.sensor_noise = 0.1;
  auto task = std::make_shared<Task>(make_task(settings.task, settings.world.radius));
  Env env(task, settings);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> action(-1.0f, 1.0f);
  std::vector<float> actions(3 * static_cast<std::size_t>(env.size()));
  env.reset(4);
  within(env.observations(), "reset");
  for (int t = 0; t < 60; ++t) {
    for (float& a : actions) a = action(rng);
    env.step(actions);
    within(env.observations(), "step " + std::to_string(t));
  }
}

}  // namespace
}  // namespace ffr
