// libFuzzer target: the scenario loader (lib/scenario) on arbitrary text.
//
// The property (issue 10): ParseScenario either returns a scenario that
// satisfies every documented rule, or throws scenario::InputError whose
// message names the file. Any other exception, a crash, a sanitizer report
// or a hang is a defect.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "scenario/input_error.h"
#include "scenario/scenario.h"

namespace {

constexpr char kFile[] = "fuzz.yaml";

[[noreturn]] void Violated(const char* what, const std::string& detail = "") {
  std::fprintf(stderr, "fuzz_scenario: property violated: %s %s\n", what, detail.c_str());
  std::abort();
}

void Check(bool ok, const char* what) {
  if (!ok) Violated(what);
}

bool Finite3(const Eigen::Vector3d& v) { return v.allFinite(); }

// The rules of docs/plant-and-scenarios.md that a loaded scenario must meet.
void CheckAccepted(const steplab::scenario::Scenario& s) {
  const auto& r = s.robot;
  Check(s.file == kFile, "file name kept");
  Check(std::isfinite(r.mass_kg) && r.mass_kg > 0, "robot.mass_kg > 0");
  Check(std::isfinite(r.com_height_m) && r.com_height_m > 0, "robot.com_height_m > 0");
  Check(std::isfinite(r.gravity_mps2) && r.gravity_mps2 > 0, "robot.gravity_mps2 > 0");
  Check(std::isfinite(r.eta()) && r.eta() > 0, "eta finite");
  Check(r.t_min_s > 0 && r.t_min_s <= r.t_max_s && std::isfinite(r.t_max_s), "t_min <= t_max");
  Check(r.double_support_fraction >= 0 && r.double_support_fraction < 0.5, "ds fraction");
  for (double d : {r.ell_m, r.d_ax_m, r.d_ay_m, r.d_zx_m, r.d_zy_m})
    Check(std::isfinite(d) && d >= 0, "robot lengths finite, >= 0");
  Check(Finite3(s.walk.start) && Finite3(s.walk.goal), "walk poses finite");
  Check(s.walk.steps >= 0, "walk.steps >= 0");
  Check(s.timing.control_period_s > 0 && std::isfinite(s.timing.control_period_s), "period > 0");
  Check(s.timing.duration_s >= s.timing.control_period_s && std::isfinite(s.timing.duration_s),
        "duration >= period");
  Check(s.timing.ticks() >= 1, "ticks >= 1");
  Check(s.verdict.settle_time_s >= 0 && s.verdict.max_com_speed_mps > 0 &&
            s.verdict.capture_steps >= 0,
        "verdict ranges");
  for (const auto& p : s.pushes) {
    Check(p.force_n.allFinite(), "push force finite");
    Check(std::isfinite(p.duration_s) && p.duration_s > 0, "push duration > 0");
    if (p.start == steplab::lip::Push::Start::kStepOffset) {
      Check(p.step >= 2, "push step >= 2");
      Check(s.walk.steps == 0 || p.step <= s.walk.steps + 1, "push step inside the walk");
      Check(std::isfinite(p.offset_s) && p.offset_s >= 0, "push offset >= 0");
    } else {
      Check(std::isfinite(p.t_start_s) && p.t_start_s >= 0 &&
                p.t_start_s < s.timing.duration_s,
            "push t_start inside the run");
    }
  }
  for (const auto& kv : s.controller) {
    bool known = false;
    for (const auto& name : steplab::scenario::KnownControllerSections()) known |= name == kv.first;
    Check(known, "controller section known");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    CheckAccepted(steplab::scenario::ParseScenario(text, kFile));
  } catch (const steplab::scenario::InputError& e) {
    const std::string msg = e.what();
    if (msg.rfind(std::string(kFile) + ":", 0) != 0) Violated("message must name the file:", msg);
  }
  // Any other exception escapes: libFuzzer reports it as a crash (abort).
  return 0;
}
