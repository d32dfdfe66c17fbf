#include "model/solver_options.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace steplab::model {
namespace {

OptionTable Table() {
  OptionTable t("toy");
  t.Add({"tol", OptionType::kDouble, 1e-6, 0, 1, {}, "tolerance"});
  t.Add({"iters", OptionType::kInt, 10, 1, 100, {}, "iteration limit"});
  t.Add({"mode", OptionType::kString, std::string("fast"), 0, 0, {"fast", "exact"}, "mode"});
  return t;
}

void ExpectError(const SolverOptions& given, const std::string& needle) {
  try {
    Table().Resolve(given);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("toy"), std::string::npos) << e.what();
  }
}

TEST(OptionTable, DefaultsAndOverrides) {
  const SolverOptions o = Table().Resolve({{"iters", 20}, {"tol", 1}});
  EXPECT_EQ(GetInt(o, "iters"), 20);
  EXPECT_EQ(GetDouble(o, "tol"), 1.0);  // an int is accepted for a double
  EXPECT_EQ(GetString(o, "mode"), "fast");
  EXPECT_THROW(GetInt(o, "nope"), std::invalid_argument);
}

TEST(OptionTable, UnknownWrongTypeOutOfRangeBadChoice) {
  ExpectError({{"tolerance", 1e-3}}, "unknown option 'tolerance'");
  ExpectError({{"iters", 2.5}}, "expects a int");
  ExpectError({{"mode", 3}}, "expects a string");
  ExpectError({{"tol", std::string("x")}}, "expects a double");
  ExpectError({{"iters", 0}}, "out of range");
  ExpectError({{"tol", 2.0}}, "out of range");
  ExpectError({{"tol", std::numeric_limits<double>::quiet_NaN()}}, "out of range");
  ExpectError({{"mode", std::string("slow")}}, "expected one of fast|exact");
}

TEST(OptionTable, DescribeIsAMarkdownTable) {
  const std::string d = Table().Describe();
  EXPECT_NE(d.find("| option | type | default | range | meaning |"), std::string::npos);
  EXPECT_NE(d.find("| `iters` | int | 10 | [1, 100] | iteration limit |"), std::string::npos) << d;
  EXPECT_NE(d.find("| `mode` | string | \"fast\" | fast, exact | mode |"), std::string::npos) << d;
}

}  // namespace
}  // namespace steplab::model
