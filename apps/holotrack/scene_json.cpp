#include "scene_json.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <type_traits>
#include <variant>

#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"

namespace holotrack::cli {
namespace {

using nlohmann::json;

// 10 um (or 1e-5 of a unit vector): far below what a page can show, and it keeps the file small.
double rounded(double value) { return std::round(value * 1e5) / 1e5; }

json point(const Eigen::Vector3d& p) { return json::array({rounded(p[0]), rounded(p[1]), rounded(p[2])}); }

void append(json& out, const Eigen::Vector3d& p) {
  for (int a = 0; a < 3; ++a) out.push_back(rounded(p[a]));
}

// One array per constraint (or body), each gaining one entry per sample.
json arrays(std::size_t count) { return json(std::vector<json>(count, json::array())); }

json obstacle_json(const task::Obstacle& obstacle) {
  json out{{"name", obstacle.name}};
  std::visit(
      [&](const auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, geometry::Sphere>) {
          out.update({{"shape", "sphere"}, {"center_m", point(s.center_m)}, {"radius_m", s.radius_m}});
        } else if constexpr (std::is_same_v<S, geometry::Capsule>) {
          out.update({{"shape", "capsule"}, {"a_m", point(s.a_m)}, {"b_m", point(s.b_m)}, {"radius_m", s.radius_m}});
        } else {
          out.update({{"shape", "plane"}, {"normal", point(s.normal)}, {"offset_m", s.offset_m}});
        }
      },
      obstacle.shape);
  return out;
}

// A row of D (eq 2.41-2.42) is a displacement row when its first three entries carry it, else a rotation row.
bool displacement_row(const Eigen::MatrixXd& D, int r) { return D.row(r).head<3>().norm() > 0.5; }

}  // namespace

SceneSampler::SceneSampler(const task::TrackingProblem& problem)
    : problem_(problem),
      ws_(*problem.robot),
      tip_J_(6, problem.dof()),
      t_(json::array()),
      rows_(json::array()),
      joints_(json::array()),
      tip_(json::array()),
      ellipsoid_(json::array()),
      constraint_points_(arrays(problem.constraints.size())),
      constraint_directions_(arrays(problem.constraints.size())),
      shaft_start_(json::array()),
      shaft_end_(json::array()),
      body_from_(arrays(problem.obstacles.bodies.size())),
      body_to_(arrays(problem.obstacles.bodies.size())) {}

Eigen::Vector3d SceneSampler::tip_at(const Eigen::Ref<const Eigen::VectorXd>& theta_rad) {
  kinematics::compute_forward(*problem_.robot, theta_rad, ws_);
  return kinematics::point_position_m(ws_, problem_.tip);
}

void SceneSampler::add(double t_s, int row, const Eigen::Ref<const Eigen::VectorXd>& theta_rad,
                       const Eigen::Vector3d& tip_m) {
  const model::Robot& robot = *problem_.robot;
  kinematics::compute_forward(robot, theta_rad, ws_);
  t_.push_back(t_s);
  rows_.push_back(row);
  json frame = json::array();
  for (int f = 0; f < ws_.base_p_frame_m.cols(); ++f) append(frame, ws_.base_p_frame_m.col(f));
  joints_.push_back(std::move(frame));
  tip_.push_back(point(tip_m));
  // The tip's velocity ellipsoid {J_v u : |u| <= 1}: semi-axes sqrt(lambda_i) v_i of J_v J_v' (w = prod, eq 2.49).
  kinematics::point_jacobian(robot, ws_, problem_.tip, tip_J_);
  const Eigen::Matrix3d gram = tip_J_.topRows<3>() * tip_J_.topRows<3>().transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(gram);
  json axes = json::array();
  for (int i = 0; i < 3; ++i)
    append(axes, std::sqrt(std::max(eigen.eigenvalues()[i], 0.0)) * eigen.eigenvectors().col(i));
  ellipsoid_.push_back(std::move(axes));
  for (std::size_t c = 0; c < problem_.constraints.size(); ++c) {
    const task::HolonomicConstraint& constraint = problem_.constraints[c];
    constraint_points_[c].push_back(point(kinematics::point_position_m(ws_, constraint.point)));
    // D's rows are in F_c (eq 2.41): a row's direction in the base frame is base_R_c times it.
    const Eigen::Matrix3d base_R_c = kinematics::point_rotation(ws_, constraint.point);
    json directions = json::array();
    for (int r = 0; r < constraint.rows(); ++r) {
      const bool displacement = displacement_row(constraint.D, r);
      const Eigen::Vector3d in_c = displacement ? Eigen::Vector3d(constraint.D.row(r).head<3>())
                                                : Eigen::Vector3d(constraint.D.row(r).tail<3>());
      append(directions, base_R_c * in_c.normalized());
    }
    constraint_directions_[c].push_back(std::move(directions));
  }
  if (problem_.remote_centre) {
    shaft_start_.push_back(point(kinematics::point_position_m(ws_, problem_.remote_centre->shaft_start)));
    shaft_end_.push_back(point(kinematics::point_position_m(ws_, problem_.remote_centre->shaft_end)));
  }
  for (std::size_t b = 0; b < problem_.obstacles.bodies.size(); ++b) {
    body_from_[b].push_back(point(kinematics::point_position_m(ws_, problem_.obstacles.bodies[b].from)));
    body_to_[b].push_back(point(kinematics::point_position_m(ws_, problem_.obstacles.bodies[b].to)));
  }
}

nlohmann::json SceneSampler::document(const std::string& label, int stride) const {
  json doc{{"label", label}, {"frames", problem_.dof() + 1}, {"stride", stride}, {"row", rows_},
           {"t_s", t_},      {"joints_m", joints_},          {"tip_m", tip_},    {"tip_ellipsoid_m", ellipsoid_}};
  json constraints = json::array();
  for (std::size_t c = 0; c < problem_.constraints.size(); ++c) {
    const task::HolonomicConstraint& constraint = problem_.constraints[c];
    json kinds = json::array();
    for (int r = 0; r < constraint.rows(); ++r)
      kinds.push_back(displacement_row(constraint.D, r) ? "displacement" : "rotation");
    constraints.push_back({{"name", constraint.name},
                           {"rows", kinds},
                           {"point_m", constraint_points_[c]},
                           {"direction", constraint_directions_[c]}});
  }
  doc["constraints"] = std::move(constraints);
  if (problem_.remote_centre) {
    doc["remote_centre"] = {{"name", problem_.remote_centre->name},
                            {"trocar_m", point(problem_.remote_centre->trocar_m)},
                            {"shaft_start_m", shaft_start_},
                            {"shaft_end_m", shaft_end_}};
  }
  json bodies = json::array();
  for (std::size_t b = 0; b < problem_.obstacles.bodies.size(); ++b) {
    const task::BodyCapsule& body = problem_.obstacles.bodies[b];
    bodies.push_back(
        {{"name", body.name}, {"radius_m", body.radius_m}, {"from_m", body_from_[b]}, {"to_m", body_to_[b]}});
  }
  doc["bodies"] = std::move(bodies);
  json obstacles = json::array();
  for (const task::Obstacle& o : problem_.obstacles.obstacles) obstacles.push_back(obstacle_json(o));
  doc["obstacles"] = std::move(obstacles);
  return doc;
}

}  // namespace holotrack::cli
