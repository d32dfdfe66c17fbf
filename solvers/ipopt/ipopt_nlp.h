// Internal: the Ipopt TNLP that presents a model::Problem's NLP view to Ipopt
// and writes Ipopt's result into a model::Solution. Used by IpoptSolver; not
// part of the public API (it includes Ipopt's headers).
//
// Sign conventions. Ipopt's Lagrangian is f + gᵀλ − z_Lᵀ(x − x_L) + z_Uᵀ(x − x_U)
// with z_L, z_U ≥ 0, so λ_i > 0 when g_i presses on its upper bound: that is
// the layer's convention and y_rows = λ. The layer's single bound multiplier
// is y_bounds = z_U − z_L (stationarity ∇f + Jᵀy_rows + y_bounds = 0). For a
// fixed variable (x_L = x_U) Ipopt 3.11 treats x as a parameter and returns
// no multiplier, so y_bounds is recovered from stationarity.
#ifndef STEPLAB_IPOPT_IPOPT_NLP_H_
#define STEPLAB_IPOPT_IPOPT_NLP_H_

#include <coin/IpTNLP.hpp>

#include <chrono>
#include <cstdint>
#include <vector>

#include "model/problem.h"
#include "model/solution.h"

namespace steplab::ipopt::internal {

class ProblemTnlp : public Ipopt::TNLP {
 public:
  // Binds the problem and solution of one solve. Re-sizes the buffers when
  // the problem's structure (or the problem object) changed since the last
  // solve; otherwise allocates nothing. `warm` selects the solution's x and
  // multipliers as the starting point; `exact_hessian` whether eval_h is used.
  void Bind(model::Problem* problem, model::Solution* solution, bool warm, bool exact_hessian);
  // Wall-time limit of the next solve, from `start` (0 = none): Ipopt is
  // stopped at the first iteration that ends later (intermediate_callback).
  void SetTimeLimit(std::chrono::steady_clock::time_point start, double limit_s) {
    start_ = start;
    time_limit_s_ = limit_s;
    timed_out_ = false;
  }
  // True when the last solve was stopped by the time limit.
  bool timed_out() const { return timed_out_; }
  // True when finalize_solution ran for the last solve.
  bool finalized() const { return finalized_; }
  // Seconds spent in set-up (sizes, bounds, structure) and in evaluations
  // since Bind.
  double update_s() const { return update_s_; }
  double evaluation_s() const { return evaluation_s_; }
  // The part of update_s() spent in Bind itself (outside Ipopt).
  double bind_s() const { return bind_s_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m,
                          bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
              Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
                   Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
              Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
                  Ipopt::Index nele_jac, Ipopt::Index* iRow, Ipopt::Index* jCol,
                  Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor,
              Ipopt::Index m, const Ipopt::Number* lambda, bool new_lambda,
              Ipopt::Index nele_hess, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter,
                             Ipopt::Number obj_value, Ipopt::Number inf_pr,
                             Ipopt::Number inf_du, Ipopt::Number mu, Ipopt::Number d_norm,
                             Ipopt::Number regularization_size, Ipopt::Number alpha_du,
                             Ipopt::Number alpha_pr, Ipopt::Index ls_trials,
                             const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  // Sizes the buffers for problem_ unless already done for its structure.
  void SetUp();
  // Residuals of (x, y_rows, y_bounds) in solution_, see solution.h, with
  // everything evaluated at the returned x (which Ipopt may have moved back
  // into the original bounds after solving the relaxed problem).
  void ComputeResiduals(const double* x);

  model::Problem* problem_ = nullptr;
  model::Solution* solution_ = nullptr;
  const model::Problem* set_up_for_ = nullptr;
  std::uint64_t set_up_version_ = ~std::uint64_t{0};
  bool warm_ = false, exact_hessian_ = true, finalized_ = false;
  double update_s_ = 0, evaluation_s_ = 0, bind_s_ = 0;
  std::chrono::steady_clock::time_point start_;
  double time_limit_s_ = 0;
  bool timed_out_ = false;
  // Per-structure buffers: bounds, Jacobian pattern and values, gradient.
  std::vector<double> x_lower_, x_upper_, g_lower_, g_upper_, gradient_, jac_values_, g_;
  std::vector<int> jac_rows_, jac_cols_;
};

}  // namespace steplab::ipopt::internal

#endif  // STEPLAB_IPOPT_IPOPT_NLP_H_
