#include "holotrack_ros/control_log.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include "holotrack/error.hpp"

namespace holotrack::ros_nodes {

ControlLog::ControlLog(int capacity_rows, std::vector<std::string> joint_names)
    : joint_names_(std::move(joint_names)),
      t_s_(Eigen::VectorXd::Zero(capacity_rows)),
      wall_s_(Eigen::VectorXd::Zero(capacity_rows)),
      age_s_(Eigen::VectorXd::Zero(capacity_rows)),
      stopped_(static_cast<std::size_t>(capacity_rows), 0),
      status_(static_cast<std::size_t>(capacity_rows), control::StepStatus::Solved),
      theta_(Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(joint_names_.size()), capacity_rows)),
      u_(Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(joint_names_.size()), capacity_rows)),
      e_(Eigen::MatrixXd::Zero(3, capacity_rows)) {}

void ControlLog::record(double t_s, double wall_s, double state_age_s, bool stopped, control::StepStatus status,
                        const Eigen::Ref<const Eigen::VectorXd>& theta_rad,
                        const Eigen::Ref<const Eigen::VectorXd>& u_radps, const Eigen::Vector3d& tip_error_m) noexcept {
  if (rows_ >= t_s_.size()) {
    ++dropped_;
    return;
  }
  const int r = rows_++;
  t_s_[r] = t_s;
  wall_s_[r] = wall_s;
  age_s_[r] = state_age_s;
  stopped_[static_cast<std::size_t>(r)] = stopped ? 1 : 0;
  status_[static_cast<std::size_t>(r)] = status;
  theta_.col(r) = theta_rad;
  u_.col(r) = u_radps;
  e_.col(r) = tip_error_m;
}

void ControlLog::write_csv(const std::string& path) const {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw Error({path, 0, "~log"}, "cannot write the log file");
    out << std::setprecision(17) << "t_s,wall_s,state_age_s,watchdog_stop,status";
    for (const auto& n : joint_names_) out << ",theta_" << n << "_rad";
    for (const auto& n : joint_names_) out << ",u_" << n << "_radps";
    out << ",e_x_m,e_y_m,e_z_m\n";
    for (int r = 0; r < rows_; ++r) {
      out << t_s_[r] << ',' << wall_s_[r] << ',' << age_s_[r] << ',' << int(stopped_[static_cast<std::size_t>(r)])
          << ',' << control::to_string(status_[static_cast<std::size_t>(r)]);
      for (Eigen::Index i = 0; i < theta_.rows(); ++i) out << ',' << theta_(i, r);
      for (Eigen::Index i = 0; i < u_.rows(); ++i) out << ',' << u_(i, r);
      for (int i = 0; i < 3; ++i) out << ',' << e_(i, r);
      out << '\n';
    }
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw Error({path, 0, "~log"}, "writing the log file failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw Error({path, 0, "~log"}, "cannot move the log into place: " + ec.message());
  }
}

}  // namespace holotrack::ros_nodes
