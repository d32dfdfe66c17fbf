// The IS-MPC quadratic program [IS-MPC §IV] (formulations.md §2) over the
// modelling layer (model/problem.h). Built once for a horizon size; every
// tick Update() writes the values of the tick into the same structure.
// Coordinates are whatever frame the caller gives: IsmpcController passes
// everything in the current support foot's frame (support_frame.h), so the
// QP's values do not grow with the distance walked.
// Three formulations (ismpc_settings.h) with the same minimiser in the ZMP
// velocities u, the ZMP samples and the footsteps f (tests/ismpc):
//
//                     condensed            sparse               offset
//   variables         u, f                 u, f, z              v, f
//   ZMP velocity      u (variables)        u (variables)        (z_{i+1} − z_i)/δ
//   ZMP samples z_i   z_0 + δΣ_{l<i} u_l   z (variables)        c_i(f) + R(θ_i) v_i
//   ZMP box           2C rows over u, f    2C rows over z, f    bounds of v
//   integration       —                    2C equality rows     —
//   effort P          2I                   2I                   block-tridiagonal + f arrow
// ZmpVelocities() returns u for any of them. The offset P couples every
// offset with every footstep slot structurally (which slot enters which box
// changes from tick to tick), 4·C·F entries of which only those at the
// samples where a box centre moves (double supports) are nonzero.
//
// Variables (blocks):
//   zmp_velocity_x, zmp_velocity_y   ẋ_z^{k+i}, ẏ_z^{k+i}, i = 0..C−1   [m/s]
//                                    (condensed, sparse)
//   footstep_x, footstep_y           the adaptable footsteps, slot s = plan
//                                    index layout.first_adaptable() + s   [m]
//   zmp_x, zmp_y (sparse only)       x_z^{k+i}, y_z^{k+i}, i = 1..C      [m]
//   zmp_offset_x, zmp_offset_y       v_i = R(θ_i)ᵀ(p_z^{k+i} − c_i), i = 1..C, the
//     (offset only)                  ZMP in the frame of its moving box [m];
//                                    their bounds ±d_z/2 (the sample's half
//                                    extents) ARE the ZMP box constraints
// The footstep blocks have max_footsteps slots; slots not used this tick are
// pinned by their bounds (lower = upper = the candidate position, where the
// footstep cost is zero) and enter no constraint with a nonzero coefficient.
//
// Terms:
//   cost  "zmp_velocity_effort"  Σ_i (ẋ_z^{k+i})² + (ẏ_z^{k+i})²; offset: the
//                        same sum with u_i = (z_{i+1} − z_i)/δ, z_0 = x_z^k and
//                        z_i = c_i(f) + R(θ_i) v_i, a quadratic in (v, f) whose
//                        constant makes the objective equal the others'
//   cost  "footstep_tracking"    β Σ_j ‖p_f^j − p̂_f^j‖²  (p̂: the nominal plan)
//   rows  "zmp_box"      2C, condensed and sparse:
//                        −d_z/2 ≤ R(θ_i)ᵀ(p_z^{k+i} − c_i) ≤ d_z/2, i = 1..C
//                        (c_i the moving box centre, horizon.h; the rotation
//                        couples x and y; condensed: p_z^{k+i} = p_z^k + δΣ_{l<i} u_l)
//   rows  "kinematic"    2F: −d_a/2 ≤ R(θ_{j−1})ᵀ(p_f^j − p_f^{j−1}) − (0, ±ℓ) ≤ d_a/2;
//                        slot 0 (p_f^{j−1} data): its bounds intersected with
//                        the swing foot's reach box tick.reach (step_reach.h)
//                        when active; per axis, when the two do not overlap,
//                        the bound collapses to the reachable point nearest
//                        the kinematic box (the foot cannot be elsewhere)
//   rows  "stability"    2: stability_constraint.h, x then y (equalities);
//                        offset: Σ_i c_i (z_{i+1} − z_i) = δ · rhs, over (v, f)
//   rows  "zmp_dynamics" 2C, sparse only: x_z^{k+i+1} − x_z^{k+i} − δ ẋ_z^{k+i} = 0
//
// The terms above are sealed (model::Problem::SealTerms): the non-const
// lookups by name refuse them; they are read through a const Problem&.
//
// Extension, two ways:
//  * formulation-independent (quantities.h, user_constraint.h): Expression()
//    gives the ZMP, ZMP velocity, CoM, CoM velocity and DCM at a horizon
//    sample and the adaptable footsteps as affine maps of the decision
//    vector in whichever formulation this is; AddLinearConstraint bounds
//    them, with bounds that may be Parameters set between ticks. Every
//    Update re-syncs them (no hook, no allocation).
//  * raw: problem() is the model::Problem; a user may add blocks and terms
//    after construction (they keep their own values; IsmpcController calls a
//    hook each tick to update them). Such terms are formulation-specific.
// Update() touches only the terms above and the user constraints.
#ifndef STEPLAB_ISMPC_ISMPC_PROBLEM_H_
#define STEPLAB_ISMPC_ISMPC_PROBLEM_H_

#include <Eigen/Dense>
#include <vector>

#include <memory>
#include <string>

#include "ismpc/affine_expression.h"
#include "ismpc/horizon.h"
#include "ismpc/ismpc_settings.h"
#include "ismpc/parameter.h"
#include "ismpc/quantities.h"
#include "ismpc/quantity.h"
#include "ismpc/stability_constraint.h"
#include "ismpc/step_reach.h"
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

struct IsmpcBlocks {
  model::BlockId zmp_velocity_x = -1, zmp_velocity_y = -1;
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

class IsmpcProblem {
 public:
  // Throws std::invalid_argument on bad sizes.
  explicit IsmpcProblem(const IsmpcProblemConfig& config);

  // Writes the tick's values (coefficients, bounds, linear terms). No
  // allocation. It writes in place only the entries that can have changed
  // since its last call, so the values of its terms are its own: a user may
  // change bounds of the blocks, not the coefficients of these terms.
  void Update(const IsmpcTick& tick);

  model::Problem& problem() { return problem_; }
  const model::Problem& problem() const { return problem_; }
  const IsmpcBlocks& blocks() const { return blocks_; }
  const IsmpcProblemConfig& config() const { return config_; }

  // An initial point consistent with the formulation: ZMP velocities u (C
  // per axis), the footstep slots from the tick's plan, ZMP samples
  // integrated from x_z^k (sparse), their offsets from the box centres of
  // those footsteps (offset). Used for warm starts / fallbacks. No allocation.
  // Offset: call after Update(tick) (throws std::logic_error otherwise).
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
  // Re-syncs the user constraints from the quantities of the last Update and
  // the parameters' values now (Update calls it; call it after changing a
  // parameter between an Update and a solve). No allocation.
  void SyncUserTerms();

 private:
  friend class Quantities;  // reads the tick's per-sample data
  void BuildStructure();
  void BuildOffsetStructure();
  void AddFootstepCost();
  void AddKinematicRows();
  // Index tables of the entries Update writes, in the terms' CSC value
  // arrays (built once with the structure; ticks write values in place).
  void IndexZmpBox();
  void IndexOffsetEffort();
  // Centre c_i of the box of sample i = k + 1 (last Update) with footstep
  // slot s at (fx[s], fy[s]).
  Eigen::Vector2d BoxCentre(int k, const double* fx, const double* fy) const;
  // Weight of slot s in the box centre of sample k + 1, w_k[s], and its
  // difference b_k[s] = w_k[s] − w_{k−1}[s] (w_{−1} = 0).
  double SlotWeight(int s, int k) const {
    return (slot_a_[k] == s ? wa_[k] : 0.0) + (slot_b_[k] == s ? wb_[k] : 0.0);
  }
  double SlotWeightStep(int s, int k) const {
    return SlotWeight(s, k) - (k > 0 ? SlotWeight(s, k - 1) : 0.0);
  }
  void UpdateSamples(const IsmpcTick& tick);
  void UpdateZmpBox(const IsmpcTick& tick);
  void UpdateZmpBoxAndStability(const IsmpcTick& tick);  // condensed, sparse
  void UpdateOffsetTerms(const IsmpcTick& tick);
  void UpdateKinematic(const IsmpcTick& tick);
  void UpdateFootstepCost(const IsmpcTick& tick);

  IsmpcProblemConfig config_;
  model::Problem problem_;
  IsmpcBlocks blocks_;
  // Per-sample data of the tick (size C): rotation, slots and data centre.
  Eigen::VectorXd cos_, sin_, wa_, wb_;
  Eigen::VectorXi slot_a_, slot_b_;
  Eigen::Matrix2Xd data_centre_;
  // Bound buffers (no allocation per tick).
  Eigen::VectorXd zmp_lo_, zmp_hi_, kin_lo_, kin_hi_, f_lo_, f_hi_, fx_ref_, fy_ref_, q_f_;
  Eigen::VectorXd kin_cos_, kin_sin_;  // rotation of the previous foot of each slot
  Eigen::VectorXd dyn_rhs_, z_guess_;
  // Offset formulation, per tick: the data part of the ZMP differences
  // h_k = d_k − d_{k−1} with d_{−1} = x_z^k (2 × C), Σ_k b_k b_kᵀ (F × F),
  // the effort's linear term (2C + 2F), Σ_k c_k b_k (stability coefficients,
  // F) and the initial offsets.
  Eigen::MatrixXd h_, bb_;
  Eigen::VectorXd q_effort_, cb_, v_guess_x_, v_guess_y_;
  bool updated_ = false;  // Update() has run
  // Terms whose names exceed the short-string buffer (a lookup by name would
  // allocate); the problem owns them, their addresses are stable. The
  // others are held by pointer too: no lookup per tick.
  model::QuadraticCost* footstep_cost_ = nullptr;
  model::QuadraticCost* offset_effort_ = nullptr;  // offset only
  model::LinearConstraint* zmp_box_ = nullptr;     // condensed, sparse
  model::LinearConstraint* kinematic_ = nullptr;
  model::LinearConstraint* stability_ = nullptr;
  model::LinearConstraint* zmp_dynamics_ = nullptr;  // sparse only

  // Values are written in place, only where they can change: Update owns the
  // values of its terms (a hook must not write them) and remembers what it
  // wrote last.
  //  * zmp_box (condensed, sparse): column starts of the ZMP (velocity)
  //    columns and of the footstep columns (all 2C rows each); per sample
  //    the rotation, slots and weights last written (the slots' entries are
  //    zeroed before new ones; condensed: a sample's O(C) entries are
  //    rewritten only when its rotation changed).
  std::vector<int> box_zx_start_, box_zy_start_, box_fx_start_, box_fy_start_;
  std::vector<int> box_slot_a_, box_slot_b_;
  Eigen::VectorXd box_cos_, box_sin_, box_wa_, box_wb_;
  //  * offset effort: positions of the v–v couplings of samples k, k + 1
  //    (xx, xy, yx, yy), the footstep columns (all 2C offset rows first,
  //    then the same-axis footstep rows), and per sample the slots whose
  //    v–f entries were written last tick (at most kMaxArrowSlots).
  //    The rotations the v–v couplings were last written with.
  static constexpr int kMaxArrowSlots = 6;
  std::vector<int> vv_xx_, vv_xy_, vv_yx_, vv_yy_, pf_x_start_, pf_y_start_;
  Eigen::VectorXd vv_cos_, vv_sin_;
  std::vector<int> arrow_slots_, arrow_count_;
  std::vector<char> moves_;  // the box centre of sample k + 1 moves (w_k ≠ w_{k−1})

  // Extension (stable addresses).
  std::unique_ptr<Quantities> quantities_;
  std::vector<std::unique_ptr<Parameter>> parameters_;
  std::vector<std::unique_ptr<UserConstraint>> user_constraints_;
};

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_ISMPC_PROBLEM_H_
