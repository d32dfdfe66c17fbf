// Where the swing foot can land: the reach of the first adaptable footstep
// (walk/swing_reach.h) that IsmpcProblem intersects with that footstep's
// kinematic box, and the earliest touch-down the step timing adaptation may
// choose. Not part of [IS-MPC]: the paper's constraints on a footstep are the
// kinematic box d_a around the previous foot and, through [TIMING], the step
// durations [T_min, T_max]; neither bounds how fast the swing foot moves, so
// on the LIP a footstep could be moved anywhere inside d_a in any time left.
//
// Let j = layout.first_adaptable() (slot 0), j − 1 its previous foot (the
// stance foot in single support; the foot that becomes the stance foot in
// double support), R = R(θ_{j−1}), and, by the double-support convention of
// walk/footstep_plan.h, foot j touches down at the end of the single support
// of foot j − 1:
//
//   t_td(j) = t_j − f (t_j − t_{j−1}),   f = double_support_fraction.
//
// The swing foot is a double integrator per axis of the stance frame with
// |v| ≤ V, |a| ≤ A (walk::SwingLimits). Footstep j can be at rest at p at
// t_td(j) iff Rᵀp lies in the reach box
//
//   Rᵀ p_sw + ReachAtRest(Rᵀ v_sw, τ),
//
// with, by what is known at t_k:
//  * measured: single support and the plant reports the swing foot of
//    footstep j (PlantState::swing.active, target_step = j): p_sw, v_sw its
//    position and velocity, τ = t_td(j) − t_k;
//  * from rest: before the foot lifts off (double support), or in single
//    support when the plant does not model the swing foot (swing inactive,
//    the LIP plant): the foot at rest at footstep j − 2's position (where it
//    lifts off), τ = the single-support duration (1 − 2f)(t_j − t_{j−1}).
// The box is in the kinematic rows' coordinates (Rᵀ p_f^j, ismpc_problem.h).
//
// The earliest touch-down (the timing adaptation's bound): the foot needs
// τ_reach = TimeToRest(Rᵀ(p_j − p_sw), Rᵀ v_sw) to be at rest at the planned
// p_j, so t_td(j) ≥ t_k + τ_reach (measured) or (1 − 2f)(t_j − t_{j−1}) ≥
// τ_reach from rest at lift-off. Through t_td(j) the bound is one on t_j.
#ifndef STEPLAB_ISMPC_STEP_REACH_H_
#define STEPLAB_ISMPC_STEP_REACH_H_

#include <Eigen/Dense>

#include "ismpc/horizon.h"
#include "control/controller.h"
#include "walk/footstep_plan.h"
#include "walk/swing_reach.h"

namespace steplab::ismpc {

// The reach box of slot 0 in the coordinates Rᵀp [m], or inactive (no limit).
struct StepReach {
  bool active = false;
  bool measured = false;  // from the plant's swing foot (else from rest at lift-off)
  int step = -1;          // plan index of the footstep (first adaptable)
  double tau_s = 0;       // time left to move the foot
  Eigen::Vector2d lo_m = Eigen::Vector2d::Zero(), hi_m = Eigen::Vector2d::Zero();
};

// t_td(j) = t_j − f (t_j − t_{j−1}) (j ≥ 1).
double TouchDownTime(const walk::FootstepPlan& plan, int j);

// The reach box of the layout's first adaptable footstep at t_k (inactive
// when there is none). No allocation.
StepReach FirstStepReach(const HorizonLayout& layout, const walk::FootstepPlan& plan,
                         const sim::SwingFootState& swing, double t_k_s,
                         const walk::SwingLimits& limits);

// The earliest impact time t_j of footstep j (j ≥ 2) that leaves the swing
// foot the time it needs to be at rest at the plan's position of footstep j
// by t_td(j): measured (swing.active, swing.target_step = j) or from rest
// at footstep j − 2 (above). −inf when j is out of range.
double EarliestReachableImpact(const walk::FootstepPlan& plan, int j,
                               const sim::SwingFootState& swing, double t_k_s,
                               const walk::SwingLimits& limits);

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_STEP_REACH_H_
