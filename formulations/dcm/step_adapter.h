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
//        r_T,nom − h ≤ r_T ≤ r_T,nom + h             "kinematic_box"    (Eq. 24)
//        e^{ωT_lo} ≤ σ ≤ e^{ωT_hi}                    "step_timing"      (Eq. 24)
// with ξ₀ the measured DCM and m the mean ZMP of the remaining single support:
//  * AdapterForm::kMeanZmp (the seed's Eq. 21): the ZMP moves exponentially
//    (Eq. 12) from r₁, the VRP applied now, to r₂, the ZMP planned at the end
//    of single support (the stance foot centre); m = (r₁ + r₂)/2.
//  * AdapterForm::kConstantZmp (Khadiv et al.): the ZMP stays at r₀ = r₂,
//    m = r₀ (the special case r₁ = r₂ = r₀).
// The bounds are rows, not variable bounds, so that the per-tick update is
// allocation-free (LinearConstraint::mutable_lower/upper). Timing window, with
// e = t − t_k the time since the stance foot landed and f the double-support
// fraction: T_hi = T_max − e, T_lo = max(T_min − e, f·e/(1−f)); the second
// term keeps the next impact's double support, f·(e + T), from starting in the
// past. If T_lo > T_hi the timing is fixed at the nominal T (flagged).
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

namespace steplab::dcm {

enum class AdapterForm { kMeanZmp, kConstantZmp };
const char* ToString(AdapterForm form);  // "mean_zmp" | "constant_zmp"
// Throws std::invalid_argument for any other name.
AdapterForm ParseAdapterForm(const std::string& name);

struct StepAdapterSettings {
  // H = diag(α₁, α₂, α₃) of seed Eq. 23, per axis of the stance frame.
  Eigen::Vector2d weight_step = Eigen::Vector2d(100.0, 100.0);    // α₁ [1/m²]
  Eigen::Vector2d weight_offset = Eigen::Vector2d(500.0, 500.0);  // α₂ [1/m²]
  double weight_timing = 0.01;                                    // α₃ [-]
  // h: |r_T − r_T,nom| ≤ h per axis of the stance frame [m] (the seed's d_a,x,
  // d_a,y: "the maximum allowed distances from the nominal quantities").
  Eigen::Vector2d kinematic_half_box_m = Eigen::Vector2d(0.5, 0.05);
  double t_min_s = 0.2;   // shortest step, impact to impact
  double t_max_s = 0.65;  // longest step
  AdapterForm form = AdapterForm::kMeanZmp;
};

// Throws std::invalid_argument naming the field (prefixed by `where`) when a
// weight is not finite and > 0, h is negative or not finite, or not
// 0 < t_min < t_max.
void ValidateStepAdapterSettings(const StepAdapterSettings& settings,
                                 const std::string& where = "step adapter");

// The data of one tick (world frame).
struct StepAdapterInput {
  walk::Footstep stance;          // the stance foot k (t_impact_s = t_k)
  double t_s = 0;                 // now
  double double_support_fraction = 0.2;
  Eigen::Vector2d current_vrp = Eigen::Vector2d::Zero();    // r₁ [m]
  Eigen::Vector2d end_of_ss_zmp = Eigen::Vector2d::Zero();  // r₂ (= r₀) [m]
  Eigen::Vector2d dcm = Eigen::Vector2d::Zero();            // ξ₀ measured [m]
  Eigen::Vector2d next_step_nominal = Eigen::Vector2d::Zero();  // r_T,nom [m]
  Eigen::Vector2d dcm_eos_nominal = Eigen::Vector2d::Zero();    // ξ^eos_nom [m]
  double next_impact_nominal_s = 0;                             // t + T_nom
};

struct StepAdapterResult {
  model::SolveStatus status = model::SolveStatus::kNotSolved;
  const char* solver_status = "";
  double solve_time_s = 0;  // wall time of solver->Solve
  Eigen::Vector2d next_step = Eigen::Vector2d::Zero();   // r_T [m], world
  Eigen::Vector2d dcm_offset = Eigen::Vector2d::Zero();  // γ_T [m], world axes
  Eigen::Vector2d dcm_eos = Eigen::Vector2d::Zero();     // r_T + γ_T [m], world
  double sigma = 1;
  double remaining_time_s = 0;  // ln(σ)/ω
  double next_impact_s = 0;     // t + ln(σ)/ω
  double sigma_min = 1, sigma_max = 1;  // the window used
  bool timing_fixed = false;  // the window was empty: T fixed at the nominal
};

class StepAdapter {
 public:
  // Builds the problem's structure once. Throws std::invalid_argument for bad
  // settings, ω not finite and > 0, or a null solver, or a solver that does
  // not support QPs.
  StepAdapter(double omega, const StepAdapterSettings& settings,
              std::unique_ptr<model::Solver> solver);

  // Writes this tick's values into the problem (no allocation) and solves.
  // A failed solve is reported in the result's status; the outputs then hold
  // whatever the solver returned and must not be used (the controller falls
  // back, dcm_controller.h). Throws std::invalid_argument for a non-finite
  // input.
  const StepAdapterResult& Solve(const StepAdapterInput& input);

  // Only updates the problem's values (Solve does this first).
  void Update(const StepAdapterInput& input);

  model::Problem& problem() { return problem_; }
  const model::Solution& solution() const { return solution_; }
  const StepAdapterResult& result() const { return result_; }
  const StepAdapterSettings& settings() const { return settings_; }
  const model::Solver& solver() const { return *solver_; }
  double omega() const { return omega_; }

 private:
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
  model::Solution solution_;
  StepAdapterResult result_;
};

}  // namespace steplab::dcm

#endif  // STEPLAB_DCM_STEP_ADAPTER_H_
