#include "model/nonlinear_term.h"

#include "model/qp_data.h"

namespace steplab::model {

NonlinearConstraint::NonlinearConstraint(std::string name, std::vector<BlockId> blocks,
                                         int rows)
    : lower(Eigen::VectorXd::Constant(rows, -kInfinity)),
      upper(Eigen::VectorXd::Constant(rows, kInfinity)),
      name_(std::move(name)),
      blocks_(std::move(blocks)),
      rows_(rows) {}

NonlinearCost::NonlinearCost(std::string name, std::vector<BlockId> blocks)
    : name_(std::move(name)), blocks_(std::move(blocks)) {}

}  // namespace steplab::model
