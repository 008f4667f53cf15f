#include "holotrack/io/summary.hpp"

#include <nlohmann/json.hpp>

#include "holotrack/control/settings_fields.hpp"
#include "holotrack/io/csv_log.hpp"
#include "holotrack/version.hpp"

namespace holotrack::io {
namespace {

using json = nlohmann::ordered_json;

json axes(const Eigen::Vector3d& v) { return json::array({v[0], v[1], v[2]}); }

json values(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

// Every field of a settings table that holds a value, under its SI key (Custom fields are left out).
template <class S>
json fields_json(const FieldTable<S>& table, const S& s) {
  json out = json::object();
  for (const auto& f : table)
    if (f.get) std::visit([&](const auto& value) { out[f.si_key()] = value; }, f.get(s));
  return out;
}

json settings_json(const control::MethodSpec& method) {
  switch (method.kind) {
    case control::MethodKind::Kc: return fields_json(control::kc_fields(), method.kc);
    case control::MethodKind::Qp: return fields_json(control::qp_fields(), method.qp);
    case control::MethodKind::Sqp: {
      json out = fields_json(control::sqp_fields(), method.sqp);
      out["objective"] = fields_json(control::sqp_objective_fields(), method.sqp.objective);
      return out;
    }
  }
  return json::object();
}

json plant_json(const PlantSpec& plant) {
  json out{{"kind", to_string(plant.kind)}};
  if (plant.kind == PlantKind::Kinematic || plant.kind == PlantKind::Mujoco) {
    out["bandwidth_hz"] = plant.bandwidth_hz;
    if (plant.kind == PlantKind::Kinematic) out["substeps"] = plant.substeps;
    out["latency_s"] = plant.latency_s;
    out["encoder_resolution_rad"] = plant.encoder_resolution_rad;
    out["angle_noise_rad"] = plant.angle_noise_rad;
    out["position_disturbance_m"] = plant.position_disturbance_m;
    out["seed"] = plant.seed;
  }
  if (plant.link_error_m > 0.0 || plant.joint_offset_rad > 0.0) {  // the arm's own kinematics (absent: the model's)
    out["link_error_m"] = plant.link_error_m;
    out["joint_offset_rad"] = plant.joint_offset_rad;
    out["seed"] = plant.seed;
  }
  if (plant.kind == PlantKind::Mujoco) {
    out["mjcf"] = plant.mjcf_path;
    out["timestep_s"] = plant.timestep_s;
    out["kv"] = plant.kv.size() ? json(std::vector<double>(plant.kv.data(), plant.kv.data() + plant.kv.size()))
                                : json("from bandwidth_hz");
    out["gravity_compensation"] = plant.gravity_compensation;
  }
  return out;
}

json orientation_json(const analysis::OrientationMetrics& o) {
  auto rpy = [](const Eigen::Vector3d& v) { return json{{"roll", v.x()}, {"pitch", v.y()}, {"yaw", v.z()}}; };
  return {{"ise_rad2s", rpy(o.ise)},
          {"iae_rads", rpy(o.iae)},
          {"itae_rads2", rpy(o.itae)},
          {"itse_rad2s2", rpy(o.itse)},
          {"l2_rad", rpy(o.l2)},
          {"max_abs_error_axis_rad", rpy(o.max_abs_error_axis_rad)},
          {"max_angle_error_rad", o.max_angle_error_rad},
          {"iae_angle_rads", o.iae_angle}};
}

json method_metrics_json(const SummaryEntry& entry, const analysis::Metrics& m);

json method_json(const SummaryEntry& entry) {
  const analysis::Metrics& m = entry.metrics;
  json out = method_metrics_json(entry, m);
  if (m.orientation.present) out["orientation"] = orientation_json(m.orientation);
  if (!m.obstacles.names.empty()) {
    json pairs = json::object();
    for (std::size_t k = 0; k < m.obstacles.names.size(); ++k)
      pairs[m.obstacles.names[k]] = m.obstacles.min_distance_m[k];
    out["obstacles"] = {{"min_distance_m", pairs},
                        {"min_over_pairs_m", m.obstacles.min_over_pairs_m},
                        {"required_m", m.obstacles.required_m},
                        {"rows_below_required", m.obstacles.rows_below_required}};
  }
  return out;
}

json method_metrics_json(const SummaryEntry& entry, const analysis::Metrics& m) {
  json status = json::object();
  for (int s = 0; s < control::step_status_count; ++s)
    status[control::to_string(static_cast<control::StepStatus>(s))] = m.status_counts[static_cast<std::size_t>(s)];
  return {{"label", entry.method.label},
          {"kind", control::to_string(entry.method.kind)},
          {"controller", entry.controller},
          {"period_s", entry.period_s},
          {"log", entry.log_file},
          {"partial", entry.partial},
          {"rows", m.rows},
          {"settings", settings_json(entry.method)},
          {"ise", axes(m.ise)},
          {"iae", axes(m.iae)},
          {"itae", axes(m.itae)},
          {"itse", axes(m.itse)},
          {"l2", axes(m.l2)},
          {"max_abs_error_axis_m", axes(m.max_abs_error_axis_m)},
          {"max_abs_error_m", m.max_abs_error_m},
          {"max_error_norm_m", m.max_error_norm_m},
          {"max_abs_error_without_offset_m", m.max_abs_error_without_offset_m},
          {"W_b", m.W_b},
          {"W_r", m.W_r},
          {"max_abs_vc_error", m.vc.max_abs},
          {"rms_vc_error", m.vc.rms},
          {"max_abs_vc_end_error", m.vc_end.max_abs},
          {"rms_vc_end_error", m.vc_end.rms},
          {"max_abs_vc_plant_error", m.vc_plant.max_abs},
          {"rms_vc_plant_error", m.vc_plant.rms},
          {"max_abs_drift", m.max_abs_drift},
          {"final_abs_drift", m.final_abs_drift},
          {"rms_drift", m.rms_drift},
          {"max_rcm_error_m", m.max_rcm_error_m},
          {"rms_rcm_error_m", m.rms_rcm_error_m},
          {"solve_us", {{"median", m.solve_us.median_us}, {"p99", m.solve_us.p99_us}, {"max", m.solve_us.max_us}}},
          {"status_counts", status},
          {"guard_clipped_steps", m.guard_clipped_steps},
          {"iterations_max", m.iterations_max},
          {"min_joint_margin_rad", m.min_joint_margin_rad},
          {"max_velocity_ratio", m.max_velocity_ratio},
          {"max_abs_command_radps", m.max_abs_command_radps},
          {"rms_command_change_radps", m.rms_command_change_radps}};
}

}  // namespace

std::string summary_json(const Scenario& scenario, std::span<const SummaryEntry> entries, bool partial) {
  const model::Robot& robot = *scenario.problem.robot;
  json joints = json::array();
  for (const auto& joint : robot.joints()) joints.push_back(joint.name);
  json methods = json::array();
  for (const auto& entry : entries) methods.push_back(method_json(entry));
  const json doc{
      {"holotrack_version", holotrack::version()},
      {"partial", partial},
      {"scenario", {{"name", scenario.name}, {"description", scenario.description}, {"source", scenario.source}}},
      {"robot",
       {{"name", robot.name()},
        {"dof", robot.dof()},
        {"joints", joints},
        {"position_lower", values(robot.limits().position_lower)},
        {"position_upper", values(robot.limits().position_upper)},
        {"velocity_max", values(robot.limits().velocity_max)}}},
      {"period_s", scenario.problem.period_s},
      {"duration_s", scenario.duration_s},
      {"constraint_rows", scenario.problem.constraint_rows()},
      {"plant", plant_json(scenario.plant)},
      {"methods", methods}};
  return doc.dump(2) + "\n";
}

void write_summary(const std::string& path, const Scenario& scenario, std::span<const SummaryEntry> entries,
                   bool partial) {
  write_file_atomically(path, summary_json(scenario, entries, partial));
}

}  // namespace holotrack::io
