#pragma once
// `holotrack kin SCENARIO.yaml [--q q1,...,qn] [--set key=value]... [--json]`: the kinematics of one
// configuration (tip pose, Jacobian, manipulability indexes), for checking a model and a scenario by hand.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "holotrack/io/scenario.hpp"

namespace holotrack::cli {

// The object `kin --json` prints: joint_names, q_rad, tip_link, tip_position_m, tip_rpy_rad, jacobian (6 rows
// [v; omega], base frame), w (sqrt(det(Jv Jv^T)) of the tip, eq 2.49 with S of eq 4.1), constraint,
// constraint_point_m, w_b, w_r (eqs 2.68-2.69 for the first constraint; null without one), position_only.
nlohmann::json kinematics_report(const io::Scenario& scenario, const Eigen::VectorXd& q_rad);

// One value per joint from `--q` texts (numbers or expressions such as pi/6); throws holotrack::Error naming --q.
Eigen::VectorXd parse_joint_values(const std::vector<std::string>& texts, const model::Robot& robot);

}  // namespace holotrack::cli
