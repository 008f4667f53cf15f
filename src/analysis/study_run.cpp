// One run of a robustness study: its draws (counter-based, docs/study.md), the closed loop, the row of runs.csv.
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "holotrack/analysis/study.hpp"
#include "holotrack/error.hpp"
#include "holotrack/sim/keyed_uniform.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::analysis {
namespace {

// The words a parameter's draws are keyed by (third word of the key).
enum Stream : std::uint64_t { kLatency = 1, kBandwidth, kEncoder, kNoise, kOffset, kPlantSeed, kStart, kLink, kZero };

// The draws of one run: key (random_seed, point or 0, seed), counter (stream, i).
struct RunDraws {
  std::uint64_t random_seed, point, seed;
  double uniform(std::uint64_t stream, std::uint64_t i) const {
    return keyed_uniform(random_seed ^ (point << 32), seed, stream, i);
  }
  double normal(std::uint64_t stream, std::uint64_t i) const {  // Box-Muller of two uniforms
    const double u1 = uniform(stream, 2 * i), u2 = uniform(stream, 2 * i + 1);
    return std::sqrt(-2.0 * std::log1p(-u1)) * std::cos(2.0 * M_PI * u2);
  }
  double draw(const std::optional<Distribution>& d, double own, std::uint64_t stream) const {
    return d ? d->draw(uniform(stream, 0), uniform(stream, 1)) : own;
  }
};

}  // namespace

double keyed_uniform(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
  return sim::keyed_uniform({a, b, c, d});
}

std::string study_number(double v) {
  char buffer[40];
  for (int digits = 15; digits <= 17; ++digits) {  // the shortest that reads back as v
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
    if (std::strtod(buffer, nullptr) == v) break;
  }
  return buffer;
}

double Distribution::draw(double u1, double u2) const {
  switch (kind) {
    case Kind::Fixed: return a;
    case Kind::Uniform: return a + (b - a) * u1;
    case Kind::Normal: return std::max(0.0, a + b * std::sqrt(-2.0 * std::log1p(-u1)) * std::cos(2.0 * M_PI * u2));
    case Kind::Choice: {
      const auto n = choices.size();
      return choices[std::min(n - 1, static_cast<std::size_t>(std::floor(u1 * static_cast<double>(n))))];
    }
  }
  return a;
}

double Study::alpha_of(std::size_t point) const {
  if (!alpha.empty()) return alpha[point % alpha.size()];
  const std::size_t v = variant_of(point);
  return scenarios[v].methods[method_index[v]].sqp.alpha;
}

PreparedRun prepare_run(const Study& study, std::size_t run) {
  if (run >= study.runs())
    throw Error({study.source, 0, "run"},
                "expected a run below " + std::to_string(study.runs()) + ", got " + std::to_string(run));
  const std::size_t point = run / static_cast<std::size_t>(study.seeds);
  const int seed = static_cast<int>(run % static_cast<std::size_t>(study.seeds));
  const std::size_t variant = study.variant_of(point);
  PreparedRun p{study.scenarios[variant], study.scenarios[variant].methods[study.method_index[variant]], {}};
  if (!study.alpha.empty()) p.method.sqp.alpha = study.alpha_of(point);  // eq 3.83
  const RunDraws draws{study.random_seed, study.common_plants ? 0 : point + 1, static_cast<std::uint64_t>(seed)};
  io::PlantSpec& plant = p.scenario.plant;
  const PlantDistributions& d = study.plant;
  plant.latency_s = draws.draw(d.latency_s, plant.latency_s, kLatency);
  plant.bandwidth_hz = draws.draw(d.bandwidth_hz, plant.bandwidth_hz, kBandwidth);
  plant.encoder_resolution_rad = draws.draw(d.encoder_resolution_rad, plant.encoder_resolution_rad, kEncoder);
  plant.angle_noise_rad = draws.draw(d.angle_noise_rad, plant.angle_noise_rad, kNoise);
  plant.position_disturbance_m = draws.draw(d.position_disturbance_m, plant.position_disturbance_m, kOffset);
  plant.link_error_m = draws.draw(d.link_error_m, plant.link_error_m, kLink);  // the arm itself: from plant.seed
  plant.joint_offset_rad = draws.draw(d.joint_offset_rad, plant.joint_offset_rad, kZero);
  plant.seed = static_cast<unsigned>(draws.uniform(kPlantSeed, 0) * 4294967296.0) + 1u;
  if (d.start_radius_rad > 0.0) {  // uniform in the ball: direction from n normals, radius r u^(1/n)
    const Eigen::Index n = p.scenario.start_q.size();
    Eigen::VectorXd dq(n);
    for (Eigen::Index i = 0; i < n; ++i) dq[i] = draws.normal(kStart, static_cast<std::uint64_t>(i));
    const double radius = d.start_radius_rad * std::pow(draws.uniform(kStart, 1000), 1.0 / static_cast<double>(n));
    if (dq.norm() > 0.0) dq *= radius / dq.norm();
    const auto& limits = p.scenario.problem.robot->limits();
    const Eigen::VectorXd q0 = p.scenario.start_q;
    p.scenario.start_q = (q0 + dq).cwiseMax(limits.position_lower).cwiseMin(limits.position_upper);
    p.record.start_offset_rad = (p.scenario.start_q - q0).norm();
  }
  StudyRun& r = p.record;
  r.run = run;
  r.point = point;
  r.seed = seed;
  r.plant_seed = plant.seed;
  r.latency_s = plant.latency_s;
  r.bandwidth_hz = plant.bandwidth_hz;
  r.encoder_resolution_rad = plant.encoder_resolution_rad;
  r.angle_noise_rad = plant.angle_noise_rad;
  r.position_disturbance_m = plant.position_disturbance_m;
  r.link_error_m = plant.link_error_m;
  r.joint_offset_rad = plant.joint_offset_rad;
  return p;
}

StudyRun run_study_run(const Study& study, std::size_t run) {
  PreparedRun p = prepare_run(study, run);
  const sim::Log log = sim::run(p.scenario, p.method, sim::default_controller_factory());
  StudyRun& r = p.record;
  r.metrics = compute_metrics(log);
  const WindowMaxima window = window_maxima(log, study.thesis.window_start_s, study.thesis.window_end_s);
  r.strict = judge(r.metrics, window, p.method.kind, study.strict);
  r.thesis = judge(r.metrics, window, p.method.kind, study.thesis);
  return r;
}

std::string study_runs_header() {
  return "run,point,variant,alpha,seed,plant_seed,latency_s,bandwidth_hz,encoder_resolution_rad,angle_noise_rad,"
         "position_disturbance_m,link_error_m,joint_offset_rad,start_offset_rad,W_b,W_r,max_error_mm,"
         "max_error_without_offset_mm,max_vc_error,max_velocity_ratio,rms_command_change_radps,max_drift,"
         "infeasible_steps,strict,thesis";
}

std::string study_run_row(const StudyRun& r, const std::string& variant, double alpha) {
  const Metrics& m = r.metrics;
  const int infeasible = m.count(control::StepStatus::Infeasible) + m.count(control::StepStatus::Fallback);
  std::string row = std::to_string(r.run) + "," + std::to_string(r.point) + ",";
  row += variant + "," + study_number(alpha) + "," + std::to_string(r.seed) + "," + std::to_string(r.plant_seed);
  for (const double v :
       {r.latency_s, r.bandwidth_hz, r.encoder_resolution_rad, r.angle_noise_rad, r.position_disturbance_m,
        r.link_error_m, r.joint_offset_rad, r.start_offset_rad, m.W_b, m.W_r, 1e3 * m.max_abs_error_m,
        1e3 * m.max_abs_error_without_offset_m, std::max(m.vc.max_abs, m.vc_end.max_abs), m.max_velocity_ratio,
        m.rms_command_change_radps, m.max_abs_drift})
    row.append(",").append(study_number(v));
  row.append(",").append(std::to_string(infeasible));
  row.append(",").append(r.strict == Rejection::None ? "ok" : to_string(r.strict));
  row.append(",").append(r.thesis == Rejection::None ? "ok" : to_string(r.thesis));
  return row;
}

std::string chunk_file_name(std::size_t chunk) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "chunk_%06zu.csv", chunk);
  return buffer;
}

namespace {

std::string chunk_header(const Study& study, std::size_t chunk, std::size_t rows) {
  char buffer[120];
  std::snprintf(buffer, sizeof buffer, "# holotrack-study-chunk %016" PRIx64 " %zu %zu\n", study.fingerprint, chunk,
                rows);
  return buffer;
}

}  // namespace

std::string run_study_chunk(const Study& study, std::size_t chunk) {
  if (chunk >= study.chunks())
    throw Error({study.source, 0, "chunk"},
                "expected a chunk below " + std::to_string(study.chunks()) + ", got " + std::to_string(chunk));
  const std::size_t first = chunk * static_cast<std::size_t>(study.chunk_runs);
  const std::size_t last = std::min(study.runs(), first + static_cast<std::size_t>(study.chunk_runs));
  std::string text = chunk_header(study, chunk, last - first);
  for (std::size_t run = first; run < last; ++run) {
    const StudyRun r = run_study_run(study, run);
    text += study_run_row(r, study.variants[study.variant_of(r.point)].name, study.alpha_of(r.point)) + "\n";
  }
  return text;
}

std::optional<std::string> complete_chunk_rows(const Study& study, std::size_t chunk, const std::string& file_text) {
  const std::size_t first = chunk * static_cast<std::size_t>(study.chunk_runs);
  if (chunk >= study.chunks()) return std::nullopt;
  const std::size_t rows = std::min(study.runs(), first + static_cast<std::size_t>(study.chunk_runs)) - first;
  const std::string header = chunk_header(study, chunk, rows);
  if (file_text.compare(0, header.size(), header) != 0) return std::nullopt;
  std::string body = file_text.substr(header.size());
  if (static_cast<std::size_t>(std::count(body.begin(), body.end(), '\n')) != rows) return std::nullopt;
  if (!body.empty() && body.back() != '\n') return std::nullopt;
  return body;
}

}  // namespace holotrack::analysis
