// Option checking of IpoptSolver (unknown name, wrong type, out of range,
// options steplab manages) and the ipopt.opt policy.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "hs071.h"
#include "ipopt/ipopt_solver.h"
#include "model/problem.h"

namespace steplab::ipopt {
namespace {

using model::SolveStatus;
using model::SolverOptions;

// Expects std::invalid_argument whose message contains `needle`.
void ExpectRejected(const SolverOptions& options, const std::string& needle) {
  try {
    IpoptSolver solver(options);
    ADD_FAILURE() << "accepted; expected an error mentioning '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(IpoptOptions, DefaultsAreSteplabsTable) {
  IpoptSolver solver;
  const SolverOptions& o = solver.options();
  EXPECT_EQ(model::GetDouble(o, "tolerance"), 0.0);  // 0: Ipopt's own tests
  EXPECT_EQ(model::GetInt(o, "max_iterations"), 3000);
  EXPECT_EQ(model::GetDouble(o, "time_limit_s"), 0.0);
  EXPECT_EQ(model::GetInt(o, "print_level"), 0);
  EXPECT_EQ(model::GetString(o, "linear_solver"), "mumps");
  EXPECT_EQ(model::GetString(o, "sb"), "yes");
  EXPECT_EQ(model::GetInt(o, "warm_start"), 0);
  EXPECT_EQ(model::GetString(o, "option_file"), "");
  EXPECT_EQ(model::GetString(o, "hessian_approximation"), "auto");
  // Describe() produces the table pasted into docs/ipopt.md.
  const std::string table = IpoptSolver::Options().Describe();
  EXPECT_NE(table.find("| `max_iterations` | int | 3000 |"), std::string::npos) << table;
  for (const char* common : model::kCommonOptions)
    EXPECT_TRUE(IpoptSolver::Options().Has(common)) << common;
}

TEST(IpoptOptions, UnknownNameIsAnError) {
  ExpectRejected({{"tolerence", 1e-6}}, "unknown option 'tolerence'");
  ExpectRejected({{"max_iteration", 10}}, "unknown option 'max_iteration'");
}

// The common options and the Ipopt options they set: one of the two.
TEST(IpoptOptions, CommonOptionAndItsIpoptOptionTogetherAreAnError) {
  ExpectRejected({{"tolerance", 1e-6}, {"tol", 1e-7}}, "'tol' and the common option 'tolerance'");
  ExpectRejected({{"tolerance", 1e-6}, {"constr_viol_tol", 1e-7}}, "'tolerance'");
  ExpectRejected({{"max_iterations", 5}, {"max_iter", 6}}, "'max_iterations'");
  // Ipopt's own names alone remain reachable.
  EXPECT_NO_THROW(IpoptSolver({{"tol", 1e-9}, {"max_iter", 50}, {"max_cpu_time", 10.0}}));
}

// tolerance > 0 bounds Ipopt's unscaled residuals: the returned point's
// residuals (evaluated by steplab) are within it.
TEST(IpoptOptions, ToleranceBoundsTheResiduals) {
  for (double tolerance : {1e-4, 1e-9}) {
    model::Problem p;
    examples::hs071::AddHs071(&p);
    IpoptSolver solver({{"tolerance", tolerance}, {"bound_relax_factor", 0.0}});
    model::Solution s;
    ASSERT_EQ(solver.Solve(p, &s), SolveStatus::kSolved) << tolerance;
    EXPECT_LE(s.primal_residual, tolerance);
    EXPECT_LE(s.dual_residual, tolerance);
    EXPECT_LE(s.duality_gap, tolerance);
  }
}

// time_limit_s is a wall-time limit checked after each iteration (1 ns:
// exceeded by the first one, whatever the machine's speed).
TEST(IpoptOptions, TimeLimitStopsIpoptWithTimeLimit) {
  model::Problem p;
  examples::hs071::AddHs071(&p);
  IpoptSolver solver({{"time_limit_s", 1e-9}});
  model::Solution s;
  EXPECT_EQ(solver.Solve(p, &s), SolveStatus::kTimeLimit);
  EXPECT_STREQ(s.solver_status, "Maximum_WallTime_Exceeded");
  EXPECT_NE(std::string(s.message).find("time_limit_s = 1e-09"), std::string::npos) << s.message;
  // The same solver without the limit reached solves (no state left behind).
  IpoptSolver unlimited;
  EXPECT_EQ(unlimited.Solve(p, &s), SolveStatus::kSolved);
}

TEST(IpoptOptions, MaxIterationsStopsIpopt) {
  model::Problem p;
  examples::hs071::AddHs071(&p);
  IpoptSolver solver({{"max_iterations", 2}});
  model::Solution s;
  EXPECT_EQ(solver.Solve(p, &s), SolveStatus::kIterationLimit);
  EXPECT_EQ(s.iterations, 2);
  EXPECT_NE(std::string(s.message).find("Maximum_Iterations_Exceeded"), std::string::npos)
      << s.message;
}

TEST(IpoptOptions, WrongTypeIsAnError) {
  ExpectRejected({{"tol", std::string("small")}}, "'tol' expects a number");
  ExpectRejected({{"tolerance", std::string("small")}}, "'tolerance' expects a double");
  ExpectRejected({{"max_iterations", 2.5}}, "'max_iterations' expects a int");
  ExpectRejected({{"max_iter", 2.5}}, "'max_iter' expects an int");
  // warm_start is an int 0/1 for every back-end.
  ExpectRejected({{"warm_start", std::string("yes")}}, "'warm_start' expects a int");
  // Pass-through Ipopt options are checked against Ipopt's registry.
  ExpectRejected({{"mu_init", std::string("big")}}, "'mu_init' expects a number");
  ExpectRejected({{"max_soc", 1.5}}, "'max_soc' expects an int");
  ExpectRejected({{"mu_strategy", 3}}, "'mu_strategy' expects a string");
}

TEST(IpoptOptions, OutOfRangeIsAnError) {
  ExpectRejected({{"print_level", 13}}, "out of range");
  ExpectRejected({{"max_iterations", -1}}, "out of range");
  ExpectRejected({{"max_iter", -1}}, "out of Ipopt's range");
  ExpectRejected({{"tol", 0.0}}, "out of Ipopt's range");  // Ipopt: tol > 0
  ExpectRejected({{"mu_init", -1.0}}, "out of Ipopt's range");
  ExpectRejected({{"warm_start", 2}}, "out of range");
  ExpectRejected({{"time_limit_s", -1.0}}, "out of range");
  ExpectRejected({{"mu_strategy", std::string("fast")}}, "expected one of monotone|adaptive");
  ExpectRejected({{"linear_solver", std::string("umfpack")}}, "'linear_solver'");
}

TEST(IpoptOptions, OptionsSteplabManagesAreErrors) {
  for (const std::string& name : IpoptSolver::ManagedIpoptOptions())
    ExpectRejected({{name, std::string("yes")}}, "is set by steplab");
  ExpectRejected({{"option_file_name", std::string("ipopt.opt")}}, "'option_file'");
  ExpectRejected({{"warm_start_init_point", std::string("yes")}}, "'warm_start'");
}

TEST(IpoptOptions, ValidPassThroughOptionsAreAccepted) {
  IpoptSolver solver({{"mu_strategy", std::string("adaptive")},
                      {"acceptable_tol", 1e-5},
                      {"mu_init", 1},  // an int is accepted where Ipopt expects a number
                      {"max_soc", 2}});
  EXPECT_EQ(model::GetString(solver.options(), "mu_strategy"), "adaptive");
  model::Problem p;
  examples::hs071::AddHs071(&p);
  model::Solution s;
  EXPECT_EQ(solver.Solve(p, &s), SolveStatus::kSolved);
}

// Runs the test body in a fresh temporary working directory.
class InTempDir : public testing::Test {
 protected:
  void SetUp() override {
    old_ = std::filesystem::current_path();
    dir_ = std::filesystem::temp_directory_path() /
           ("steplab_ipopt_opt_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    std::filesystem::current_path(dir_);
  }
  void TearDown() override {
    std::filesystem::current_path(old_);
    std::filesystem::remove_all(dir_);
  }
  void Write(const std::string& name, const std::string& text) { std::ofstream(name) << text; }
  std::filesystem::path old_, dir_;
};

// A bogus ipopt.opt in the working directory: tol 0.5 and one iteration.
const char* const kBogus = "tol 0.5\nmax_iter 1\nprint_level 5\n";

TEST_F(InTempDir, IpoptOptInTheWorkingDirectoryIsIgnored) {
  Write("ipopt.opt", kBogus);
  model::Problem p;
  examples::hs071::AddHs071(&p);
  model::Solution s;
  testing::internal::CaptureStdout();
  IpoptSolver solver;
  solver.Solve(p, &s);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(s.status, SolveStatus::kSolved);
  EXPECT_EQ(s.iterations, 8);  // as without the file (it would stop after 1)
  EXPECT_NEAR(s.objective, 17.0140171, 1e-6);
  EXPECT_EQ(out, "");  // print_level 5 from the file would print the log
}

TEST_F(InTempDir, AnExplicitOptionFileIsRead) {
  Write("ipopt.opt", kBogus);
  model::Problem p;
  examples::hs071::AddHs071(&p);
  model::Solution s;
  testing::internal::CaptureStdout();
  IpoptSolver solver({{"option_file", std::string("ipopt.opt")}});
  solver.Solve(p, &s);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(s.status, SolveStatus::kIterationLimit);  // max_iter 1 from the file
  EXPECT_EQ(s.iterations, 1);
  EXPECT_NE(out.find("iter"), std::string::npos);  // print_level 5 from the file
}

TEST_F(InTempDir, ExplicitOptionsWinOverTheOptionFile) {
  Write("my.opt", kBogus);
  model::Problem p;
  examples::hs071::AddHs071(&p);
  model::Solution s;
  IpoptSolver solver({{"option_file", std::string("my.opt")},
                      {"max_iter", 100},
                      {"tol", 1e-8},
                      {"print_level", 0}});
  testing::internal::CaptureStdout();
  solver.Solve(p, &s);
  testing::internal::GetCapturedStdout();
  EXPECT_EQ(s.status, SolveStatus::kSolved);
  EXPECT_EQ(s.iterations, 8);
}

TEST_F(InTempDir, UnreadableOrInvalidOptionFileIsAnError) {
  ExpectRejected({{"option_file", std::string("missing.opt")}}, "cannot be read");
  Write("bad.opt", "no_such_ipopt_option 3\n");
  ExpectRejected({{"option_file", std::string("bad.opt")}}, "bad.opt");
  Write("managed.opt", "# a comment\nhessian_constant yes  # constant for an NLP?\n");
  ExpectRejected({{"option_file", std::string("managed.opt")}}, "sets 'hessian_constant'");
  Write("odd.opt", "tol\n");
  ExpectRejected({{"option_file", std::string("odd.opt")}}, "has no value");
}

}  // namespace
}  // namespace steplab::ipopt
