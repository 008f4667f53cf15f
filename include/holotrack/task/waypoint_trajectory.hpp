#pragma once
// A desired tip path through timed waypoints: per axis, the C2 cubic spline through the points with zero
// velocity at the first and the last point (clamped spline). Held at the first point before its time and at
// the last point after its time, so position, velocity and acceleration stay bounded for every t.
#include <Eigen/Core>
#include <vector>

#include "holotrack/task/trajectory.hpp"

namespace holotrack::task {

struct Waypoint {
  double t_s = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
};

class WaypointTrajectory final : public Trajectory {
 public:
  // The path through origin_m + w.position_m at w.t_s. Throws holotrack::Error (key "waypoints[k]", 1-based)
  // unless there is at least one point, every value is finite and the times increase strictly.
  explicit WaypointTrajectory(const std::vector<Waypoint>& waypoints,
                              const Eigen::Vector3d& origin_m = Eigen::Vector3d::Zero());

  void evaluate(double t_s, Eigen::Ref<Eigen::Vector3d> position_m,
                Eigen::Ref<Eigen::Vector3d> velocity_mps) const override;

  int size() const { return static_cast<int>(t_.size()); }
  double start_time_s() const { return t_.front(); }
  double end_time_s() const { return t_.back(); }

 private:
  std::vector<double> t_;   // knot times, strictly increasing
  Eigen::Matrix3Xd p_;      // positions at the knots (m)
  Eigen::Matrix3Xd accel_;  // second derivatives at the knots (m/s^2), from the clamped end conditions
};

}  // namespace holotrack::task
