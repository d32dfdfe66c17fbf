// A named block of decision variables: the unit a formulation is written in
// (ifopt's VariableSet). Blocks are laid out one after the other in the
// problem's variable vector x; `offset` is the block's first index in x.
#ifndef STEPLAB_MODEL_VARIABLE_BLOCK_H_
#define STEPLAB_MODEL_VARIABLE_BLOCK_H_

#include <Eigen/Dense>
#include <string>

namespace steplab::model {

// Index of a block in its Problem (the order in which blocks were added).
using BlockId = int;

struct VariableBlock {
  std::string name;
  int offset = 0;  // first index in the problem's x
  int size = 0;
  Eigen::VectorXd lower, upper;  // ±kInfinity (or ±inf) for no bound
  Eigen::VectorXd initial;       // starting point given to NLP solvers
};

}  // namespace steplab::model

#endif  // STEPLAB_MODEL_VARIABLE_BLOCK_H_
