// Scheduling and the NLopt refinement on the r2t, N = 12 plan: the list schedule is valid,
// parallel and deterministic; the refinement keeps the scheduler's trajectories whenever
// NLopt's answer (limit reached, roundoff limited, rejected arguments) breaks a constraint.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "plan/planner.hpp"
#include "plan/scheduler.hpp"
#include "plan/trajectory_optimizer.hpp"

namespace ffr {
namespace {

class PlanSchedule : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    env_ = new EnvSettings();
    task_ = new Task(make_task(env_->task, env_->world.radius));
    PlanSettings settings;
    settings.optimizer.name = "none";
    plan_ = new PlanResult(plan_task(*task_, *env_, settings));
  }
  static void TearDownTestSuite() {
    delete plan_;
    delete task_;
    delete env_;
  }
  static const Schedule& scheduled() { return *plan_->schedule; }
  static void expect_same_timing(const Schedule& a, const Schedule& b) {
    ASSERT_EQ(a.legs.size(), b.legs.size());
    for (std::size_t k = 0; k < a.legs.size(); ++k) {
      EXPECT_EQ(a.legs[k].start, b.legs[k].start) << "leg " << k;
      EXPECT_EQ(a.legs[k].duration, b.legs[k].duration) << "leg " << k;
    }
  }

  static EnvSettings* env_;
  static Task* task_;
  static PlanResult* plan_;
};

EnvSettings* PlanSchedule::env_ = nullptr;
Task* PlanSchedule::task_ = nullptr;
PlanResult* PlanSchedule::plan_ = nullptr;

TEST_F(PlanSchedule, ListScheduleIsValidAndParallel) {
  ASSERT_EQ(plan_->status, PlanStatus::solved) << plan_->reason;
  EXPECT_EQ(find_violation(scheduled(), *task_, PlanSettings{}.schedule), std::nullopt);
  double sequential = 0;
  for (const Leg& leg : scheduled().legs) sequential += leg.duration;
  EXPECT_LT(scheduled().makespan(), 0.6 * sequential);
}

TEST_F(PlanSchedule, PlanningIsDeterministicForASeed) {
  PlanSettings settings;
  settings.optimizer.name = "none";
  const PlanResult again = plan_task(*task_, *env_, settings);
  expect_same_timing(*again.schedule, scheduled());
  for (std::size_t k = 0; k < scheduled().legs.size(); ++k) {
    EXPECT_EQ(again.schedule->legs[k].move.path, scheduled().legs[k].move.path);
  }
}

TEST_F(PlanSchedule, ACandidateBreakingSeparationIsNotTrustedWhateverNloptSays) {
  Schedule all_at_once = scheduled();
  for (Leg& leg : all_at_once.legs) leg.start = all_at_once.shift_duration;
  all_at_once.index_modules(task_->size());
  for (const char* status : {"ROUNDOFF_LIMITED", "MAXEVAL_REACHED", "XTOL_REACHED"}) {
    const Refinement r = accept_or_keep(scheduled(), all_at_once, status, *task_, PlanSettings{}.schedule);
    EXPECT_FALSE(r.accepted) << status;
    EXPECT_EQ(r.status, status);
    EXPECT_NE(r.reason.find("kept the scheduler's trajectories"), std::string::npos) << r.reason;
    expect_same_timing(r.schedule, scheduled());
  }
}

TEST_F(PlanSchedule, AnInfeasiblyTightMakespanOrANonFiniteAnswerIsRejected) {
  Schedule tight = scheduled();
  for (Leg& leg : tight.legs) leg.duration = leg.nominal_duration * 0.5;  // faster than v_max allows
  tight.index_modules(task_->size());
  const Refinement fast = accept_or_keep(scheduled(), tight, "MAXEVAL_REACHED", *task_, PlanSettings{}.schedule);
  EXPECT_FALSE(fast.accepted);
  expect_same_timing(fast.schedule, scheduled());

  Schedule broken = scheduled();
  broken.legs.front().start = std::numeric_limits<double>::quiet_NaN();
  const Refinement nan = accept_or_keep(scheduled(), broken, "ROUNDOFF_LIMITED", *task_, PlanSettings{}.schedule);
  EXPECT_FALSE(nan.accepted);
  EXPECT_NE(nan.reason.find("non-finite"), std::string::npos) << nan.reason;
}

TEST_F(PlanSchedule, OneEvaluationLeavesAValidSchedule) {
  PlanSettings settings;
  settings.optimizer.maxeval = 1;
  const Refinement r = refine_schedule(scheduled(), *task_, settings);
  EXPECT_EQ(r.evaluations, 1);
  EXPECT_EQ(find_violation(r.schedule, *task_, settings.schedule), std::nullopt);
  if (!r.accepted) expect_same_timing(r.schedule, scheduled());
  EXPECT_LE(r.schedule.makespan(), scheduled().makespan());
}

TEST_F(PlanSchedule, AnAlgorithmWithoutConstraintsIsReportedAndTheScheduleKept) {
  PlanSettings settings;
  settings.optimizer.algorithm = "LD_LBFGS";  // takes no inequality constraints: NLopt refuses
  const Refinement r = refine_schedule(scheduled(), *task_, settings);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.status.find("INVALID_ARGS"), std::string::npos) << r.status;
  expect_same_timing(r.schedule, scheduled());
}

TEST_F(PlanSchedule, TheDefaultRefinementNeverLengthensOrBreaksTheSchedule) {
  const Refinement r = refine_schedule(scheduled(), *task_, PlanSettings{});
  EXPECT_EQ(find_violation(r.schedule, *task_, PlanSettings{}.schedule), std::nullopt);
  EXPECT_LE(r.schedule.makespan(), scheduled().makespan());
}

}  // namespace
}  // namespace ffr
