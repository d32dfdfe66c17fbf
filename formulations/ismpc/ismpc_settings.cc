#include "ismpc/ismpc_settings.h"

#include <cmath>
#include <stdexcept>

#include "scenario/input_error.h"

namespace steplab::ismpc {
namespace {

bool IsMultiple(double t, double delta) {
  const double n = std::round(t / delta);
  return n >= 1 && std::abs(n * delta - t) <= 1e-9 * std::max(1.0, t);
}

}  // namespace

const char* ToString(TailKind tail) {
  switch (tail) {
    case TailKind::kTruncated:
      return "truncated";
    case TailKind::kPeriodic:
      return "periodic";
    case TailKind::kAnticipative:
      return "anticipative";
  }
  return "?";
}

const char* ToString(Formulation formulation) {
  switch (formulation) {
    case Formulation::kCondensed:
      return "condensed";
    case Formulation::kSparse:
      return "sparse";
    case Formulation::kOffset:
      return "offset";
  }
  return "?";
}

const char* FormulationChoices() { return "condensed|sparse|offset"; }

const char* FormulationHelp() {
  return "IS-MPC QP formulation (same minimiser): condensed (ZMP velocities, the paper's), "
         "sparse (plus ZMP samples and their integration), offset (ZMP offsets in the foot "
         "frame: the ZMP box is variable bounds)";
}

const char* ToString(Residual residual) {
  return residual == Residual::kTruncated ? "truncated" : "periodic";
}

TailKind ParseTailKind(const std::string& text) {
  if (text == "truncated") return TailKind::kTruncated;
  if (text == "periodic") return TailKind::kPeriodic;
  if (text == "anticipative") return TailKind::kAnticipative;
  throw std::invalid_argument("tail: expected truncated|periodic|anticipative, got '" + text + "'");
}

Formulation ParseFormulation(const std::string& text) {
  if (text == "condensed") return Formulation::kCondensed;
  if (text == "sparse") return Formulation::kSparse;
  if (text == "offset") return Formulation::kOffset;
  throw std::invalid_argument(std::string("formulation: expected ") + FormulationChoices() +
                              ", got '" + text + "'");
}

Residual ParseResidual(const std::string& text) {
  if (text == "truncated") return Residual::kTruncated;
  if (text == "periodic") return Residual::kPeriodic;
  throw std::invalid_argument("residual: expected truncated|periodic, got '" + text + "'");
}

int IsmpcSettings::control_samples() const {
  return static_cast<int>(std::lround(horizon_s / sampling_s));
}
int IsmpcSettings::preview_samples() const {
  return static_cast<int>(std::lround(preview_s / sampling_s));
}

void ValidateIsmpcSettings(const IsmpcSettings& s, const std::string& where) {
  auto fail = [&](const std::string& key, const std::string& expected, double got) {
    throw scenario::InputError(where + ": " + key + ": expected " + expected + ", got " +
                               std::to_string(got));
  };
  if (!(s.sampling_s > 0 && s.sampling_s <= 0.1)) {
    fail("sampling_time", "a number in (0, 0.1] s", s.sampling_s);
  }
  if (!(s.horizon_s > 0 && s.horizon_s <= 10) || !IsMultiple(s.horizon_s, s.sampling_s)) {
    fail("horizon", "a multiple of sampling_time in (0, 10] s", s.horizon_s);
  }
  if (!(s.preview_s >= s.horizon_s - 1e-12 && s.preview_s <= 20) ||
      !IsMultiple(s.preview_s, s.sampling_s)) {
    fail("preview", "a multiple of sampling_time in [horizon, 20] s", s.preview_s);
  }
  if (!(s.beta > 0 && s.beta <= 1e12)) fail("beta", "a number in (0, 1e12]", s.beta);
  if (!(s.timing_margin_m >= 0 && s.timing_margin_m <= 0.5)) {
    fail("timing_margin", "a number in [0, 0.5] m", s.timing_margin_m);
  }
  if (s.solver.empty()) {
    throw scenario::InputError(where + ": solver: expected a solver name, got ''");
  }
}

const char* ToString(ZmpState z) {
  switch (z) {
    case ZmpState::kAuto: return "auto";
    case ZmpState::kMeasured: return "measured";
    case ZmpState::kCommanded: return "commanded";
  }
  return "?";
}

ZmpState ParseZmpState(const std::string& text) {
  if (text == "auto") return ZmpState::kAuto;
  if (text == "measured") return ZmpState::kMeasured;
  if (text == "commanded") return ZmpState::kCommanded;
  throw std::invalid_argument("zmp_state: expected auto|measured|commanded, got '" + text + "'");
}

IsmpcSettings ParseIsmpcSettings(scenario::YamlReader& r, const YAML::Node& section) {
  IsmpcSettings s;
  s.tail =
      ParseTailKind(r.String("tail", ToString(s.tail), {"truncated", "periodic", "anticipative"}));
  s.sampling_s = r.Double("sampling_time", s.sampling_s, 0.0, 0.1, /*open_min=*/true);
  s.horizon_s = r.Double("horizon", s.horizon_s, 0.0, 10.0, /*open_min=*/true);
  s.preview_s = r.Double("preview", std::max(s.preview_s, s.horizon_s), 0.0, 20.0, true);
  s.beta = r.Double("beta", s.beta, 0.0, 1e12, /*open_min=*/true);
  s.formulation = ParseFormulation(
      r.String("formulation", ToString(s.formulation), {"condensed", "sparse", "offset"}));
  s.residual = ParseResidual(r.String("residual", ToString(s.residual), {"truncated", "periodic"}));
  s.timing_adaptation = r.Bool("timing_adaptation", s.timing_adaptation);
  s.timing_margin_m = r.Double("timing_margin", s.timing_margin_m, 0.0, 0.5);
  s.swing_reach = r.Bool("swing_reach", s.swing_reach);
  s.zmp_state = ParseZmpState(
      r.String("zmp_state", ToString(s.zmp_state), {"auto", "measured", "commanded"}));
  s.solver = r.String("solver", s.solver);
  if (r.Has("solver_options")) {
    r.Child("solver_options");  // marks the key as read; the values follow
    const YAML::Node options = section["solver_options"];
    if (!options.IsMap()) r.Fail("solver_options", "a mapping of solver option names");
    for (const auto& kv : options) {
      const std::string name = kv.first.as<std::string>();
      const YAML::Node& v = kv.second;
      if (!v.IsScalar()) r.Fail("solver_options." + name, "a number or a string");
      const std::string text = v.Scalar();
      try {
        std::size_t used = 0;
        const long i = std::stol(text, &used);
        if (used == text.size()) {
          s.solver_options[name] = static_cast<int>(i);
          continue;
        }
      } catch (const std::exception&) {
      }
      try {
        std::size_t used = 0;
        const double d = std::stod(text, &used);
        if (used == text.size()) {
          s.solver_options[name] = d;
          continue;
        }
      } catch (const std::exception&) {
      }
      s.solver_options[name] = text;
    }
  }
  r.Finish();
  ValidateIsmpcSettings(s, r.file() + ": controller.ismpc");
  return s;
}

}  // namespace steplab::ismpc
