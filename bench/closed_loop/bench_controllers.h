// The two controllers as the benchmarks build them from a scenario.
// bench/closed_loop builds them with the `steplab simulate` factories
// themselves (cli::BuildController; formulations/cli/*_controller_factory.cc,
// in steplab::cli). This header keeps what the recording
// benchmarks need besides: the IS-MPC settings of the scenario (those of the
// factory) and a DCM controller with a solver handed in (so that a
// RecordingSolver can be put in between).
#ifndef STEPLAB_BENCH_BENCH_CONTROLLERS_H_
#define STEPLAB_BENCH_BENCH_CONTROLLERS_H_

#include <memory>
#include <utility>

#include "cli/ismpc_controller_factory.h"
#include "dcm/dcm_controller.h"
#include "dcm/dcm_settings.h"
#include "ismpc/ismpc_settings.h"
#include "model/solver.h"
#include "scenario/scenario.h"
#include "scenario/yaml_reader.h"
#include "sim/simulate_overrides.h"

namespace steplab::bench {

// The settings `steplab simulate --controller ismpc` runs the scenario with.
inline ismpc::IsmpcSettings IsmpcSettingsOf(const scenario::Scenario& s) {
  return cli::IsmpcSettingsFromScenario(s, sim::SimulateOverrides{});
}

inline dcm::DcmSettings DcmSettingsOf(const scenario::Scenario& s) {
  scenario::YamlReader reader(s.ControllerSection("dcm"), s.file, "controller.dcm");
  return dcm::ParseDcmSettings(reader, s.robot);
}

}  // namespace steplab::bench

#endif  // STEPLAB_BENCH_BENCH_CONTROLLERS_H_
