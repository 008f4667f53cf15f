#pragma once
// A scenario file, parsed and validated, in SI units (docs/scenario.md is the schema).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "holotrack/control/method.hpp"
#include "holotrack/task/problem.hpp"

namespace holotrack::io {

enum class PlantKind { Ideal, Kinematic };
const char* to_string(PlantKind kind);

// The simulated robot (thesis 2.3): an internal joint-velocity loop as a first-order lag.
struct PlantSpec {
  PlantKind kind = PlantKind::Ideal;
  double bandwidth_hz = 10.0;            // velocity loop, theta'' = 2 pi f (u - theta')
  int substeps = 10;                      // integration steps per control period
  double latency_s = 0.0;                 // command delay (a multiple of T is exact)
  double encoder_resolution_rad = 0.0;    // quantisation of the measured angles (0 = none)
  double angle_noise_rad = 0.0;           // std of white noise on measured angles
  double position_disturbance_m = 0.0;    // amplitude of the tip accuracy disturbance (Baxter: 0.005)
  unsigned seed = 1;
};

struct Scenario {
  std::string source;       // the file it came from
  std::string name;
  std::string description;
  task::TrackingProblem problem;
  Eigen::VectorXd start_q;  // theta(0)
  double duration_s = 10.0;
  PlantSpec plant;
  std::vector<control::MethodSpec> methods;
};

// Throws holotrack::Error naming the file, line and key. overrides are (dotted.key, value) pairs applied
// to the document before it is read (holotrack run --set), e.g. {"methods.0.alpha", "0.3"}.
Scenario load_scenario(const std::string& path, const std::vector<std::pair<std::string, std::string>>& overrides = {});

}  // namespace holotrack::io
