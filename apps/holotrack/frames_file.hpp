#pragma once
// DIR/<label>/frames.json beside log.csv (docs/outputs.md): where the chain was, for the report's 3D view.
#include <string>

#include "holotrack/io/scenario.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::cli {

// At most this many logged steps go into frames.json (every stride-th row, and the last one).
constexpr int kMaxFrameSamples = 600;

// From a log.csv on disk (written or streamed by `holotrack run`), at every stride-th row (true joint angles), for
// the arm the scenario's plant moved (sim::plant_arm: its link errors included): the joint frames F_0..F_n, the logged
// tip p_e - d, every constraint point with its row directions, the tool shaft, the body capsules and the tip's
// manipulability ellipsoid, and the fixed obstacles and trocar (SceneSampler), in m; written atomically. The rows are
// counted, then t, theta_1..n, p_e and d of the sampled rows read back (%.17g: the same doubles). Throws
// holotrack::Error naming the file, line and column it cannot read.
void write_frames_json(const io::Scenario& scenario, const std::string& label, const std::string& log_csv,
                       const std::string& path);

}  // namespace holotrack::cli
