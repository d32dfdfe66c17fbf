// The files `steplab simulate` writes (docs/file-formats.md): log.csv,
// footsteps.csv and summary.json (and skeleton.csv for a multibody plant), each written to a temporary file in the
// output directory and renamed into place.
#ifndef STEPLAB_SIM_OUTPUT_FILES_H_
#define STEPLAB_SIM_OUTPUT_FILES_H_

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "sim/simulation.h"
#include "sim/simulation_log.h"
#include "sim/swing_foot.h"
#include "walk/footstep_plan.h"

namespace steplab::sim {

struct RunReport;  // sim/run.h

// One row per tick: the standard columns, then the controller's.
void WriteLogCsv(std::ostream& out, const SimulationLog& log);
// index, foot, x, y, theta, t_impact, plan (nominal | executed), then for
// the executed footsteps that landed during the run: commanded_x,
// commanded_y, reached, swing_duration_s, needed_swing_speed_mps (empty
// otherwise).
void WriteFootstepsCsv(std::ostream& out, const walk::FootstepPlan& nominal,
                       const walk::FootstepPlan& executed,
                       const std::vector<LandedFootstep>& landings = {});
// skeleton.csv of a multibody run (docs/visualization.md): t, then x, y, z
// of every point, one row per log row.
void WriteSkeletonCsv(std::ostream& out, const SimulationLog& log, const BodyTrack& track);
nlohmann::ordered_json SummaryJson(const RunReport& report);

// Writes `content` to path.tmp.<pid> then renames it to path (atomic on one
// file system). Throws std::runtime_error naming the path on failure.
void WriteFileAtomically(const std::string& path, const std::string& content);
// Creates `dir` (and parents) and writes the three files into it.
void WriteRunOutputs(const std::string& dir, const RunReport& report);

}  // namespace steplab::sim

#endif  // STEPLAB_SIM_OUTPUT_FILES_H_
