#pragma once
// Position-level feedback on the holonomic constraints (thesis future work: none of the methods feeds back how
// far the constraint has drifted, so a constraint met at the algorithm level drifts on the real arm).
//
// The drift of a constraint point F_c is the vector delta (6: [displacement; rotation], base frame) from the
// point to its reference, integrated along the constrained directions only:
//   delta' = blkdiag(R_c, R_c) D' (v_d - D V_c),  delta(0) = 0
// i.e. the reference starts at F_c's start pose and moves with v_d along the constrained directions and with the
// point along the free ones (scleronomic: along D it stays at the start position). Its constrained part
//   drift = D blkdiag(R_c', R_c') delta     (m rows: m, or rad for rotation rows)
// is what the methods feed back: D V_c = v_d + k_c drift (docs/methods.md says where each method imposes it).
// Discretely, between two samples of the pose (p, R) -> (p+, R+):
//   D V_c dt ~ D [Rm' (p+ - p); log(R' R+)],  Rm = (R + R+)/2,  int v_d dt in closed form.
// reset() forgets the history: the next update starts a new reference at that pose.
#include <Eigen/Core>
#include <vector>

#include "holotrack/kinematics/workspace.hpp"
#include "holotrack/task/problem.hpp"

namespace holotrack::control {

class ConstraintDrift {
 public:
  // The holonomic constraints of `problem`, in order (problem must outlive this); allocates.
  explicit ConstraintDrift(const task::TrackingProblem& problem);
  ConstraintDrift(const ConstraintDrift&) = delete;
  ConstraintDrift& operator=(const ConstraintDrift&) = delete;

  void reset();
  // The pose of every F_c at kin (compute_forward has run) at time t: integrates from the last update and writes
  // drift(). A t that does not advance starts a new reference. No allocation.
  void update(const kinematics::Workspace& kin, double t_s);

  // out += k_c drift, each row clipped to +-max_correction (displacement rows, m/s) or +-max_correction_rad (rotation
  // rows, rad/s): the feedback corrects drift, it must not ask for velocities that the arm meets only by saturating
  // (near a singularity of A a large correction needs large joint velocities). No allocation.
  void add_correction(double k_c_per_s, Eigen::Ref<Eigen::VectorXd> out) const {
    add_correction(k_c_per_s, drift_, out);
  }
  // The same for a given drift (rows(), e.g. one predicted ahead of the last update). No allocation.
  void add_correction(double k_c_per_s, const Eigen::Ref<const Eigen::VectorXd>& drift,
                      Eigen::Ref<Eigen::VectorXd> out) const;
  // The right-hand side of D V_c = target imposed at the end of a period [t_a, t_a + T] with the feedback:
  // the drift at t_a + T predicted to first order, drift + int v_d - T D V_c, fed back with k_c and solved for D V_c:
  //   target = (v_d(t_a + T) + k_c int_t_a^t_a+T v_d + clip(k_c drift)) / (1 + k_c T)
  // vd holds v_d(t_a + T) on entry and the target on return; drift is the drift at t_a. k_c = 0 leaves vd as it is.
  // No allocation.
  void end_of_period_target(double k_c_per_s, double period_s, const Eigen::Ref<const Eigen::VectorXd>& drift,
                            const Eigen::Ref<const Eigen::VectorXd>& vd_integral, Eigen::Ref<Eigen::VectorXd> vd) const;
  static constexpr double max_correction_mps = 0.005;
  static constexpr double max_correction_radps = 0.05;

  int rows() const { return static_cast<int>(drift_.size()); }
  const Eigen::VectorXd& drift() const { return drift_; }  // stacked in the order of problem.constraints

 private:
  struct Point {
    const task::HolonomicConstraint* constraint;
    int row;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Matrix<double, 6, 1> delta = Eigen::Matrix<double, 6, 1>::Zero();
  };
  std::vector<Point> points_;
  Eigen::VectorXd drift_, vd_integral_, shortfall_;
  double t_prev_s_ = 0.0;
  bool started_ = false;
};

}  // namespace holotrack::control
