#include "ismpc/ismpc_problem.h"

#include <stdexcept>
#include <string>

#include "ismpc/condensed_formulation.h"
#include "ismpc/offset_formulation.h"
#include "ismpc/sparse_formulation.h"

namespace steplab::ismpc {

std::unique_ptr<IsmpcFormulation> MakeIsmpcFormulation(const IsmpcProblemConfig& config) {
  switch (config.formulation) {
    case Formulation::kCondensed:
      return std::make_unique<CondensedFormulation>(config);
    case Formulation::kSparse:
      return std::make_unique<SparseFormulation>(config);
    case Formulation::kOffset:
      return std::make_unique<OffsetFormulation>(config);
  }
  throw std::invalid_argument("MakeIsmpcFormulation: unknown formulation " +
                              std::to_string(static_cast<int>(config.formulation)));
}

IsmpcProblem::IsmpcProblem(const IsmpcProblemConfig& config)
    : formulation_(MakeIsmpcFormulation(config)) {}

}  // namespace steplab::ismpc
