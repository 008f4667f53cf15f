#pragma once
// The geometry of a tracking problem at a sequence of configurations, as the JSON of frames.json
// (docs/outputs.md): the joint frames, the tip, every constraint with its row directions, the remote centre and
// tool shaft, the body capsules, the obstacles and the tip's manipulability ellipsoid. For the report's 3D view
// (frames_file.cpp) and `holotrack view` (view_command.cpp).
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/task/problem.hpp"

namespace holotrack::cli {

class SceneSampler {
 public:
  explicit SceneSampler(const task::TrackingProblem& problem);
  // One sample: the chain at theta_rad (true angles), t_s, its log row (-1: none) and the tip to draw (base frame,
  // m; the log's p_e - d where there is a log, so the page shows what log.csv says).
  void add(double t_s, int row, const Eigen::Ref<const Eigen::VectorXd>& theta_rad, const Eigen::Vector3d& tip_m);
  // The tip the chain puts at theta_rad by forward kinematics (for a sample without a log).
  Eigen::Vector3d tip_at(const Eigen::Ref<const Eigen::VectorXd>& theta_rad);
  // The document: per-sample arrays and the fixed geometry (obstacles, trocar).
  nlohmann::json document(const std::string& label, int stride) const;

 private:
  const task::TrackingProblem& problem_;
  kinematics::Workspace ws_;
  kinematics::Matrix6X tip_J_;
  nlohmann::json t_, rows_, joints_, tip_, ellipsoid_, constraint_points_, constraint_directions_, shaft_start_,
      shaft_end_, body_from_, body_to_;
};

}  // namespace holotrack::cli
