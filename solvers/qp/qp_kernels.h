// Small allocation-free kernels on model::QpData shared by the QP solvers:
// sparse products with P stored as its upper triangle, and the qpbenchmark
// residuals written into caller-owned work vectors.
#ifndef STEPLAB_QP_QP_KERNELS_H_
#define STEPLAB_QP_QP_KERNELS_H_

#include <Eigen/Dense>
#include <vector>

#include "model/qp_data.h"
#include "qp/qp_result.h"

namespace steplab::qp {

// The solvers treat bounds of magnitude at least 1e19 as infinite (looser
// than model::kInfinity = 1e20: the Maros–Meszaros files store some infinite
// bounds as 9.99…e19). Residuals are still measured as the layer defines them.
inline constexpr double kSolverInfinity = 1e19;
inline bool IsInfiniteBound(double v) { return !(v > -kSolverInfinity && v < kSolverInfinity); }

// out = P x with P symmetric, `values` over the pattern of P_upper.
void SymmetricUpperProduct(const model::SparseMatrix& P_upper, const double* values,
                           const double* x, double* out);
// out = A x, `values` over the pattern of A.
void SparseProduct(const model::SparseMatrix& A, const double* values, const double* x,
                   double* out);
// out = Aᵀ y.
void SparseTransposeProduct(const model::SparseMatrix& A, const double* values, const double* y,
                            double* out);

// A compressed-column matrix given by raw arrays (for instance the nonzeros of
// a model::SparseMatrix copied into a solver's workspace).
struct CscView {
  int rows = 0, cols = 0;
  const int* ptr = nullptr;   // cols + 1 column starts
  const int* idx = nullptr;   // row of each entry
  const double* val = nullptr;
};
// out = A x.
void CscProduct(const CscView& A, const double* x, double* out);
// out = Aᵀ y.
void CscTransposeProduct(const CscView& A, const double* y, double* out);
// ax = A x and aty = Aᵀ y in one pass over A.
void CscProducts(const CscView& A, const double* x, const double* y, double* ax, double* aty);

// Norms the relative tolerances refer to, next to the residuals.
struct ResidualScales {
  double primal = 0;  // max(‖Ax‖∞, ‖Π(Ax)‖∞)
  double dual = 0;    // max(‖Px‖∞, ‖Aᵀy‖∞, ‖q‖∞)
  double gap = 0;     // max(|xᵀPx|, |qᵀx|, |Σ u y⁺ − l y⁻|)
};

// The residuals of model::ComputeQpResiduals, without allocating: Ax (m),
// Px (n) and Aty (n) are work vectors, left holding those products.
model::QpResiduals ComputeResiduals(const model::QpData& qp, const Eigen::VectorXd& x,
                                    const Eigen::VectorXd& y, Eigen::VectorXd* Ax,
                                    Eigen::VectorXd* Px, Eigen::VectorXd* Aty,
                                    ResidualScales* scales);

// The same residuals from the products Ax, Px and Aᵀy computed elsewhere.
model::QpResiduals ResidualsFromProducts(const model::QpData& qp, const Eigen::VectorXd& x,
                                         const Eigen::VectorXd& y, const Eigen::VectorXd& Ax,
                                         const Eigen::VectorXd& Px, const Eigen::VectorXd& Aty,
                                         ResidualScales* scales);

// The same from the products of scaled data Ā = EAD, P̄ = cDPD (diagonal
// D, E, c > 0): Ax = E⁻¹(Āx̄), Px = D⁻¹(P̄x̄)/c, Aᵀy = D⁻¹(Āᵀȳ)/c, read
// element by element (no unscaled copies); x and y are unscaled.
model::QpResiduals ResidualsFromScaledProducts(const model::QpData& qp, const Eigen::VectorXd& x,
                                               const Eigen::VectorXd& y,
                                               const Eigen::VectorXd& D, const Eigen::VectorXd& E,
                                               double c, const Eigen::VectorXd& Ax_s,
                                               const Eigen::VectorXd& Px_s,
                                               const Eigen::VectorXd& Aty_s,
                                               ResidualScales* scales);

// ½xᵀPx + qᵀx + r given Px.
inline double ObjectiveFromProduct(const model::QpData& qp, const Eigen::VectorXd& x,
                                   const Eigen::VectorXd& Px) {
  return 0.5 * x.dot(Px) + qp.q.dot(x) + qp.r;
}

// Whether qp has n variables, m rows and, in compressed storage, exactly the
// CSC pattern of P and A that a solver recorded at Setup (outer / inner
// index arrays).
bool SamePattern(const model::QpData& qp, int n, int m, const std::vector<int>& P_outer,
                 const std::vector<int>& P_inner, const std::vector<int>& A_outer,
                 const std::vector<int>& A_inner);

// Whether P, A, q and r are finite and every row has l ≤ u without NaN
// (bounds may be infinite). Otherwise result gets kInvalidProblem, detail
// "invalid values" and the first offending entry in its message (which only
// then allocates).
bool CheckQpValues(const model::QpData& qp, QpResult* result);

}  // namespace steplab::qp

#endif  // STEPLAB_QP_QP_KERNELS_H_
