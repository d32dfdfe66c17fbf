// The offline timing optimizers (Ceres, Ipopt over the modelling layer)
// against the greedy plan they start from, and the NLP terms' derivatives.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "footsteps/greedy_search.h"
#include "footsteps/plan_metrics.h"
#include "footsteps/planner.h"
#include "footsteps/timing_nlp.h"
#include "footsteps/timing_problem.h"
#include "model/derivative_checker.h"
#include "model/problem.h"
#include "walk/robot.h"

namespace steplab::footsteps {
namespace {

PlannerSettings Seed() { return DefaultPlannerSettings(walk::RobotPreset("hrp4_seed")); }

struct NamedWalk {
  const char* name;
  WalkRequest walk;
};

std::vector<NamedWalk> Walks() {
  std::vector<NamedWalk> walks;
  WalkRequest w;
  w.goal = {2.0, 0.0};
  w.num_steps = 9;
  walks.push_back({"seed (9 steps along +x)", w});
  w = WalkRequest();
  w.goal = {1.5, 0.8};
  walks.push_back({"turning (goal 1.5, 0.8)", w});
  w = WalkRequest();
  w.goal = {1.0, 0.0};
  walks.push_back({"short straight to the goal", w});
  w = WalkRequest();
  w.start = {0.5, -0.2};
  w.start_yaw_rad = 0.4;
  w.goal = {1.2, 1.4};
  w.t_start_s = 0.7;
  walks.push_back({"sharp left turn", w});
  return walks;
}

TEST(TimingOptimizers, NeverAboveGreedyAndEveryConstraintHolds) {
  for (const NamedWalk& nw : Walks()) {
    FootstepPlanner planner(Seed());
    const PlannerSettings& s = planner.settings();
    const PlanResult greedy = planner.Plan(nw.walk, TimingMethod::kGreedy);
    std::printf("%-28s greedy  cost %.6f (%d steps)\n", nw.name, greedy.cost,
                greedy.plan.size() - 2);
    for (TimingMethod m : {TimingMethod::kCeres, TimingMethod::kIpopt}) {
      const PlanResult r = planner.Plan(nw.walk, m);
      ASSERT_EQ(r.plan.size(), greedy.plan.size()) << nw.name;
      EXPECT_NEAR(r.greedy_cost, greedy.cost, 1e-12);
      EXPECT_LE(r.cost, greedy.cost + 1e-12) << nw.name << " " << ToString(m);
      const ConstraintViolation v = PlanViolation(r.plan, s, r.first_planned);
      EXPECT_LE(v.Largest(), 1e-9) << nw.name << " " << ToString(m);
      EXPECT_LE(r.violation.Largest(), 1e-9) << nw.name << " " << ToString(m);
      for (int j = 0; j < 2; ++j) {  // the initial feet are untouched
        EXPECT_EQ(r.plan.steps[j].position, greedy.plan.steps[j].position);
        EXPECT_EQ(r.plan.steps[j].t_impact_s, greedy.plan.steps[j].t_impact_s);
      }
      if (greedy.reached_goal) {  // closed walks still end at the goal
        const auto& last = r.plan.steps.back();
        EXPECT_NEAR((last.position - greedy.plan.steps.back().position).norm(), 0.0, 1e-9);
      }
      std::printf("%-28s %-6s  cost %.6f  improvement %6.3f %%  violation %.1e  [%s]\n", nw.name,
                  ToString(m), r.cost, 100.0 * (greedy.cost - r.cost) / greedy.cost,
                  r.violation.Largest(), r.status.c_str());
    }
  }
}

TEST(TimingOptimizers, SeedWalkGainsTheDiscretisationAndTurningWalkMore) {
  FootstepPlanner planner(Seed());
  const std::vector<NamedWalk> walks = Walks();
  const PlanResult seed = planner.Plan(walks[0].walk, TimingMethod::kCeres);
  // Straight cruise: every step independently optimal at Δt* = 0.5774 s (the
  // greedy has 0.58 s samples): a tiny but positive gain.
  const double dt_star = std::pow(0.01 / (0.3 * 0.3), 0.25);
  for (int j = 3; j < seed.plan.size(); ++j) {
    EXPECT_NEAR(seed.plan.steps[j].t_impact_s - seed.plan.steps[j - 1].t_impact_s, dt_star, 1e-4);
  }
  EXPECT_GT(seed.greedy_cost - seed.cost, 1e-6);
  const PlanResult turn = planner.Plan(walks[1].walk, TimingMethod::kCeres);
  EXPECT_GT((turn.greedy_cost - turn.cost) / turn.greedy_cost, 0.005);
  const PlanResult ipopt = planner.Plan(walks[1].walk, TimingMethod::kIpopt);
  // Two formulations, one problem: the same optimum.
  EXPECT_NEAR(ipopt.cost, turn.cost, 1e-6);
}

TEST(TimingOptimizers, ReplannedTailIsOptimisedWithTheKeptStepsFixed) {
  FootstepPlanner planner(Seed());
  WalkRequest w;
  w.goal = {1.5, 0.8};
  const PlanResult full = planner.Plan(w, TimingMethod::kGreedy);
  walk::FootstepPlan adapted = full.plan;
  adapted.steps[4].position += Eigen::Vector2d(0.04, 0.02);
  const PlanResult greedy = planner.Replan(adapted, 4, w, TimingMethod::kGreedy);
  const PlanResult ceres = planner.Replan(adapted, 4, w, TimingMethod::kCeres);
  EXPECT_LE(ceres.cost, greedy.cost + 1e-12);
  EXPECT_LE(PlanViolation(ceres.plan, planner.settings(), 5).Largest(), 1e-9);
  for (int j = 0; j <= 4; ++j) EXPECT_EQ(ceres.plan.steps[j].position, adapted.steps[j].position);
}

// The NLP terms: declared patterns complete and derivatives right.
TEST(TimingNlp, DerivativesMatchFiniteDifferences) {
  FootstepPlanner planner(Seed());
  WalkRequest w;
  w.goal = {1.5, 0.8};
  const PlanResult greedy = planner.Plan(w, TimingMethod::kGreedy);
  TimingProblem problem;
  problem.trajectory = &planner.trajectory();
  problem.settings = planner.settings();
  problem.anchor = greedy.plan.steps[1];
  problem.closed = greedy.reached_goal;
  problem.arrival_time_s = planner.trajectory().arrival_time_s();
  Eigen::VectorXd x(greedy.plan.size() - 2);
  for (int j = 2; j < greedy.plan.size(); ++j) {
    problem.feet.push_back(greedy.plan.steps[j].foot);
    // Off the samples (mid-interval), where the interpolant is smooth.
    x[j - 2] = greedy.plan.steps[j].t_impact_s + 0.0037 * ((j % 3) - 1);
  }
  model::Problem nlp;
  std::vector<double> init(x.data(), x.data() + x.size());
  BuildTimingNlp(&problem, init, &nlp);
  const StepCostTerm cost(&problem, 0);
  auto g = model::CheckGradient(cost, x, 1e-5, 1e-7);
  EXPECT_TRUE(g.ok) << g.message;
  auto hc = model::CheckHessian(cost, x, 1e-4, 1e-6);
  EXPECT_TRUE(hc.ok) << hc.message;
  Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(x.size(), -1.0, 2.0);
  for (auto kind : {StepLimitTerm::Kind::kDistanceSquared, StepLimitTerm::Kind::kTurn}) {
    const StepLimitTerm term(&problem, 0, kind);
    auto j = model::CheckJacobian(term, x, 1e-5, 1e-7);
    EXPECT_TRUE(j.ok) << term.name() << ": " << j.message;
    auto h = model::CheckHessian(term, x, lambda, 1e-4, 1e-6);
    EXPECT_TRUE(h.ok) << term.name() << ": " << h.message;
  }
  EXPECT_EQ(nlp.num_variables(), x.size());
  EXPECT_EQ(nlp.nlp_num_rows(), x.size() * 3 + 1);  // durations, distance, turn, arrival
  EXPECT_TRUE(nlp.NlpHasExactHessian());
  EXPECT_NEAR(nlp.NlpObjective(x.data()), problem.Cost(init), 1e-12);
}

}  // namespace
}  // namespace steplab::footsteps

namespace steplab::footsteps {
namespace {

// Limits that bind: the distance and angle limits are active in the optimum,
// so Ceres' penalty and Ipopt's constraints are both exercised.
TEST(TimingOptimizers, ActiveDistanceAndAngleLimitsHoldAndBothAgree) {
  PlannerSettings s = Seed();
  s.d_max_m = 0.262;       // below the unconstrained 0.2655 m step
  s.theta_max_rad = 0.40;  // the first step of the turn wants more
  FootstepPlanner planner(s);
  WalkRequest w;
  w.goal = {1.5, 0.8};
  const PlanResult greedy = planner.Plan(w, TimingMethod::kGreedy);
  const PlanResult ceres = planner.Plan(w, TimingMethod::kCeres);
  const PlanResult ipopt = planner.Plan(w, TimingMethod::kIpopt);
  for (const PlanResult* r : {&ceres, &ipopt}) {
    EXPECT_LE(r->cost, greedy.cost + 1e-12);
    EXPECT_LE(PlanViolation(r->plan, s).Largest(), 1e-9) << ToString(r->method);
  }
  // Some step sits on the distance limit.
  double longest = 0;
  for (int j = 2; j < ipopt.plan.size(); ++j) {
    longest =
        std::max(longest, (ipopt.plan.steps[j].position - ipopt.plan.steps[j - 1].position).norm());
  }
  EXPECT_NEAR(longest, s.d_max_m, 1e-6);
  EXPECT_NEAR(ceres.cost, ipopt.cost, 1e-5);
  std::printf("active limits: greedy %.6f ceres %.6f (violation %.1e) ipopt %.6f (%.1e)\n",
              greedy.cost, ceres.cost, ceres.violation.Largest(), ipopt.cost,
              ipopt.violation.Largest());
}

}  // namespace
}  // namespace steplab::footsteps
