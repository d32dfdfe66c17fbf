// The interface of IS-MPC's quadratic program [Scianca et al., "MPC for
// Humanoid Gait Generation: Stability and Feasibility", T-RO 2020, §IV]
// (formulations.md §2) and what its three formulations share. The table of
// the formulations, their variables and terms is in ismpc_problem.h; each
// is one class:
//   condensed  condensed_formulation.h  (variables u, f)
//   sparse     sparse_formulation.h     (variables u, f, z)
//   offset     offset_formulation.h     (variables v, f)
// condensed and sparse share their terms over u (zmp_velocity_formulation.h).
// Users make one through IsmpcProblem (ismpc_problem.h) or
// MakeIsmpcFormulation.
//
// Built once for a horizon size (structure in the constructor); every tick
// Update() writes the values of the tick into the same structure, allocating
// nothing. What every formulation has, and this class writes:
//   blocks  footstep_x, footstep_y   the adaptable footsteps (slots)
//   cost    footstep_tracking        β Σ_j ‖p_f^j − p̂_f^j‖²
//   rows    kinematic                2F rows over the footsteps
//   the per-sample support boxes of the tick (SampleBoxes, below)
//   the extension: quantities (quantities.h), parameters, user constraints
//   the warm-start maps' parts for the footsteps, kinematic and stability rows.
// What a formulation adds is its virtuals (the protected section): its ZMP
// variables and terms, their values per tick, its initial guess, how it
// gives the ZMP velocities u, its quantity bases, and the warm-start maps'
// parts for its ZMP variables and rows. Each is called a few times per
// tick, never inside a per-sample loop.
#ifndef STEPLAB_ISMPC_ISMPC_FORMULATION_H_
#define STEPLAB_ISMPC_ISMPC_FORMULATION_H_

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "ismpc/affine_expression.h"
#include "ismpc/horizon.h"
#include "ismpc/ismpc_settings.h"
#include "ismpc/parameter.h"
#include "ismpc/quantities.h"
#include "ismpc/quantity.h"
#include "ismpc/stability_constraint.h"
#include "ismpc/step_reach.h"
#include "ismpc/support_frame.h"
#include "ismpc/user_constraint.h"
#include "model/problem.h"
#include "model/solution.h"
#include "walk/footstep_plan.h"
#include "walk/robot.h"

namespace steplab::ismpc {

struct IsmpcProblemConfig {
  int control_samples = 160;  // C
  int max_footsteps = 4;      // footstep block size
  double delta_s = 0.01;
  double beta = 1e7;
  Formulation formulation = Formulation::kCondensed;
  walk::RobotParams robot;  // d_z, d_a, ℓ
};

// The blocks of the problem; −1: not in this formulation.
struct IsmpcBlocks {
  model::BlockId zmp_velocity_x = -1, zmp_velocity_y = -1;  // condensed, sparse
  model::BlockId footstep_x = -1, footstep_y = -1;
  model::BlockId zmp_x = -1, zmp_y = -1;                // sparse only
  model::BlockId zmp_offset_x = -1, zmp_offset_y = -1;  // offset only
};

// The data of one tick.
struct IsmpcTick {
  const HorizonLayout* layout = nullptr;
  const walk::FootstepPlan* plan = nullptr;     // current positions of all feet
  const walk::FootstepPlan* nominal = nullptr;  // candidate footsteps p̂
  const StabilityConstraint* stability = nullptr;
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();  // x_z^k
  // The measured CoM state x_c^k, ẋ_c^k [m, m/s]: only the CoM, CoM velocity
  // and DCM quantities (quantities.h) read it.
  Eigen::Vector2d com = Eigen::Vector2d::Zero();
  Eigen::Vector2d com_velocity = Eigen::Vector2d::Zero();
  // Where slot 0 can land (step_reach.h); inactive: the paper's QP.
  StepReach reach;
};

// The support box of each horizon sample i = k + 1 (k = 0..C−1) as the QP
// reads it: its rotation R(θ_i) and its centre c_i = w_a p_a + w_b p_b
// (horizon.h), split into footstep slots (slot_a, slot_b, −1: a data foot
// or none) with their weights, and the data feet's part data_centre.
struct SampleBoxes {
  Eigen::VectorXd cos, sin, wa, wb;
  Eigen::VectorXi slot_a, slot_b;
  Eigen::Matrix2Xd data_centre;

  void Resize(int C);
  void Update(const IsmpcTick& tick);  // no allocation
  // Weight of slot s in the centre of sample k + 1, w_k[s], and its
  // difference b_k[s] = w_k[s] − w_{k−1}[s] (w_{−1} = 0).
  double SlotWeight(int s, int k) const {
    return (slot_a[k] == s ? wa[k] : 0.0) + (slot_b[k] == s ? wb[k] : 0.0);
  }
  double SlotWeightStep(int s, int k) const {
    return SlotWeight(s, k) - (k > 0 ? SlotWeight(s, k - 1) : 0.0);
  }
  // c_k with footstep slot s at (fx[s], fy[s]).
  Eigen::Vector2d Centre(int k, const double* fx, const double* fy) const;
};

class IsmpcFormulation {
 public:
  virtual ~IsmpcFormulation();
  IsmpcFormulation(const IsmpcFormulation&) = delete;
  IsmpcFormulation& operator=(const IsmpcFormulation&) = delete;

  // Writes the tick's values (coefficients, bounds, linear terms). No
  // allocation. It writes in place only the entries that can have changed
  // since its last call, so the values of its terms are its own: a user may
  // change bounds of the blocks, not the coefficients of these terms.
  // Throws std::invalid_argument for incomplete tick data or a layout of
  // another size.
  void Update(const IsmpcTick& tick);

  model::Problem& problem() { return problem_; }
  const model::Problem& problem() const { return problem_; }
  const IsmpcBlocks& blocks() const { return blocks_; }
  const IsmpcProblemConfig& config() const { return config_; }
  Formulation formulation() const { return config_.formulation; }

  // An initial point consistent with the formulation: ZMP velocities u (C
  // per axis), the footstep slots from the tick's plan, and the
  // formulation's ZMP variables from those (ZMP samples integrated from
  // x_z^k: sparse; their offsets from the box centres of those footsteps:
  // offset). Used for warm starts / fallbacks. No allocation. Throws
  // std::invalid_argument for sizes other than C; offset: call after
  // Update(tick) (std::logic_error otherwise).
  void SetInitialGuess(const IsmpcTick& tick, const Eigen::VectorXd& ux, const Eigen::VectorXd& uy);

  // The ZMP velocities u_0..u_{C−1} per axis [m/s] of a point of this problem
  // (solution.x in the problem's layout), for any formulation: read from the
  // zmp_velocity blocks, or (offset) differenced from the ZMP samples the
  // offsets and footsteps give with the box data of the last Update (call
  // it with that Update's tick; x_z^k is tick.zmp). Resizes ux, uy to C if
  // needed, no allocation otherwise. Throws std::invalid_argument if
  // solution.x does not have the problem's size, std::logic_error (offset)
  // before the first Update.
  void ZmpVelocities(const model::Solution& solution, const IsmpcTick& tick, Eigen::VectorXd* ux,
                     Eigen::VectorXd* uy) const;

  // ---- the warm start across ticks (IsmpcController) --------------------
  // The previous tick's solution shifted by one sample as the horizon moves
  // on (the same shift as the initial guess): the duals of sample i+1's
  // rows and variables become sample i's (zmp_box rows 2i, 2i+1;
  // zmp_dynamics rows; the bounds of the ZMP velocity, ZMP and ZMP offset
  // blocks), the last sample keeps its own, and when the first adaptable
  // footstep moved on by slot_shift plan steps, slot s takes slot
  // s + slot_shift's kinematic rows and bound duals (zero past the end). The
  // stability rows keep theirs. A solution not sized for the problem is
  // left alone. In place, no allocation.
  void ShiftSolutionBySample(int slot_shift, model::Solution* solution) const;
  // A solution re-expressed in another frame (support_frame.h), for the
  // warm start when the support foot changes: the footsteps and ZMP samples
  // (sparse) as points, the ZMP velocities as vectors, the duals of the rows
  // and bounds that come in x, y pairs (stability, zmp_dynamics sample i, the
  // footstep, ZMP velocity and ZMP bounds of one slot / sample) rotated like
  // vectors (y′ = R y keeps yᵀ(Ax − b)). The zmp_box and kinematic rows and
  // the offsets are in their own box / foot frames: unchanged. A solution
  // not sized for the problem is left alone. In place, no allocation.
  void ChangeSolutionFrame(const FrameChange& change, model::Solution* solution) const;
  // The same shift as maps, for a solver that keeps its own factorisation
  // across solves (model::Solver::SetWarmStartShift), in the lowered QP's
  // indexing (linear rows, then one bound row per variable): row i /
  // variable j of this tick continues row_from[i] / column_from[j] of the
  // last (−1: none). The last sample's rows and variables, and slots past
  // the end, are new; the first sample's and the slots left behind end.
  // Rows of terms a user added are new; a user's variables continue
  // themselves. The vectors are resized (no allocation after the first call).
  void SampleShiftMaps(int slot_shift, std::vector<int>* row_from,
                       std::vector<int>* column_from) const;

  // ---- extension over formulation-independent quantities -------------------
  // The affine map of q (quantity.h) over this problem's decision vector;
  // registered on first use (set-up), refreshed by every Update; the
  // reference is stable. Throws std::invalid_argument for an index out of range.
  const AffineExpression& Expression(const Quantity& q) { return quantities_->Get(q); }
  // A named parameter (parameter.h) owned by the problem; stable address.
  // Throws std::invalid_argument for a duplicate name or a non-finite value.
  Parameter& AddParameter(const std::string& name, double value);
  // lower ≤ rows ≤ upper over quantities (user_constraint.h), re-synced after
  // every Update from then on. Structure: call at set-up (it adds a term).
  // Throws std::invalid_argument for bad sizes, an index out of range, a
  // row that depends on no variable, a duplicate name, or a row over the
  // ZMP without options.outside_stability_theory (docs/ismpc.md).
  UserConstraint& AddLinearConstraint(const std::string& name, const std::vector<Row>& rows,
                                      Bound lower, Bound upper,
                                      const UserConstraintOptions& options = {});
  int num_user_constraints() const { return static_cast<int>(user_constraints_.size()); }
  const UserConstraint& user_constraint(int i) const { return *user_constraints_[i]; }
  // Re-writes the user constraints' bounds from the quantities of the last
  // Update and the parameters' values now (Update syncs them itself; call
  // this after changing a parameter between an Update and a solve: the
  // coefficients are still current). No allocation.
  void SyncUserTerms();

  // ---- for Quantities (quantities.h) -----------------------------------------
  // The formulation's ZMP samples z_i (i = 1..C) and ZMP velocities u_l as
  // affine maps of x: their columns at set-up, their values every Update
  // (after the formulation's own values; tick: that Update's).
  virtual void SetUpQuantityBases(QuantityBases* bases) const = 0;
  virtual void RefreshQuantityBases(const IsmpcTick& tick, QuantityBases* bases) const = 0;

 protected:
  // Validates the sizes (std::invalid_argument: need C ≥ 1, F ≥ 1, δ > 0,
  // β > 0) and sizes the shared buffers. The derived constructor builds the
  // structure in its order with the Add* below, then calls FinishSetUp.
  explicit IsmpcFormulation(const IsmpcProblemConfig& config);
  void AddFootstepBlocks();  // footstep_x, footstep_y (F each)
  void AddFootstepCost();    // footstep_tracking
  void AddKinematicRows();   // kinematic
  // Seals the terms made so far (model::Problem::SealTerms) and sets up the
  // quantities (calls SetUpQuantityBases): last in the derived constructor.
  void FinishSetUp();

  const SampleBoxes& boxes() const { return boxes_; }
  bool updated() const { return updated_; }  // Update() has run

  // ---- what each formulation writes ------------------------------------------
  // Its terms' values for the tick, after boxes() and the shared terms.
  virtual void UpdateTerms(const IsmpcTick& tick) = 0;
  // Its ZMP variables' initial values from u (C per axis, checked) and the
  // footstep slots' (fx, fy: F each, already set).
  virtual void SetZmpGuess(const IsmpcTick& tick, const Eigen::VectorXd& ux,
                           const Eigen::VectorXd& uy, const Eigen::VectorXd& fx,
                           const Eigen::VectorXd& fy) = 0;
  // u of a point x (the problem's size, checked) into ux, uy (size C).
  virtual void ReadZmpVelocities(const Eigen::VectorXd& x, const IsmpcTick& tick,
                                 Eigen::VectorXd* ux, Eigen::VectorXd* uy) const = 0;
  // The warm-start maps' parts for its ZMP variables and rows (sized; the
  // shared part does the footsteps, kinematic and stability rows).
  virtual void ShiftZmpDuals(Eigen::VectorXd* y_rows, Eigen::VectorXd* y_bounds) const = 0;
  // x: a primal point to map (null: none); y_rows, y_bounds: duals to map
  // (null: none, or the change does not rotate).
  virtual void ChangeZmpFrame(const FrameChange& change, Eigen::VectorXd* x,
                              Eigen::VectorXd* y_rows, Eigen::VectorXd* y_bounds) const = 0;
  virtual void ZmpShiftMaps(std::vector<int>* row_from, std::vector<int>* column_from) const = 0;

  const IsmpcProblemConfig config_;
  model::Problem problem_;
  IsmpcBlocks blocks_;

 private:
  void UpdateKinematic(const IsmpcTick& tick);
  void UpdateFootstepCost(const IsmpcTick& tick);

  SampleBoxes boxes_;
  bool updated_ = false;
  // Bound buffers (no allocation per tick).
  Eigen::VectorXd kin_lo_, kin_hi_, f_lo_, f_hi_, fx_ref_, fy_ref_, q_f_;
  Eigen::VectorXd kin_cos_, kin_sin_;  // rotation of the previous foot of each slot
  Eigen::VectorXd f_guess_x_, f_guess_y_;
  // Terms whose names exceed the short-string buffer (a lookup by name would
  // allocate); the problem owns them, their addresses are stable.
  model::QuadraticCost* footstep_cost_ = nullptr;
  model::LinearConstraint* kinematic_ = nullptr;

  // Extension (stable addresses).
  std::unique_ptr<Quantities> quantities_;
  std::vector<std::unique_ptr<Parameter>> parameters_;
  std::vector<std::unique_ptr<UserConstraint>> user_constraints_;
};

// The formulation config.formulation names (the one place that chooses).
// Throws std::invalid_argument on bad sizes.
std::unique_ptr<IsmpcFormulation> MakeIsmpcFormulation(const IsmpcProblemConfig& config);

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_ISMPC_FORMULATION_H_
