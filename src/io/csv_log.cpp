#include "holotrack/io/csv_log.hpp"

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <system_error>

#include "holotrack/error.hpp"

namespace holotrack::io {
namespace {

void append_number(std::string& out, double value) {
  char buffer[32];
  const int written = std::snprintf(buffer, sizeof buffer, "%.17g", value);
  out.append(buffer, static_cast<std::size_t>(written));
}

void append_number(std::string& out, int value) { out.append(std::to_string(value)); }

// ",value": the next cell of a row.
template <class Number>
void append_cell(std::string& out, Number value) {
  out.push_back(',');
  append_number(out, value);
}

// Shortest text that reads back to the same double (weights: 0.77, not 0.77000000000000002).
void append_shortest(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

// RFC 4180 quoting when a field holds a separator, a quote or a line break.
void append_field(std::string& out, const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) {
    out.append(text);
    return;
  }
  out.push_back('"');
  for (const char c : text) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  out.push_back('"');
}

void append_header(std::string& out, const std::vector<std::string>& header) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (i > 0) out.push_back(',');
    append_field(out, header[i]);
  }
  out.push_back('\n');
}

void add_indexed(std::vector<std::string>& header, const std::string& name, int count) {
  for (int i = 1; i <= count; ++i) header.push_back(name + "_" + std::to_string(i));
}

void add_axes(std::vector<std::string>& header, const std::string& name) {
  for (const char* axis : {"_x", "_y", "_z"}) header.push_back(name + axis);
}

std::string log_csv_text(const sim::Log& log) {
  std::string out;
  const sim::LogHeader header = sim::header_of(log);
  append_header(out, log_csv_header(header));
  sim::LogRow row(header);
  for (int k = 0; k < log.rows(); ++k) {
    sim::read_row(log, k, row);
    append_log_csv_row(out, header, row);
  }
  return out;
}

const char* kind_field(control::MethodKind kind) { return control::to_string(kind); }

std::string sweep_row(const analysis::SweepResult& r) {
  std::string out;
  const control::MethodSpec& method = r.method;
  const analysis::Metrics& m = r.metrics;
  append_field(out, method.label);
  out.push_back(',');
  out.append(kind_field(method.kind));
  auto weight = [&](bool applies, double value) {
    out.push_back(',');
    if (applies) append_shortest(out, value);
  };
  weight(method.kind == control::MethodKind::Sqp, method.sqp.alpha);
  weight(method.kind == control::MethodKind::Kc, method.kc.k_b);
  weight(method.kind == control::MethodKind::Kc, method.kc.k_r);
  weight(method.kind == control::MethodKind::Qp, method.qp.alpha_b);
  weight(method.kind == control::MethodKind::Qp, method.qp.alpha_r);
  auto scalar = [&](double x) { append_cell(out, x); };
  auto axes = [&](const Eigen::Vector3d& x) {
    for (int a = 0; a < 3; ++a) scalar(x[a]);
  };
  scalar(m.W_b);
  scalar(m.W_r);
  axes(m.ise);
  axes(m.iae);
  axes(m.itae);
  axes(m.itse);
  axes(m.l2);
  scalar(m.max_abs_error_m);
  scalar(m.max_error_norm_m);
  scalar(m.max_abs_error_without_offset_m);
  scalar(m.vc.max_abs);
  scalar(m.vc.rms);
  scalar(m.vc_end.max_abs);
  scalar(m.vc_end.rms);
  scalar(m.vc_plant.max_abs);
  scalar(m.vc_plant.rms);
  scalar(m.min_joint_margin_rad);
  scalar(m.max_velocity_ratio);
  scalar(m.max_abs_command_radps);
  scalar(m.rms_command_change_radps);
  out.append(r.feasible() ? ",1," : ",0,");
  out.append(analysis::to_string(r.rejection));
  for (const int count : m.status_counts) append_cell(out, count);
  append_cell(out, m.guard_clipped_steps);
  return out;
}

}  // namespace

std::vector<std::string> log_csv_header(const sim::LogHeader& log) {
  std::vector<std::string> h{"t"};
  add_axes(h, "pd");
  add_axes(h, "pe");
  add_axes(h, "pm");
  add_axes(h, "e");
  add_axes(h, "d");
  const int m = log.constraint_rows, n = log.dof;
  add_indexed(h, "vc", m);
  add_indexed(h, "vc_end", m);
  add_indexed(h, "vc_plant", m);
  add_indexed(h, "vd", m);
  add_indexed(h, "drift", m);
  if (log.remote_centre) h.push_back("rcm_error_m");
  h.insert(h.end(), {"w_b", "w_r"});
  add_indexed(h, "theta", n);
  add_indexed(h, "theta_meas", n);
  add_indexed(h, "u", n);
  h.insert(h.end(), {"status", "iterations", "solve_us", "tracking_residual_m", "constraint_residual", "guard_clipped",
                     "min_joint_margin_rad"});
  if (log.orientation) {  // full pose: desired and actual RPY, the wrapped RPY error, the rotation angle error
    for (const char* axis : {"roll", "pitch", "yaw"}) h.push_back(std::string("rpy_d_") + axis + "_rad");
    for (const char* axis : {"roll", "pitch", "yaw"}) h.push_back(std::string("rpy_e_") + axis + "_rad");
    for (const char* axis : {"roll", "pitch", "yaw"}) h.push_back(std::string(axis) + "_error_rad");
    h.push_back("angle_error_rad");
  }
  h.insert(h.end(), log.distance_names.begin(), log.distance_names.end());  // "<body>_<obstacle>_distance_m"
  return h;
}

std::vector<std::string> log_csv_header(const sim::Log& log) { return log_csv_header(sim::header_of(log)); }

void append_log_csv_header(std::string& out, const sim::LogHeader& header) {
  append_header(out, log_csv_header(header));
}

void append_log_csv_row(std::string& out, const sim::LogHeader& header, const sim::LogRow& row) {
  append_number(out, row.t_s);
  auto col3 = [&](const Eigen::Vector3d& x) {
    for (int a = 0; a < 3; ++a) append_cell(out, x[a]);
  };
  auto col = [&](const Eigen::VectorXd& x) {
    for (Eigen::Index i = 0; i < x.size(); ++i) append_cell(out, x[i]);
  };
  auto scalar = [&](double x) { append_cell(out, x); };
  col3(row.pd_m);
  col3(row.pe_m);
  col3(row.pm_m);
  col3(row.e_m);
  col3(row.d_m);
  col(row.vc);
  col(row.vc_end);
  col(row.vc_plant);
  col(row.vd);
  col(row.drift);
  if (header.remote_centre) scalar(row.rcm_error_m);
  scalar(row.w_b);
  scalar(row.w_r);
  col(row.theta_rad);
  col(row.theta_meas_rad);
  col(row.u_radps);
  out.push_back(',');
  out.append(control::to_string(row.status));
  append_cell(out, row.iterations);
  scalar(row.solve_us);
  scalar(row.tracking_residual_m);
  scalar(row.constraint_residual);
  append_cell(out, row.guard_clipped ? 1 : 0);
  scalar(row.min_joint_margin_rad);
  if (header.orientation) {
    col3(row.rpy_d_rad);
    col3(row.rpy_e_rad);
    col3(row.e_rpy_rad);
    scalar(row.angle_error_rad);
  }
  col(row.distance_m);
  out.push_back('\n');
}

void write_log_csv(const sim::Log& log, std::ostream& out) { out << log_csv_text(log); }

void write_log_csv(const sim::Log& log, const std::string& path) { write_file_atomically(path, log_csv_text(log)); }

std::vector<std::string> sweep_csv_header() {
  std::vector<std::string> h{"label", "kind", "alpha", "k_b", "k_r", "alpha_b", "alpha_r", "W_b", "W_r"};
  for (const char* name : {"ise", "iae", "itae", "itse", "l2"}) add_axes(h, name);
  h.insert(h.end(), {"max_abs_error_m", "max_error_norm_m", "max_abs_error_without_offset_m", "max_abs_vc_error",
                     "rms_vc_error", "max_abs_vc_end_error", "rms_vc_end_error", "max_abs_vc_plant_error",
                     "rms_vc_plant_error", "min_joint_margin_rad", "max_velocity_ratio", "max_abs_command_radps",
                     "rms_command_change_radps", "feasible", "rejected_by"});
  for (int s = 0; s < control::step_status_count; ++s)
    h.push_back(std::string("n_") + control::to_string(static_cast<control::StepStatus>(s)));
  h.push_back("guard_clipped_steps");
  return h;
}

void write_sweep_csv(std::span<const analysis::SweepResult> results, std::ostream& out) {
  std::string text;
  append_header(text, sweep_csv_header());
  for (const auto& r : results) text.append(sweep_row(r)).push_back('\n');
  out << text;
}

void write_sweep_csv(std::span<const analysis::SweepResult> results, const std::string& path) {
  std::ostringstream out;
  write_sweep_csv(results, out);
  write_file_atomically(path, out.str());
}

void write_pareto_csv(std::span<const analysis::SweepResult> results, std::span<const std::size_t> front,
                      std::span<const std::size_t> overall, std::ostream& out) {
  std::string text;
  auto header = sweep_csv_header();
  header.push_back("pareto_overall");
  append_header(text, header);
  for (const std::size_t i : front) {
    bool in_overall = false;
    for (const std::size_t j : overall) in_overall = in_overall || j == i;
    text.append(sweep_row(results[i])).append(in_overall ? ",1\n" : ",0\n");
  }
  out << text;
}

void write_pareto_csv(std::span<const analysis::SweepResult> results, std::span<const std::size_t> front,
                      std::span<const std::size_t> overall, const std::string& path) {
  std::ostringstream out;
  write_pareto_csv(results, front, overall, out);
  write_file_atomically(path, out.str());
}

void write_file_atomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path temporary(path + ".tmp");
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw Error({path, 0, ""}, "cannot create the directory: " + ec.message());
  }
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw Error({temporary.string(), 0, ""}, "cannot open for writing");
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) {
      fs::remove(temporary, ec);
      throw Error({temporary.string(), 0, ""}, "write failed");
    }
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw Error({path, 0, ""}, "cannot rename " + temporary.string() + " over it: " + ec.message());
  }
}

}  // namespace holotrack::io
