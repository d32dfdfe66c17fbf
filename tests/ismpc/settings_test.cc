// controller.ismpc settings: defaults, parsing, validation messages.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>

#include "ismpc/ismpc_settings.h"
#include "scenario/input_error.h"

namespace steplab::ismpc {
namespace {

IsmpcSettings Parse(const std::string& text) {
  const YAML::Node node = YAML::Load(text);
  scenario::YamlReader reader(node, "test.yaml", "controller.ismpc");
  return ParseIsmpcSettings(reader, node);
}

std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const scenario::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(IsmpcSettings, DefaultsAreThePapers) {
  const IsmpcSettings s = Parse("{}");
  EXPECT_EQ(s.tail, TailKind::kAnticipative);
  EXPECT_DOUBLE_EQ(s.horizon_s, 1.6);
  EXPECT_DOUBLE_EQ(s.preview_s, 3.2);
  EXPECT_EQ(s.control_samples(), 160);
  EXPECT_EQ(s.preview_samples(), 320);
  EXPECT_TRUE(s.timing_adaptation);
  EXPECT_TRUE(s.swing_reach);  // not the paper's: step_reach.h
}

TEST(IsmpcSettings, ParsesEveryKey) {
  const IsmpcSettings s = Parse(
      "{tail: periodic, horizon: 0.8, preview: 1.2, sampling_time: 0.02, beta: 100,"
      " formulation: condensed, residual: periodic, timing_adaptation: false,"
      " timing_margin: 0.01, swing_reach: false, solver: sparse,"
      " solver_options: {max_iter: 50, eps_abs: 1e-7}}");
  EXPECT_EQ(s.tail, TailKind::kPeriodic);
  EXPECT_EQ(s.control_samples(), 40);
  EXPECT_EQ(s.preview_samples(), 60);
  EXPECT_EQ(s.formulation, Formulation::kCondensed);
  EXPECT_EQ(s.residual, Residual::kPeriodic);
  EXPECT_FALSE(s.timing_adaptation);
  EXPECT_DOUBLE_EQ(s.timing_margin_m, 0.01);
  EXPECT_FALSE(s.swing_reach);
  EXPECT_EQ(s.solver, "sparse");
  EXPECT_EQ(std::get<int>(s.solver_options.at("max_iter")), 50);
  EXPECT_DOUBLE_EQ(std::get<double>(s.solver_options.at("eps_abs")), 1e-7);
}

TEST(IsmpcSettings, ParsesEveryFormulation) {
  for (const Formulation f :
       {Formulation::kCondensed, Formulation::kSparse, Formulation::kOffset}) {
    const std::string name = ToString(f);
    EXPECT_EQ(Parse("{formulation: " + name + "}").formulation, f) << name;
    EXPECT_EQ(ParseFormulation(name), f);
    EXPECT_NE(std::string(FormulationChoices()).find(name), std::string::npos);
    EXPECT_NE(std::string(FormulationHelp()).find(name), std::string::npos);
  }
  EXPECT_EQ(std::string(ToString(Formulation::kOffset)), "offset");
  EXPECT_NE(ErrorOf("{formulation: dense}").find("controller.ismpc.formulation"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{formulation: dense}").find("offset"), std::string::npos);
  try {
    ParseFormulation("dense");
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("condensed|sparse|offset"), std::string::npos);
  }
}

TEST(IsmpcSettings, BadValuesNameTheKey) {
  EXPECT_NE(ErrorOf("{tail: forever}").find("controller.ismpc.tail"), std::string::npos);
  EXPECT_NE(ErrorOf("{horizon: -1}").find("controller.ismpc.horizon"), std::string::npos);
  EXPECT_NE(ErrorOf("{horizon: 1.0, preview: 0.5}").find("preview"), std::string::npos);
  EXPECT_NE(ErrorOf("{horizon: 0.505}").find("horizon"), std::string::npos);
  EXPECT_NE(ErrorOf("{beta: 0}").find("beta"), std::string::npos);
  EXPECT_NE(ErrorOf("{unknown_key: 1}").find("unknown_key"), std::string::npos);
  const std::string reach = ErrorOf("{swing_reach: sometimes}");
  EXPECT_NE(reach.find("controller.ismpc.swing_reach"), std::string::npos) << reach;
  EXPECT_NE(reach.find("true or false"), std::string::npos) << reach;
  EXPECT_NE(ErrorOf("{solver_options: 3}").find("solver_options"), std::string::npos);
}

}  // namespace
}  // namespace steplab::ismpc
