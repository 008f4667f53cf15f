// A run stopped early (SIGINT/SIGTERM, docs/reliability.md): the log keeps the rows done, every one complete.
#include "holotrack/error.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::sim {

void keep_rows(Log& log, int rows) {
  if (rows <= 0 || rows > log.rows())
    throw Error({"", 0, "log"},
                "expected 1.." + std::to_string(log.rows()) + " rows to keep, got " + std::to_string(rows));
  const auto r = static_cast<Eigen::Index>(rows);
  auto columns = [r](auto& matrix) { matrix.conservativeResize(Eigen::NoChange, r); };
  log.t_s.conservativeResize(r);
  columns(log.pd_m);
  columns(log.pe_m);
  columns(log.pm_m);
  columns(log.e_m);
  columns(log.d_m);
  columns(log.vc);
  columns(log.vc_end);
  columns(log.vc_plant);
  columns(log.vd);
  columns(log.drift);
  if (log.has_remote_centre()) log.rcm_error_m.conservativeResize(r);
  log.w_b.conservativeResize(r);
  log.w_r.conservativeResize(r);
  columns(log.theta_rad);
  columns(log.theta_meas_rad);
  columns(log.u_radps);
  log.status.resize(static_cast<std::size_t>(rows));
  log.iterations.conservativeResize(r);
  log.solve_us.conservativeResize(r);
  log.tracking_residual_m.conservativeResize(r);
  log.constraint_residual.conservativeResize(r);
  log.guard_clipped.resize(static_cast<std::size_t>(rows));
  log.min_joint_margin_rad.conservativeResize(r);
  if (log.has_orientation()) {
    columns(log.rpy_d_rad);
    columns(log.rpy_e_rad);
    columns(log.e_rpy_rad);
    log.angle_error_rad.conservativeResize(r);
  }
  columns(log.distance_m);
  log.partial = true;
}

}  // namespace holotrack::sim
