#pragma once
// Scenario texts of the thesis 4.5 study for the tests that write scenario files.
#include <string>

#include "support/models.hpp"

namespace holotrack::test {

// From `name:` through the task's constraint: the thesis URDF, Table 4.2 start, eq 4.9 at T = 0.05 s and the
// elbow plane. description (when not empty) is the description line's value; position_only adds that key.
// The caller appends the plant and methods blocks.
inline std::string thesis_4_5_scenario_head(const std::string& name, const std::string& duration_s, bool position_only,
                                            const std::string& description = "") {
  return "name: " + name + "\n" + (description.empty() ? "" : "description: " + description + "\n") +
         "model:\n"
         "  urdf: " +
         model_path("baxter/baxter_right_arm_thesis.urdf") +
         "\n"
         "  base_link: base\n"
         "  tip_link: thesis_end_effector\n"
         "start:\n"
         "  q_rad: [pi/6, -pi/6, pi/3, pi/4, -pi/3, pi/4, 0]\n"
         "task:\n"
         "  period_s: 0.05\n"
         "  duration_s: " +
         duration_s + "\n" + (position_only ? "  position_only: true\n" : "") +
         "  trajectory:\n"
         "    type: thesis_4_9\n"
         "  constraints:\n"
         "    - name: elbow_plane\n"
         "      link: right_lower_elbow\n"
         "      offset_m: [0.05, 0, 0]\n"
         "      rows: [[1, 0, 0, 0, 0, 0]]\n";
}

// Thesis 4.5 shortened to 2 s on an imperfect arm (10 Hz lag, 0.05 s latency, quantised encoders, the +-5 mm
// accuracy offset, seed 3), one block of each method; the QP at its own period (thesis 4.2 ran it at 0.012 s).
inline std::string short_imperfect_scenario(const std::string& name, const std::string& description = "") {
  return thesis_4_5_scenario_head(name, "2", true, description) +
         "plant:\n"
         "  type: kinematic\n"
         "  bandwidth_hz: 10\n"
         "  substeps: 4\n"
         "  latency_s: 0.05\n"
         "  encoder_resolution_rad: 3.835e-4\n"
         "  position_disturbance_m: 0.005\n"
         "  seed: 3\n"
         "methods:\n"
         "  - name: kc\n"
         "    type: kc\n"
         "    k_b: 5\n"
         "    k_r: 10\n"
         "  - name: qp\n"
         "    type: qp\n"
         "    period_s: 0.025\n"
         "  - name: sqp\n"
         "    type: sqp\n"
         "    alpha: 0.5\n";
}

// Thesis 4.5 shortened to 1.5 s on an arm with the Baxter's +-5 mm accuracy offset: a kc and an sqp block at their
// defaults (the sweep tests).
inline std::string short_offset_kc_sqp_scenario(const std::string& name) {
  return thesis_4_5_scenario_head(name, "1.5", false) +
         "plant:\n"
         "  type: kinematic\n"
         "  position_disturbance_m: 0.005\n"
         "methods:\n"
         "  - name: kc\n"
         "    type: kc\n"
         "  - name: sqp\n"
         "    type: sqp\n";
}

}  // namespace holotrack::test
