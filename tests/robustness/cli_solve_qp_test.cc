// `steplab solve-qp` at its input boundary: corrupt, truncated or
// inconsistent MAT files, a non-convex P, bad flags. Each must exit with
// status 2, name the file (or flag) and what was expected on stderr, and
// leave no --json file behind. The inconsistent files are written here with
// matio directly (the variables of the Maros–Meszaros layout, one wrong).
#include <gtest/gtest.h>
#include <matio.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <ostream>
#include <sstream>
#include <utility>
#include <algorithm>
#include <string>
#include <vector>

#include "bad_input_files.h"
#include "model/qp_data.h"
#include "qp/mat_io.h"
#include "run_steplab.h"

namespace steplab::robustness {
namespace {

// ---- writing MAT files variable by variable --------------------------------

struct DenseVar {
  std::string name;
  std::vector<double> values;
  std::size_t rows, cols;
};
struct SparseVar {
  std::string name;
  std::size_t rows, cols;
  std::vector<mat_uint32_t> ir, jc;
  std::vector<double> values;
};

void Write(mat_t* mat, matvar_t* var) {
  ASSERT_NE(var, nullptr);
  ASSERT_EQ(Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE), 0);
  Mat_VarFree(var);
}

void WriteDense(mat_t* mat, DenseVar v) {
  std::size_t dims[2] = {v.rows, v.cols};
  Write(mat, Mat_VarCreate(v.name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, v.values.data(),
                           MAT_F_DONT_COPY_DATA));
}

void WriteSparse(mat_t* mat, SparseVar v) {
  mat_sparse_t sp{};
  sp.nzmax = static_cast<mat_uint32_t>(v.values.size());
  sp.ir = v.ir.data();
  sp.nir = static_cast<mat_uint32_t>(v.ir.size());
  sp.jc = v.jc.data();
  sp.njc = static_cast<mat_uint32_t>(v.jc.size());
  sp.data = v.values.data();
  sp.ndata = static_cast<mat_uint32_t>(v.values.size());
  std::size_t dims[2] = {v.rows, v.cols};
  Write(mat, Mat_VarCreate(v.name.c_str(), MAT_C_SPARSE, MAT_T_DOUBLE, 2, dims, &sp,
                           MAT_F_DONT_COPY_DATA));
}

// The variables of a valid 2-variable, 3-row QP (HS21-like): min ½xᵀPx + qᵀx
// s.t. l ≤ Ax ≤ u with the bounds as the last 2 rows of A.
struct MatQp {
  DenseVar n{"n", {2}, 1, 1}, m{"m", {3}, 1, 1};
  SparseVar P{"P", 2, 2, {0, 1}, {0, 1, 2}, {0.02, 2.0}};
  DenseVar q{"q", {0, 0}, 2, 1}, r{"r", {-100}, 1, 1};
  SparseVar A{"A", 3, 2, {0, 1, 0, 2}, {0, 2, 4}, {10, 1, -1, 1}};
  DenseVar l{"l", {10, 2, -50}, 3, 1}, u{"u", {1e20, 50, 50}, 3, 1};
};

void WriteMatQp(const std::string& path, const MatQp& qp) {
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  ASSERT_NE(mat, nullptr);
  WriteDense(mat, qp.n);
  WriteDense(mat, qp.m);
  WriteSparse(mat, qp.P);
  WriteDense(mat, qp.q);
  WriteDense(mat, qp.r);
  WriteSparse(mat, qp.A);
  WriteDense(mat, qp.l);
  WriteDense(mat, qp.u);
  Mat_Close(mat);
}

struct BadMatCase {
  const char* name;
  std::vector<std::string> fragments;  // besides the file name
  std::function<void(MatQp&)> change;
};

void PrintTo(const BadMatCase& c, std::ostream* os) { *os << c.name; }

const std::vector<BadMatCase>& BadMatCases() {
  static const std::vector<BadMatCase> cases = {
      {"q_too_long", {"q: expected a dense real vector of 2 entries"},
       [](MatQp& qp) { qp.q = {"q", {0, 0, 0}, 3, 1}; }},
      {"l_too_short", {"l: expected a dense real vector of 3 entries"},
       [](MatQp& qp) { qp.l = {"l", {10, 2}, 2, 1}; }},
      {"A_wrong_columns", {"A: expected a 3x2 sparse real matrix"},
       [](MatQp& qp) { qp.A = {"A", 3, 3, {0, 1, 0, 2}, {0, 2, 4, 4}, {10, 1, -1, 1}}; }},
      {"P_not_square", {"P: expected a 2x2 sparse real matrix"},
       [](MatQp& qp) { qp.P = {"P", 2, 3, {0, 1}, {0, 1, 2, 2}, {0.02, 2.0}}; }},
      {"P_dense", {"P: expected a 2x2 sparse real matrix"},
       [](MatQp&) {}},  // replaced below: P written dense
      {"n_fractional", {"n: expected a non-negative integer"},
       [](MatQp& qp) { qp.n = {"n", {2.5}, 1, 1}; }},
      {"n_negative", {"n: expected a non-negative integer"},
       [](MatQp& qp) { qp.n = {"n", {-2}, 1, 1}; }},
      {"m_nan", {"m:"}, [](MatQp& qp) { qp.m = {"m", {std::nan("")}, 1, 1}; }},
      {"q_nan", {"q: expected finite values"},
       [](MatQp& qp) { qp.q = {"q", {std::nan(""), 0}, 2, 1}; }},
      {"u_nan", {"u: expected no NaN"},
       [](MatQp& qp) { qp.u = {"u", {1e20, std::nan(""), 50}, 3, 1}; }},
      {"P_inf", {"P: expected finite values"},
       [](MatQp& qp) { qp.P.values = {HUGE_VAL, 2.0}; }},
      {"P_not_symmetric", {"P: expected a symmetric matrix"},
       [](MatQp& qp) { qp.P = {"P", 2, 2, {0, 1, 0, 1}, {0, 2, 4}, {1, 0.5, -0.5, 1}}; }},
      {"l_above_u", {"expected l <= u"}, [](MatQp& qp) { qp.l.values[1] = 60; }},
      // l = u = ±inf: "equal to infinity" has no feasible x (ValidateQpData).
      {"l_u_plus_inf", {"l(1) = 1e+20", "a lower bound of +infinity admits no x"},
       [](MatQp& qp) { qp.l.values[1] = qp.u.values[1] = 1e20; }},
      {"l_u_minus_inf", {"u(1) = -1e+20", "an upper bound of -infinity admits no x"},
       [](MatQp& qp) { qp.l.values[1] = qp.u.values[1] = -1e20; }},
      {"row_index_out_of_range", {"A: expected row indices below 3"},
       [](MatQp& qp) { qp.A.ir = {0, 7, 0, 2}; }},
  };
  return cases;
}

void WriteCase(const BadMatCase& c, const std::string& path) {
  MatQp qp;
  c.change(qp);
  if (std::string(c.name) == "P_dense") {
    mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
    ASSERT_NE(mat, nullptr);
    WriteDense(mat, qp.n);
    WriteDense(mat, qp.m);
    WriteDense(mat, {"P", {0.02, 0, 0, 2}, 2, 2});
    WriteDense(mat, qp.q);
    WriteDense(mat, qp.r);
    WriteSparse(mat, qp.A);
    WriteDense(mat, qp.l);
    WriteDense(mat, qp.u);
    Mat_Close(mat);
    return;
  }
  WriteMatQp(path, qp);
}

void ExpectSolveQpRejects(const std::string& file, const std::vector<std::string>& extra,
                          std::vector<std::string> fragments, const std::string& dir) {
  const std::string json = dir + "/result.json";
  std::vector<std::string> args = {"solve-qp", file, "--json", json};
  args.insert(args.end(), extra.begin(), extra.end());
  const ProcessResult r = RunSteplab(args, dir);
  SCOPED_TRACE("steplab solve-qp " + file + "\nstdout: " + r.out + "\nstderr: " + r.err);
  EXPECT_EQ(r.exit_status, 2);
  for (const auto& f : fragments)
    EXPECT_NE(r.err.find(f), std::string::npos) << "expected '" << f << "' on stderr";
  EXPECT_EQ(r.err.find("Sanitizer"), std::string::npos);
  EXPECT_EQ(r.err.find("runtime error"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(json)) << "wrote " << json;
}

// The valid file is solved (so that the rejections below are not an artefact
// of a broken command).
TEST(SolveQp, TheValidBaseFileIsSolved) {
  const std::string dir = FreshDir("solve_qp_valid");
  WriteMatQp(dir + "/HS21LIKE.mat", MatQp{});
  const ProcessResult r = RunSteplab({"solve-qp", dir + "/HS21LIKE.mat", "--json",
                                      dir + "/result.json"}, dir);
  EXPECT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("HS21LIKE"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/result.json"));
}

class SolveQpBadMat : public testing::TestWithParam<BadMatCase> {};

TEST_P(SolveQpBadMat, ExitsWithStatus2NamingFileAndVariable) {
  const std::string dir = FreshDir(std::string("solve_qp_") + GetParam().name);
  const std::string file = dir + "/" + GetParam().name + ".mat";
  WriteCase(GetParam(), file);
  std::vector<std::string> fragments = GetParam().fragments;
  fragments.push_back(file);
  ExpectSolveQpRejects(file, {}, fragments, dir);
}

INSTANTIATE_TEST_SUITE_P(Table, SolveQpBadMat, testing::ValuesIn(BadMatCases()),
                         [](const auto& info) { return std::string(info.param.name); });

// The row l = u = +inf was "solved" by sparse and pdas: every solver refuses
// it now, before running.
class SolveQpInfiniteEquality : public testing::TestWithParam<std::string> {};

TEST_P(SolveQpInfiniteEquality, EverySolverRefusesIt) {
  const std::string dir = FreshDir("solve_qp_inf_eq_" + GetParam());
  const std::string file = dir + "/INFEQ.mat";
  MatQp qp;
  qp.l.values[1] = qp.u.values[1] = 1e20;
  WriteMatQp(file, qp);
  ExpectSolveQpRejects(file, {"--solver", GetParam()},
                       {file, "l(1) = 1e+20", "lower bound of +infinity"}, dir);
}

INSTANTIATE_TEST_SUITE_P(Solvers, SolveQpInfiniteEquality,
                         testing::Values("sparse", "dense", "pdas", "ipopt"),
                         [](const auto& info) { return std::string(info.param); });

// The corrupt and truncated files of tests/data/bad_inputs/mat/.
class SolveQpCorruptFile : public testing::TestWithParam<std::string> {};

TEST_P(SolveQpCorruptFile, ExitsWithStatus2NamingTheFile) {
  const std::string dir = FreshDir(FileName(GetParam()));
  std::vector<std::string> fragments = ExpectedFragments(GetParam());
  fragments.push_back(GetParam());
  ExpectSolveQpRejects(GetParam(), {}, fragments, dir);
}

INSTANTIATE_TEST_SUITE_P(Files, SolveQpCorruptFile,
                         testing::ValuesIn(BadInputFiles("mat", ".mat")),
                         [](const auto& info) {
                           std::string s = FileName(info.param);
                           for (char& c : s)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return s;
                         });

// min ½(−x0² + x1²) under box bounds: P is indefinite, which the QP solvers
// must refuse rather than return a stationary point as "solved".
class SolveQpNonConvex : public testing::TestWithParam<std::string> {};

TEST_P(SolveQpNonConvex, ExitsWithStatus2SayingPIsNotConvex) {
  const std::string dir = FreshDir("solve_qp_nonconvex_" + GetParam());
  MatQp qp;
  qp.P = {"P", 2, 2, {0, 1}, {0, 1, 2}, {-1.0, 1.0}};
  const std::string file = dir + "/NONCONVEX.mat";
  WriteMatQp(file, qp);
  ExpectSolveQpRejects(file, {"--solver", GetParam()}, {file, "convex"}, dir);
}

INSTANTIATE_TEST_SUITE_P(Solvers, SolveQpNonConvex, testing::Values("sparse", "dense"),
                         [](const auto& info) { return info.param; });

TEST(SolveQp, BadFlagsAndPaths) {
  const std::string dir = FreshDir("solve_qp_flags");
  const std::string good = dir + "/GOOD.mat";
  WriteMatQp(good, MatQp{});
  std::filesystem::create_directories(dir + "/empty_dir");
  struct Case {
    const char* name;
    std::string path;
    std::vector<std::string> extra, fragments;
  };
  const std::vector<Case> cases = {
      {"solver_nope", good, {"--solver", "nope"}, {"--solver", "nope"}},
      {"eps_negative", good, {"--eps", "-1"}, {"--eps"}},
      {"eps_nan", good, {"--eps", "nan"}, {"--eps"}},
      {"eps_inf", good, {"--eps", "inf"}, {"--eps"}},
      {"time_limit_negative", good, {"--time-limit", "-1"}, {"--time-limit"}},
      {"time_limit_nan", good, {"--time-limit", "nan"}, {"--time-limit"}},
      {"missing_file", dir + "/missing.mat", {}, {"missing.mat"}},
      // --option KEY=VALUE, typed and checked by the back-end's table.
      {"option_no_value", good, {"--option", "tolerance"}, {"--option 'tolerance'", "KEY=VALUE"}},
      {"option_unknown", good, {"--option", "tolerence=1e-8"}, {"tolerence", "known: tolerance"}},
      {"option_old_name", good, {"--option", "eps_abs=1e-8"}, {"eps_abs", "use 'tolerance'"}},
      {"option_not_an_int", good, {"--solver", "pdas", "--option", "max_iterations=2.5"},
       {"max_iterations", "expects an int"}},
      {"option_out_of_range", good, {"--solver", "dense", "--option", "tolerance=2"},
       {"tolerance", "out of range"}},
      {"option_twice", good, {"--option", "max_iterations=3", "--option", "max_iterations=4"},
       {"max_iterations", "given twice"}},
      {"option_warm_start_yes", good, {"--solver", "ipopt", "--option", "warm_start=yes"},
       {"warm_start", "expects an int"}},
      {"option_bad_scope", good, {"--solver", "auto", "--option", "nope.tolerance=1e-8"},
       {"nope.tolerance", "<back-end>.<option>"}},
      {"option_unscoped_specific", good, {"--solver", "auto", "--option", "eps_rel=0"},
       {"eps_rel", "<back-end>.<option>"}},
      {"option_ipopt_unknown", good, {"--solver", "ipopt", "--option", "no_such_option=1"},
       {"no_such_option"}},
      {"time_limit_twice", good, {"--time-limit", "1", "--option", "time_limit_s=2"},
       {"--time-limit", "time_limit_s"}},
      {"repeat_zero", good, {"--repeat", "0"}, {"--repeat"}},
      {"empty_dir", dir + "/empty_dir", {}, {"empty_dir", "expected a directory with .mat"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string run_dir = dir + "/" + c.name;
    std::filesystem::create_directories(run_dir);
    ExpectSolveQpRejects(c.path, c.extra, c.fragments, run_dir);
  }
}

// The tokens of the table row of `name` in solve-qp's stdout (empty if none).
std::vector<std::string> RowOf(const std::string& out, const std::string& name) {
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string t; words >> t;) w.push_back(t);
    if (!w.empty() && w[0] == name) return w;
  }
  return {};
}

// Columns of a row: name n m status iter primal dual gap objective time_s ok ...
constexpr int kStatus = 3, kObjective = 8, kTime = 9, kOk = 10;

// Files of one structure (A1, A2, A3: new q and bounds) and one of another
// (B: row 0 without x1).
void WriteChain(const std::string& dir) {
  WriteMatQp(dir + "/A1.mat", MatQp{});
  MatQp a2;
  a2.q.values = {1, -1};
  WriteMatQp(dir + "/A2.mat", a2);
  MatQp a3;
  a3.l.values[1] = 3;
  WriteMatQp(dir + "/A3.mat", a3);
  MatQp b;
  b.A = {"A", 3, 2, {0, 1, 2}, {0, 2, 3}, {10, 1, 1}};
  WriteMatQp(dir + "/B.mat", b);
}

// --warm: the files in the order given, one solver, each started from the
// previous solution; the answers are those of cold solves.
TEST(SolveQp, WarmChainIsSolvedInFileOrderFromThePreviousSolution) {
  const std::string dir = FreshDir("solve_qp_warm");
  WriteChain(dir);
  const std::vector<std::string> files = {dir + "/A1.mat", dir + "/A2.mat", dir + "/B.mat",
                                          dir + "/A3.mat"};
  for (const char* solver : {"dense", "pdas", "sparse", "ipopt", "auto"}) {
    SCOPED_TRACE(solver);
    std::vector<std::string> warm = {"solve-qp"}, cold = {"solve-qp"};
    warm.insert(warm.end(), files.begin(), files.end());
    cold.insert(cold.end(), files.begin(), files.end());
    for (auto* v : {&warm, &cold}) v->insert(v->end(), {"--solver", solver});
    warm.push_back("--warm");
    const ProcessResult w = RunSteplab(warm, dir), c = RunSteplab(cold, dir);
    ASSERT_EQ(w.exit_status, 0) << w.err;
    ASSERT_EQ(c.exit_status, 0) << c.err;
    const std::vector<std::pair<const char*, const char*>> expected = {
        {"A1", "cold"}, {"A2", "warm"}, {"B", "cold"}, {"A3", "cold"}};
    for (const auto& [name, start] : expected) {
      SCOPED_TRACE(name);
      const auto rw = RowOf(w.out, name), rc = RowOf(c.out, name);
      ASSERT_GT(rw.size(), static_cast<size_t>(kOk + 1)) << w.out;
      ASSERT_GT(rc.size(), static_cast<size_t>(kOk)) << c.out;
      EXPECT_EQ(rw[kStatus], "solved");
      EXPECT_EQ(rw[kOk], "yes");
      EXPECT_EQ(rw[kOk + 1], start);
      const double fw = std::stod(rw[kObjective]), fc = std::stod(rc[kObjective]);
      EXPECT_NEAR(fw, fc, 1e-6 * std::max(1.0, std::abs(fc)));
    }
    // In file order: A1 before A2 before B before A3.
    EXPECT_LT(w.out.find("A1 "), w.out.find("A2 "));
    EXPECT_LT(w.out.find("A2 "), w.out.find("B "));
    EXPECT_LT(w.out.find("B "), w.out.find("A3 "));
    EXPECT_NE(w.out.find("total: 4 / 4 solved"), std::string::npos) << w.out;
    EXPECT_NE(w.out.find("warm chain"), std::string::npos) << w.out;
  }
}

// A bad file anywhere in a chain stops it before any output.
TEST(SolveQp, WarmChainWithABadFileIsBadInput) {
  const std::string dir = FreshDir("solve_qp_warm_bad");
  WriteChain(dir);
  MatQp bad;
  bad.l.values[1] = 60;  // l > u
  WriteMatQp(dir + "/BAD.mat", bad);
  const std::string json = dir + "/result.json";
  const ProcessResult r = RunSteplab(
      {"solve-qp", dir + "/A1.mat", dir + "/BAD.mat", "--warm", "--json", json}, dir);
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("BAD.mat"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(std::filesystem::exists(json));
}

// --repeat: the median time and its extremes, in order; --option reaches the
// back-end (an iteration limit of 1 stops the interior point).
TEST(SolveQp, RepeatReportsMedianMinMaxAndOptionsReachTheBackEnd) {
  const std::string dir = FreshDir("solve_qp_repeat");
  WriteMatQp(dir + "/A1.mat", MatQp{});
  const ProcessResult r = RunSteplab({"solve-qp", dir + "/A1.mat", "--repeat", "3"}, dir);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const auto row = RowOf(r.out, "A1");
  ASSERT_GE(row.size(), static_cast<size_t>(kOk + 3)) << r.out;
  const double median = std::stod(row[kTime]), lo = std::stod(row[kOk + 1]),
               hi = std::stod(row[kOk + 2]);
  EXPECT_LE(lo, median);
  EXPECT_LE(median, hi);
  EXPECT_NE(r.out.find("min_s"), std::string::npos);

  const ProcessResult limited =
      RunSteplab({"solve-qp", dir + "/A1.mat", "--option", "max_iterations=1"}, dir);
  ASSERT_EQ(limited.exit_status, 0) << limited.err;
  EXPECT_EQ(RowOf(limited.out, "A1")[kStatus], "iteration_limit") << limited.out;
  // Scoped under auto: only the named back-end's limit (dense here).
  const ProcessResult scoped = RunSteplab(
      {"solve-qp", dir + "/A1.mat", "--solver", "auto", "--option", "pdas.max_iterations=1"},
      dir);
  ASSERT_EQ(scoped.exit_status, 0) << scoped.err;
  EXPECT_EQ(RowOf(scoped.out, "A1")[kStatus], "solved") << scoped.out;
  EXPECT_EQ(RowOf(scoped.out, "A1").back(), "dense") << scoped.out;
}

TEST(SolveQp, HelpExplainsOptionsAndUnits) {
  const ProcessResult r = RunSteplab({"solve-qp", "--help"}, FreshDir("solve_qp_help"));
  EXPECT_EQ(r.exit_status, 0);
  for (const char* f : {"--option", "--repeat", "--warm", "seconds", "tolerance=",
                        "pdas.max_iterations"})
    EXPECT_NE(r.out.find(f), std::string::npos) << f << " not in\n" << r.out;
}

}  // namespace
}  // namespace steplab::robustness
