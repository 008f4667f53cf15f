#pragma once
// The robot a closed loop drives (thesis 2.3, Fig. 2.10): a simulation, a physics engine or real hardware.
// The loop holds u over one control period (sample and hold) and reads the joint angles back.
#include <Eigen/Core>
#include <memory>
#include <string>

#include "holotrack/model/robot.hpp"

namespace holotrack::sim {

class Plant {
 public:
  virtual ~Plant() = default;
  virtual std::string name() const = 0;
  virtual int dof() const = 0;
  // A new run at rest at theta0 (rad), t = 0. Throws holotrack::Error on a wrong size or NaN.
  virtual void reset(const Eigen::Ref<const Eigen::VectorXd>& theta0_rad) = 0;
  // Advance one control period with u (rad/s) held. No allocation, no throw.
  virtual void apply(const Eigen::Ref<const Eigen::VectorXd>& u_radps, double period_s) noexcept = 0;
  // Time since reset (s).
  virtual double time_s() const noexcept = 0;
  // The angles the controller sees (encoders: quantised, noisy).
  virtual const Eigen::VectorXd& measured_theta() const noexcept = 0;
  // The angles the arm is at.
  virtual const Eigen::VectorXd& true_theta() const noexcept = 0;
  // Position accuracy of the arm: base-frame offset (m) of the real tip from the arm's (arm() or the model's) tip
  // at true_theta(), at time_s(). The controller never sees it; the tracking error of the log does.
  virtual Eigen::Vector3d tip_offset_m() const noexcept { return Eigen::Vector3d::Zero(); }
  // The arm's own kinematics when they are not the controller's model (link-length and zero-offset errors,
  // sim/arm_errors.hpp), or nullptr: the model is the arm. The closed loop computes what the arm is (its tip,
  // error, drift, remote centre, distances, indexes) from it at true_theta().
  const std::shared_ptr<const model::Robot>& arm() const noexcept { return arm_; }
  // Gives the plant its arm (make_plant does, from io::PlantSpec); nullptr: the model's. Not during a run.
  void set_arm(std::shared_ptr<const model::Robot> arm) noexcept { arm_ = std::move(arm); }

 private:
  std::shared_ptr<const model::Robot> arm_;
};

// Time after whole periods: k T exactly (not a running sum) while the period stays the same, so a plant's clock
// agrees bit for bit with the loop's t_k = k T.
class PeriodClock {
 public:
  void reset() noexcept { *this = PeriodClock(); }
  void advance(double period_s) noexcept {
    if (period_s != period_s_) {
      origin_s_ = time_s_;
      period_s_ = period_s;
      steps_ = 0;
    }
    ++steps_;
    time_s_ = origin_s_ + static_cast<double>(steps_) * period_s_;
  }
  double time_s() const noexcept { return time_s_; }

 private:
  double time_s_ = 0.0, origin_s_ = 0.0, period_s_ = 0.0;
  long long steps_ = 0;
};

// theta' = u exactly: theta += u T per period. Measured = true, no limits (the command guard already keeps
// theta + u T inside the range), no disturbance.
class IdealPlant final : public Plant {
 public:
  explicit IdealPlant(int dof);
  std::string name() const override { return "ideal"; }
  int dof() const override { return static_cast<int>(theta_.size()); }
  void reset(const Eigen::Ref<const Eigen::VectorXd>& theta0_rad) override;
  void apply(const Eigen::Ref<const Eigen::VectorXd>& u_radps, double period_s) noexcept override;
  double time_s() const noexcept override { return clock_.time_s(); }
  const Eigen::VectorXd& measured_theta() const noexcept override { return theta_; }
  const Eigen::VectorXd& true_theta() const noexcept override { return theta_; }

 private:
  Eigen::VectorXd theta_;
  PeriodClock clock_;
};

}  // namespace holotrack::sim
