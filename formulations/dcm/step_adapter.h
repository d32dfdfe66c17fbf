// The step adapter QP (seed §2.3, Eqs. 12–24; [ADAPT] Shafiee et al. 2019;
// Khadiv et al. 2016; formulations.md §3), written over the modelling layer
// and solved every control tick in single support by any model::Solver.
//
// Variables, in the stance foot's frame (origin at its centre, x along its
// yaw), blocks
//   "next_step_zmp"  r_T ∈ R²  the next footstep's ZMP (the centre of foot k+1)
//   "dcm_offset"     γ_T ∈ R²  ξ_T − r_T, the DCM offset at the next impact
//   "sigma"          σ = e^{ωT}, T the time left until the next impact
// Problem:
//   min  α₁‖r_T − r_T,nom‖² + α₂‖γ_T − γ_nom‖² + α₃(σ − e^{ωT_nom})²   (Eq. 22)
//        (α₁, α₂ may differ per axis: H = diag(α₁x, α₁y, α₂x, α₂y, α₃))
//   s.t. r_T + γ_T + (m − ξ₀) σ = m                 "dcm_eos_identity" (Eq. 21)
//        r_lo ≤ r_T ≤ r_hi                           "kinematic_box"    (Eq. 24)
//        σ_lo ≤ σ ≤ σ_hi                             "step_timing"      (Eq. 24)
// with ξ₀ the measured DCM and m the mean ZMP of the remaining single support:
//  * AdapterForm::kMeanZmp (the seed's Eq. 21): the ZMP moves exponentially
//    (Eq. 12) from r₁, the VRP applied now, to r₂, the ZMP planned at the end
//    of single support (the stance foot centre); m = (r₁ + r₂)/2.
//  * AdapterForm::kConstantZmp (Khadiv et al.): the ZMP stays at r₀ = r₂,
//    m = r₀ (the special case r₁ = r₂ = r₀).
//
// Kinematic region [r_lo, r_hi] (seed Table 2: d_a,x, d_a,y):
//  * KinematicRegion::kStance (default; IS-MPC's "kinematic" rows): the
//    d_a,x × d_a,y box centred at (0, ±ℓ) in the stance frame, i.e.
//    |r_T − (0, ±ℓ)| ≤ d_a/2 per axis, +ℓ when the next foot is a left one.
//  * KinematicRegion::kNominal (the seed's words, "maximum allowed distances
//    from the nominal quantities"): |r_T − r_T,nom| ≤ h per axis.
//
// Timing window, with e = t − t_k the time since the stance foot landed and
// f the double-support fraction: T_hi = T_max − e, T_lo = max(T_min − e,
// f·e/(1−f)); the second term keeps the next impact's double support,
// f·(e + T), from starting in the past. If T_lo > T_hi (the step has been
// stretched to T_max) the window is the single point T = T_lo, the earliest
// allowed landing, exceeding T_max as little as possible (window_empty).
//
// Swing reach (settings.swing_reach; walk/swing_reach.h; not in the papers,
// whose only limits are the box and T_min, T_max). Touch-down is the end of
// single support, t + (1−f)T − f·e, so the swing has τ(T) = (1−f)T − f·e
// from the measured swing foot (position p, velocity v). Without a
// measurement the foot is taken to have lifted off at rest from footstep
// k−1 (p, v = 0) at the start of single support, t_k + f(e + T): then
// τ(T) = (1−2f)(e + T). In both cases τ(T) = a·T + b.
//  (a) r_T is also inside the reach box of the foot at the latest allowed
//      touch-down, τ(T_hi) (ReachAtRest); where on an axis the reach box and
//      the kinematic region do not meet, r_T is fixed at the reach box's end
//      nearest the region (physics wins; reach_overrides_kinematic).
//  (b) the touch-down is never earlier than the foot can be there at rest:
//      T ≥ T_req(r_T) = (TimeToRest(r_T − p, v) − b)/a. T_req depends on the
//      solution, so: solve, and while T < T_req(r_T) raise σ_lo to e^{ωT_req}
//      and solve again (at most max_reach_solves solves). By (a), T_req ≤
//      T_hi unless the foot cannot stop by T_hi; then σ_hi is raised too.
//
// The bounds are rows, not variable bounds, so that the per-tick update is
// allocation-free (LinearConstraint::mutable_lower/upper).
//
// User terms: problem() may take more linear constraints and quadratic costs
// over the three blocks (step_block(), offset_block(), sigma_block(): stance
// frame, [m], [m] and σ = e^{ωT} [-], T [s] the time left until the next
// impact, so T ≥ T₀ is σ ≥ e^{ωT₀}) or over blocks of the user's own, added
// once after construction; their values are updated between Update and
// SolveUpdated (DcmController::SetTickHook does that every tick). The swing
// reach's re-solves of a tick keep them as they are.
//
// Outputs: the next footstep r_T, its end-of-step DCM ξ^eos = r_T + γ_T, and
// the next impact t + ln(σ)/ω (world frame).
#ifndef STEPLAB_DCM_STEP_ADAPTER_H_
#define STEPLAB_DCM_STEP_ADAPTER_H_

#include <Eigen/Dense>
#include <memory>
#include <string>

#include "model/problem.h"
#include "model/solution.h"
#include "model/solver.h"
#include "walk/footstep_plan.h"
#include "walk/swing_reach.h"

namespace steplab::dcm {

enum class AdapterForm { kMeanZmp, kConstantZmp };
const char* ToString(AdapterForm form);  // "mean_zmp" | "constant_zmp"
// Throws std::invalid_argument for any other name.
AdapterForm ParseAdapterForm(const std::string& name);

enum class KinematicRegion { kStance, kNominal };
const char* ToString(KinematicRegion region);  // "stance" | "nominal"
// Throws std::invalid_argument for any other name.
KinematicRegion ParseKinematicRegion(const std::string& name);

struct StepAdapterSettings {
  // H = diag(α₁, α₂, α₃) of seed Eq. 23, per axis of the stance frame.
  Eigen::Vector2d weight_step = Eigen::Vector2d(100.0, 100.0);    // α₁ [1/m²]
  Eigen::Vector2d weight_offset = Eigen::Vector2d(500.0, 500.0);  // α₂ [1/m²]
  double weight_timing = 0.01;                                    // α₃ [-]
  KinematicRegion kinematic_region = KinematicRegion::kStance;
  // kStance: the robot's ℓ and (d_a,x, d_a,y), the box's full sizes [m].
  double ell_m = 0.2;
  Eigen::Vector2d stance_box_m = Eigen::Vector2d(0.5, 0.05);
  // kNominal: h, |r_T − r_T,nom| ≤ h per axis of the stance frame [m] (the
  // seed's d_a,x, d_a,y: "the maximum allowed distances from the nominal
  // quantities").
  Eigen::Vector2d kinematic_half_box_m = Eigen::Vector2d(0.5, 0.05);
  double t_min_s = 0.2;   // shortest step, impact to impact
  double t_max_s = 0.65;  // longest step
  AdapterForm form = AdapterForm::kMeanZmp;
  // Reachable touch-down (above); false: the seed's adapter.
  bool swing_reach = true;
  walk::SwingLimits swing_limits;  // the robot's (walk::SwingLimitsOf)
  int max_reach_solves = 6;        // solves per tick with swing_reach (≥ 1)
};

// Throws std::invalid_argument naming the field (prefixed by `where`) when a
// weight is not finite and > 0, h, ℓ or the stance box are negative or not
// finite, not 0 < t_min < t_max, the swing limits are not finite and > 0,
// or max_reach_solves < 1.
void ValidateStepAdapterSettings(const StepAdapterSettings& settings,
                                 const std::string& where = "step adapter");

// The data of one tick (world frame).
struct StepAdapterInput {
  walk::Footstep stance;  // the stance foot k (t_impact_s = t_k)
  double t_s = 0;         // now
  double double_support_fraction = 0.2;
  Eigen::Vector2d current_vrp = Eigen::Vector2d::Zero();        // r₁ [m]
  Eigen::Vector2d end_of_ss_zmp = Eigen::Vector2d::Zero();      // r₂ (= r₀) [m]
  Eigen::Vector2d dcm = Eigen::Vector2d::Zero();                // ξ₀ measured [m]
  Eigen::Vector2d next_step_nominal = Eigen::Vector2d::Zero();  // r_T,nom [m]
  Eigen::Vector2d dcm_eos_nominal = Eigen::Vector2d::Zero();    // ξ^eos_nom [m]
  double next_impact_nominal_s = 0;                             // t + T_nom
  // The swing foot (swing_reach): measured (sim::SwingFootState, world), or
  // else swing_position is footstep k−1's position and velocity is ignored.
  bool swing_measured = false;
  Eigen::Vector2d swing_position = Eigen::Vector2d::Zero();  // [m]
  Eigen::Vector2d swing_velocity = Eigen::Vector2d::Zero();  // [m/s]
};

struct StepAdapterResult {
  model::SolveStatus status = model::SolveStatus::kNotSolved;
  const char* solver_status = "";
  double solve_time_s = 0;                               // wall time of solver->Solve
  Eigen::Vector2d next_step = Eigen::Vector2d::Zero();   // r_T [m], world
  Eigen::Vector2d dcm_offset = Eigen::Vector2d::Zero();  // γ_T [m], world axes
  Eigen::Vector2d dcm_eos = Eigen::Vector2d::Zero();     // r_T + γ_T [m], world
  double sigma = 1;
  double remaining_time_s = 0;          // ln(σ)/ω
  double next_impact_s = 0;             // t + ln(σ)/ω
  double sigma_min = 1, sigma_max = 1;  // the window of the last solve
  bool window_empty = false;            // T_lo > T_hi: T = T_lo (beyond T_max)
  // Swing reach (zero / false without swing_reach):
  int solves = 0;                          // QP solves this tick
  bool reach_raised_timing = false;        // σ_lo was raised by (b)
  bool reach_overrides_kinematic = false;  // (a): reach box and region disjoint
  double swing_time_s = 0;                 // τ(T), the swing's time until touch-down
  double swing_needed_s = 0;               // TimeToRest(r_T − p, v)
  double reach_shortfall_s = 0;            // max(0, T_req − T) after the last solve
};

class StepAdapter {
 public:
  // Builds the problem's structure once. Throws std::invalid_argument for bad
  // settings, ω not finite and > 0, or a null solver, or a solver that does
  // not support QPs.
  StepAdapter(double omega, const StepAdapterSettings& settings,
              std::unique_ptr<model::Solver> solver);

  // Writes this tick's values into the problem (no allocation) and solves:
  // Update, then SolveUpdated. A failed solve is reported in the result's
  // status; the outputs then hold whatever the solver returned and must not
  // be used (the controller falls back, dcm_controller.h). Throws
  // std::invalid_argument for a non-finite input.
  const StepAdapterResult& Solve(const StepAdapterInput& input);

  // Only updates the problem's values for the first solve (Solve does this
  // first).
  void Update(const StepAdapterInput& input);
  // Solves the problem as Update (and whoever wrote into problem() since)
  // left it, with the swing reach's re-solves. No allocation with a native
  // QP back-end.
  const StepAdapterResult& SolveUpdated();

  // With swing_reach, after Update: max(0, T_req(r) − T) [s] for a next
  // footstep at r [m, world] landing at next_impact_s (T = next_impact − t),
  // with this tick's swing foot; 0 without swing_reach.
  double ReachShortfall(const Eigen::Vector2d& next_step, double next_impact_s) const;

  // The QP, e.g. to add user terms (above). Its own terms are steplab's:
  // their values are rewritten every tick.
  model::Problem& problem() { return problem_; }
  const model::Problem& problem() const { return problem_; }
  // The blocks, in the stance frame of the tick: r_T [m] (2), γ_T [m] (2),
  // σ = e^{ωT} [-] (1).
  model::BlockId step_block() const { return step_block_; }
  model::BlockId offset_block() const { return offset_block_; }
  model::BlockId sigma_block() const { return sigma_block_; }
  // The stance frame of the last Update: its origin (the stance foot's
  // centre) [m] and rotation (stance frame → world), both world.
  const Eigen::Vector2d& stance_origin() const { return origin_; }
  const Eigen::Matrix2d& stance_rotation() const { return rotation_; }
  // A world point [m] in the stance frame of the last Update [m].
  Eigen::Vector2d ToStanceFrame(const Eigen::Vector2d& world) const {
    return rotation_.transpose() * (world - origin_);
  }
  const model::Solution& solution() const { return solution_; }
  const StepAdapterResult& result() const { return result_; }
  const StepAdapterSettings& settings() const { return settings_; }
  const model::Solver& solver() const { return *solver_; }
  double omega() const { return omega_; }

 private:
  // Solves once and reads the outputs into result_.
  void SolveOnce();
  // TimeToRest of this tick's swing foot to a footstep at r [m, world].
  double SwingTimeNeeded(const Eigen::Vector2d& next_step) const;

  double omega_;
  StepAdapterSettings settings_;
  std::unique_ptr<model::Solver> solver_;
  model::Problem problem_;
  model::BlockId step_block_, offset_block_, sigma_block_;
  model::QuadraticCost* cost_ = nullptr;
  model::LinearConstraint* identity_ = nullptr;
  model::LinearConstraint* box_ = nullptr;
  model::LinearConstraint* timing_ = nullptr;
  int sigma_value_index_[2] = {-1, -1};  // σ's coefficients in identity_'s CSC values
  Eigen::Matrix2d rotation_ = Eigen::Matrix2d::Identity();  // stance frame → world
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double t_s_ = 0;
  // Swing reach of this tick, stance frame: τ(T) = reach_a_·T + reach_b_.
  Eigen::Vector2d swing_p_ = Eigen::Vector2d::Zero(), swing_v_ = Eigen::Vector2d::Zero();
  double reach_a_ = 0, reach_b_ = 0;
  model::Solution solution_;
  StepAdapterResult result_;
};

}  // namespace steplab::dcm

#endif  // STEPLAB_DCM_STEP_ADAPTER_H_
