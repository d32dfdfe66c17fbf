// The modelling layer (lib/model, solvers/registry.h): Problem with variable
// blocks, linear constraints and quadratic costs (scipy.sparse / numpy in,
// the C++ term objects updated in place), nonlinear terms through Python
// callables (slow: one Python call per evaluation), solvers by name with
// checked options, and Solution.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "model/linear_constraint.h"
#include "model/nonlinear_term.h"
#include "model/problem.h"
#include "model/quadratic_cost.h"
#include "model/solution.h"
#include "model/solver.h"
#include "model/solver_options.h"
#include "solvers/registry.h"

namespace steplab::python {

using model::BlockId;
using model::SparseMatrix;
using Vector = Eigen::VectorXd;

model::SolverOptions OptionsFromDict(const py::dict& options) {
  model::SolverOptions out;
  for (const auto& item : options) {
    const std::string name = py::str(item.first);
    const py::handle v = item.second;
    if (py::isinstance<py::bool_>(v) || py::isinstance<py::int_>(v)) {
      out[name] = v.cast<int>();
    } else if (py::isinstance<py::float_>(v)) {
      out[name] = v.cast<double>();
    } else if (py::isinstance<py::str>(v)) {
      out[name] = v.cast<std::string>();
    } else {
      throw py::type_error("solver option '" + name + "': expected int, float or str, got " +
                           std::string(py::str(py::type::of(v).attr("__name__"))));
    }
  }
  return out;
}

namespace {

// A vector argument of a given size (a scalar is broadcast); `what` names it.
Vector SizedVector(const std::optional<Vector>& v, int size, double fill, const std::string& what) {
  if (!v) return Vector::Constant(size, fill);
  if (v->size() != size) {
    throw std::invalid_argument(what + ": expected " + std::to_string(size) + " values, got " +
                                std::to_string(v->size()));
  }
  return *v;
}

// A nonlinear constraint whose g and Jacobian values are Python callables of
// x_local (numpy arrays in, array-likes out). Documented as slow.
class PyConstraint : public model::NonlinearConstraint {
 public:
  PyConstraint(std::string name, std::vector<BlockId> blocks, int rows,
               std::vector<model::SparsityEntry> pattern, py::function g, py::function jacobian)
      : NonlinearConstraint(std::move(name), std::move(blocks), rows),
        pattern_(std::move(pattern)), g_(std::move(g)), jacobian_(std::move(jacobian)) {}
  ~PyConstraint() override {
    py::gil_scoped_acquire gil;
    g_ = py::function();
    jacobian_ = py::function();
  }
  void Evaluate(const Vector& x, Eigen::Ref<Vector> g) const override {
    CallPython("nonlinear constraint evaluate", [&] {
      const Vector v = g_(x).cast<Vector>();
      Check(v, g.size(), "evaluate");
      g = v;
    });
  }
  std::vector<model::SparsityEntry> JacobianPattern() const override { return pattern_; }
  void FillJacobian(const Vector& x, double* values) const override {
    CallPython("nonlinear constraint jacobian", [&] {
      const Vector v = jacobian_(x).cast<Vector>();
      Check(v, static_cast<int>(pattern_.size()), "jacobian");
      Eigen::Map<Vector>(values, v.size()) = v;
    });
  }

 private:
  void Check(const Vector& v, Eigen::Index size, const char* what) const {
    if (v.size() != size) {
      throw std::invalid_argument("nonlinear constraint '" + name() + "': " + what +
                                  " returned " + std::to_string(v.size()) + " values, expected " +
                                  std::to_string(size));
    }
  }
  std::vector<model::SparsityEntry> pattern_;
  py::function g_, jacobian_;
};

class PyCost : public model::NonlinearCost {
 public:
  PyCost(std::string name, std::vector<BlockId> blocks, py::function f, py::function gradient)
      : NonlinearCost(std::move(name), std::move(blocks)),
        f_(std::move(f)), gradient_(std::move(gradient)) {}
  ~PyCost() override {
    py::gil_scoped_acquire gil;
    f_ = py::function();
    gradient_ = py::function();
  }
  double Evaluate(const Vector& x) const override {
    return CallPython("nonlinear cost evaluate", [&] { return f_(x).cast<double>(); });
  }
  void FillGradient(const Vector& x, Eigen::Ref<Vector> gradient) const override {
    CallPython("nonlinear cost gradient", [&] {
      const Vector v = gradient_(x).cast<Vector>();
      if (v.size() != gradient.size()) {
        throw std::invalid_argument("nonlinear cost '" + name() + "': gradient returned " +
                                    std::to_string(v.size()) + " values, expected " +
                                    std::to_string(gradient.size()));
      }
      gradient = v;
    });
  }

 private:
  py::function f_, gradient_;
};

py::dict BlockDict(const model::VariableBlock& b) {
  py::dict d;
  d["name"] = b.name;
  d["offset"] = b.offset;
  d["size"] = b.size;
  d["lower"] = Vector(b.lower);
  d["upper"] = Vector(b.upper);
  d["initial"] = Vector(b.initial);
  return d;
}

py::dict TimingDict(const model::SolveTiming& t) {
  py::dict d;
  d["update_s"] = t.update_s;
  d["evaluation_s"] = t.evaluation_s;
  d["solver_s"] = t.solver_s;
  d["total_s"] = t.total_s;
  return d;
}

// A solver made by name, with the problem it last solved kept alive.
struct PySolver {
  std::unique_ptr<model::Solver> solver;
  std::string name;
};

template <typename T>
using NoDelete = std::unique_ptr<T, py::nodelete>;

}  // namespace

void BindModel(py::module_& m) {
  m.attr("INFINITY_BOUND") = model::kInfinity;

  py::class_<model::Solution>(m, "Solution",
                              "What a solve returns (model/solution.h); reusable as warm start.")
      .def(py::init<>())
      .def_property_readonly("status",
                             [](const model::Solution& s) { return model::ToString(s.status); })
      .def_property_readonly("success",
                             [](const model::Solution& s) { return model::IsSuccess(s.status); })
      .def_property_readonly("solver_status",
                             [](const model::Solution& s) { return std::string(s.solver_status); })
      .def_property_readonly("backend",
                             [](const model::Solution& s) { return std::string(s.backend); })
      .def_property_readonly("message",
                             [](const model::Solution& s) { return std::string(s.message); })
      .def_property_readonly("selection",
                             [](const model::Solution& s) { return std::string(s.selection); })
      .def_property_readonly("x", [](const model::Solution& s) { return Vector(s.x); })
      .def_property_readonly("y_rows", [](const model::Solution& s) { return Vector(s.y_rows); })
      .def_property_readonly("y_bounds",
                             [](const model::Solution& s) { return Vector(s.y_bounds); })
      .def_readonly("objective", &model::Solution::objective)
      .def_readonly("iterations", &model::Solution::iterations)
      .def_readonly("primal_residual", &model::Solution::primal_residual)
      .def_readonly("dual_residual", &model::Solution::dual_residual)
      .def_readonly("duality_gap", &model::Solution::duality_gap)
      .def_property_readonly("timing",
                             [](const model::Solution& s) { return TimingDict(s.timing); })
      .def("__repr__", [](const model::Solution& s) {
        return "<steplab.Solution status=" + std::string(model::ToString(s.status)) +
               " backend=" + s.backend + " objective=" + std::to_string(s.objective) + ">";
      });

  py::class_<model::LinearConstraint, NoDelete<model::LinearConstraint>>(
      m, "LinearConstraint", "lower <= A x_local <= upper over named blocks (owned by its Problem).")
      .def_property_readonly("name", &model::LinearConstraint::name)
      .def_property_readonly("owner", &model::LinearConstraint::owner)
      .def_property_readonly("rows", &model::LinearConstraint::rows)
      .def_property_readonly("local_cols", &model::LinearConstraint::local_cols)
      .def_property_readonly("blocks", &model::LinearConstraint::blocks)
      .def_property_readonly("A", [](const model::LinearConstraint& c) { return c.A(); })
      .def_property_readonly("lower", [](const model::LinearConstraint& c) { return c.lower(); })
      .def_property_readonly("upper", [](const model::LinearConstraint& c) { return c.upper(); })
      .def("set_bounds",
           [](model::LinearConstraint& c, const Vector& lower, const Vector& upper) {
             c.SetBounds(lower, upper);
           },
           py::arg("lower"), py::arg("upper"))
      .def("update_coefficients", &model::LinearConstraint::UpdateCoefficients, py::arg("A"),
           "Same sparsity pattern, new values (scipy.sparse).")
      .def("set_values",
           [](model::LinearConstraint& c, const Vector& values) {
             if (values.size() != c.A().nonZeros()) {
               throw std::invalid_argument(
                   "linear constraint '" + c.name() + "': set_values: expected " +
                   std::to_string(c.A().nonZeros()) + " values (CSC order), got " +
                   std::to_string(values.size()));
             }
             Eigen::Map<Vector>(c.mutable_values(), values.size()) = values;
           },
           py::arg("values"), "The nonzero values in CSC order, in place.");

  py::class_<model::QuadraticCost, NoDelete<model::QuadraticCost>>(
      m, "QuadraticCost", "1/2 x'Px + q'x + c over named blocks (P: upper triangle).")
      .def_property_readonly("name", &model::QuadraticCost::name)
      .def_property_readonly("owner", &model::QuadraticCost::owner)
      .def_property_readonly("blocks", &model::QuadraticCost::blocks)
      .def_property_readonly("P", [](const model::QuadraticCost& c) { return c.P(); })
      .def_property_readonly("q", [](const model::QuadraticCost& c) { return c.q(); })
      .def_property_readonly("c", &model::QuadraticCost::c)
      .def("set_linear",
           [](model::QuadraticCost& c, const Vector& q, double constant) {
             c.SetLinear(q, constant);
           },
           py::arg("q"), py::arg("c") = 0.0)
      .def("set_constant", &model::QuadraticCost::set_constant, py::arg("c"))
      .def("update_hessian", &model::QuadraticCost::UpdateHessian, py::arg("P_upper"));

  // Owned when made from Python (Problem()); borrowed (not deleted) when a
  // controller's QP is handed to a hook.
  py::class_<model::Problem>(m, "Problem", "model::Problem (lib/model/problem.h)")
      .def(py::init<>())
      .def_property_readonly("num_variables", &model::Problem::num_variables)
      .def_property_readonly("num_blocks", &model::Problem::num_blocks)
      .def_property_readonly("num_linear_rows", &model::Problem::num_linear_rows)
      .def_property_readonly("type",
                             [](const model::Problem& p) { return model::ToString(p.type()); })
      .def("block", [](const model::Problem& p, BlockId id) {
             if (id < 0 || id >= p.num_blocks())
               throw py::index_error("block id " + std::to_string(id) + " out of range [0, " +
                                     std::to_string(p.num_blocks()) + ")");
             return BlockDict(p.block(id));
           }, py::arg("id"))
      .def("block_id", &model::Problem::block_id, py::arg("name"))
      .def("add_variables",
           [](model::Problem& p, const std::string& name, int size, std::optional<Vector> lower,
              std::optional<Vector> upper, std::optional<Vector> initial) {
             if (size <= 0)
               throw std::invalid_argument("add_variables('" + name + "'): size must be > 0, got " +
                                           std::to_string(size));
             return p.AddVariables(name, size, SizedVector(lower, size, -model::kInfinity, "lower"),
                                   SizedVector(upper, size, model::kInfinity, "upper"),
                                   SizedVector(initial, size, 0.0, "initial"));
           },
           py::arg("name"), py::arg("size"), py::arg("lower") = py::none(),
           py::arg("upper") = py::none(), py::arg("initial") = py::none(),
           "Adds a block of `size` variables; returns its id.")
      .def("set_variable_bounds",
           [](model::Problem& p, BlockId id, const Vector& lower, const Vector& upper) {
             p.SetVariableBounds(id, lower, upper);
           },
           py::arg("block"), py::arg("lower"), py::arg("upper"))
      .def("set_initial_values",
           [](model::Problem& p, BlockId id, const Vector& x) { p.SetInitialValues(id, x); },
           py::arg("block"), py::arg("initial"))
      .def("add_linear_constraint", &model::Problem::AddLinearConstraint,
           py::return_value_policy::reference_internal, py::arg("name"), py::arg("blocks"),
           py::arg("A"), py::arg("lower"), py::arg("upper"),
           "A: scipy.sparse (its pattern is the structure; values may change later).")
      .def("add_quadratic_cost", &model::Problem::AddQuadraticCost,
           py::return_value_policy::reference_internal, py::arg("name"), py::arg("blocks"),
           py::arg("P_upper"), py::arg("q"), py::arg("c") = 0.0)
      .def("add_nonlinear_constraint",
           [](model::Problem& p, const std::string& name, const std::vector<BlockId>& blocks,
              int rows, const std::vector<model::SparsityEntry>& jacobian_pattern,
              py::function evaluate, py::function jacobian, std::optional<Vector> lower,
              std::optional<Vector> upper) {
             auto term = std::make_shared<PyConstraint>(name, blocks, rows, jacobian_pattern,
                                                        std::move(evaluate), std::move(jacobian));
             term->lower = SizedVector(lower, rows, -model::kInfinity, "lower");
             term->upper = SizedVector(upper, rows, model::kInfinity, "upper");
             p.AddNonlinearConstraint(term);
           },
           py::arg("name"), py::arg("blocks"), py::arg("rows"), py::arg("jacobian_pattern"),
           py::arg("evaluate"), py::arg("jacobian"), py::arg("lower") = py::none(),
           py::arg("upper") = py::none(),
           "lower <= g(x_local) <= upper with g = evaluate(x_local) and the Jacobian's values "
           "jacobian(x_local) in jacobian_pattern order [(row, col), ...]. Slow: Python "
           "is called at every evaluation. No exact Hessian (Ipopt uses limited-memory).")
      .def("add_nonlinear_cost",
           [](model::Problem& p, const std::string& name, const std::vector<BlockId>& blocks,
              py::function evaluate, py::function gradient) {
             p.AddNonlinearCost(std::make_shared<PyCost>(name, blocks, std::move(evaluate),
                                                         std::move(gradient)));
           },
           py::arg("name"), py::arg("blocks"), py::arg("evaluate"), py::arg("gradient"))
      .def("linear_constraint",
           py::overload_cast<const std::string&>(&model::Problem::linear_constraint),
           py::return_value_policy::reference_internal, py::arg("name"))
      .def("quadratic_cost", py::overload_cast<const std::string&>(&model::Problem::quadratic_cost),
           py::return_value_policy::reference_internal, py::arg("name"))
      .def_property_readonly("linear_constraint_names",
                             [](const model::Problem& p) {
                               std::vector<std::string> n;
                               for (int i = 0; i < p.num_linear_constraints(); ++i)
                                 n.push_back(p.linear_constraint(i).name());
                               return n;
                             })
      .def_property_readonly("quadratic_cost_names",
                             [](const model::Problem& p) {
                               std::vector<std::string> n;
                               for (int i = 0; i < p.num_quadratic_costs(); ++i)
                                 n.push_back(p.quadratic_cost(i).name());
                               return n;
                             })
      .def("linear_row_offset", &model::Problem::linear_row_offset, py::arg("name"))
      .def("lower_to_qp",
           [](model::Problem& p) {
             const model::QpData& qp = p.LowerToQp();
             py::dict d;
             d["P"] = qp.P;
             d["q"] = qp.q;
             d["c"] = qp.r;
             d["A"] = qp.A;
             d["lower"] = qp.l;
             d["upper"] = qp.u;
             return d;
           },
           "The standard QP: min 1/2 x'Px + q'x + c, lower <= A x <= upper (P upper).")
      .def("block_value",
           [](const model::Problem& p, const model::Solution& s, const std::string& name) {
             return Vector(model::BlockValue(p, s, name));
           },
           py::arg("solution"), py::arg("name"));

  py::class_<PySolver>(m, "Solver", "A back-end made by name (solvers/registry.h).")
      .def_property_readonly("name", [](const PySolver& s) { return s.name; })
      .def("solve",
           [](PySolver& s, model::Problem& p, model::Solution* solution) {
             model::Solution local;
             model::Solution& out = solution ? *solution : local;
             {
               py::gil_scoped_release release;
               s.solver->Solve(p, &out);
             }
             return out;
           },
           py::arg("problem"), py::arg("solution") = nullptr,
           "Solves (without the GIL). `solution` is the warm start and is updated; returns "
           "a copy of the result.");

  m.def("make_solver",
        [](const std::string& name, const py::dict& options) {
          PySolver s{solvers::MakeSolver(name, OptionsFromDict(options)), name};
          return s;
        },
        py::arg("name"), py::arg("options") = py::dict(),
        "A solver by name with checked options (ValueError with the C++ message).");
  m.def("solver_names", &solvers::SolverNames);
  m.def("auto_solver_name", &solvers::AutoSolverName, py::arg("problem"));
  m.def("option_table",
        [](const std::string& name) {
          const model::OptionTable* t = solvers::OptionTableFor(name);
          if (!t) throw std::invalid_argument("no option table for solver '" + name + "'");
          py::list out;
          for (const model::OptionSpec& s : t->specs()) {
            py::dict d;
            d["name"] = s.name;
            d["type"] = s.type == model::OptionType::kInt      ? "int"
                        : s.type == model::OptionType::kDouble ? "double"
                                                               : "string";
            std::visit([&](const auto& v) { d["default"] = v; }, s.default_value);
            d["min"] = s.min;
            d["max"] = s.max;
            d["choices"] = s.choices;
            d["doc"] = s.doc;
            out.append(d);
          }
          return out;
        },
        py::arg("name"));
}

}  // namespace steplab::python
