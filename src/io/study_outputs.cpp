// runs.csv and summary.csv of a robustness study from its chunk files (docs/study.md).
#include "holotrack/io/study_outputs.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "holotrack/analysis/pareto.hpp"
#include "holotrack/error.hpp"
#include "holotrack/io/csv_log.hpp"

namespace holotrack::io {
namespace {

namespace fs = std::filesystem;

// Columns of runs.csv (analysis::study_runs_header).
constexpr std::size_t kPointColumn = 1, kFirstMetricColumn = 14, kStrictColumn = 23, kThesisColumn = 24, kColumns = 25;

nlohmann::json distribution_json(const std::optional<analysis::Distribution>& d) {
  if (!d) return nullptr;
  switch (d->kind) {
    case analysis::Distribution::Kind::Fixed: return d->a;
    case analysis::Distribution::Kind::Uniform: return {{"uniform", {d->a, d->b}}};
    case analysis::Distribution::Kind::Normal: return {{"normal", {d->a, d->b}}};
    case analysis::Distribution::Kind::Choice: return {{"choice", d->choices}};
  }
  return nullptr;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::string study_json_header(const analysis::Study& study) {
  nlohmann::json j;
  j["holotrack_study"] = 1;
  j["study"] = fs::path(study.source).filename().string();
  j["scenario"] = study.scenario_text;
  j["method"] = study.method;
  nlohmann::json variants = nlohmann::json::array();
  for (const auto& v : study.variants) {
    nlohmann::json set = nlohmann::json::array();
    for (const auto& [key, value] : v.overrides) set.push_back(key + "=" + value);
    variants.push_back({{"name", v.name}, {"set", set}});
  }
  j["variants"] = variants;
  j["alpha"] = study.alpha;
  j["seeds"] = study.seeds;
  j["random_seed"] = study.random_seed;
  j["common_plants"] = study.common_plants;
  j["chunk_runs"] = study.chunk_runs;
  j["points"] = study.points();
  j["runs"] = study.runs();
  const auto& p = study.plant;
  j["plant"] = {{"latency_s", distribution_json(p.latency_s)},
                {"bandwidth_hz", distribution_json(p.bandwidth_hz)},
                {"encoder_resolution_rad", distribution_json(p.encoder_resolution_rad)},
                {"angle_noise_rad", distribution_json(p.angle_noise_rad)},
                {"position_disturbance_m", distribution_json(p.position_disturbance_m)},
                {"link_error_m", distribution_json(p.link_error_m)},
                {"joint_offset_rad", distribution_json(p.joint_offset_rad)},
                {"start_radius_rad", p.start_radius_rad}};
  const double strict_vc = study.strict.max_abs_vc_error;
  j["feasible"] = {{"error_mm", 1e3 * study.strict.max_abs_error_m},
                   {"strict_vc", std::isfinite(strict_vc) ? nlohmann::json(strict_vc) : nlohmann::json(nullptr)},
                   {"thesis_window_s", {study.thesis.window_start_s, study.thesis.window_end_s}},
                   {"thesis_vc", study.thesis.max_abs_vc_error}};
  j["bootstrap"] = {{"resamples", study.bootstrap_resamples}, {"seed", study.bootstrap_seed}};
  char fingerprint[20];
  std::snprintf(fingerprint, sizeof fingerprint, "%016" PRIx64, study.fingerprint);
  j["fingerprint"] = fingerprint;
  return "# " + j.dump() + "\n";
}

std::vector<PointSummary> summarize_study(const analysis::Study& study, const std::string& rows) {
  const std::size_t points = study.points();
  std::vector<std::array<std::vector<double>, kStudyMetrics.size()>> values(points);
  std::vector<int> strict(points, 0), thesis(points, 0);
  std::vector<std::vector<std::array<double, 2>>> objectives(points);
  std::istringstream in(rows);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    std::vector<std::string> fields;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
    auto fail = [&](const std::string& what) {
      throw Error({"runs.csv", line_number + 2, "row"}, "expected " + what + ", got '" + line + "'");
    };
    if (fields.size() != kColumns) fail(std::to_string(kColumns) + " columns");
    const std::size_t point = std::stoul(fields[kPointColumn]);
    if (point >= points) fail("a grid point below " + std::to_string(points));
    for (std::size_t k = 0; k < kStudyMetrics.size(); ++k)
      values[point][k].push_back(std::strtod(fields[kFirstMetricColumn + k].c_str(), nullptr));
    objectives[point].push_back({values[point][0].back(), values[point][1].back()});
    strict[point] += fields[kStrictColumn] == "ok" ? 1 : 0;
    thesis[point] += fields[kThesisColumn] == "ok" ? 1 : 0;
  }
  std::vector<PointSummary> summary(points);
  std::vector<analysis::Objectives> means(points);
  for (std::size_t p = 0; p < points; ++p) {
    PointSummary& s = summary[p];
    s.point = p;
    s.variant = study.variants[study.variant_of(p)].name;
    s.alpha = study.alpha_of(p);
    for (std::size_t k = 0; k < kStudyMetrics.size(); ++k) s.stats[k] = analysis::sample_stats(values[p][k]);
    const double n = static_cast<double>(std::max<std::size_t>(1, values[p][0].size()));
    s.p_feasible_strict = strict[p] / n;
    s.p_feasible_thesis = thesis[p] / n;
    means[p] = {s.stats[0].mean, s.stats[1].mean};
  }
  for (const std::size_t p : analysis::pareto_front(means)) summary[p].pareto = true;
  const auto stability = analysis::pareto_stability(objectives, study.bootstrap_resamples, study.bootstrap_seed);
  for (std::size_t p = 0; p < points; ++p) summary[p].stability = stability[p];
  return summary;
}

std::string summary_csv(const std::vector<PointSummary>& summary) {
  std::string text = "point,variant,alpha,runs";
  for (const char* m : kStudyMetrics)
    for (const char* s : {"mean_", "std_", "lo95_", "hi95_"}) text += std::string(",") + s + m;
  text += ",p_feasible_strict,p_feasible_thesis,pareto_of_means,pareto_stability\n";
  for (const auto& s : summary) {
    text += std::to_string(s.point) + "," + s.variant + "," + analysis::study_number(s.alpha) + ",";
    text += std::to_string(s.stats[0].n);
    for (const auto& st : s.stats)
      for (const double v : {st.mean, st.std, st.lo, st.hi}) text.append(",").append(analysis::study_number(v));
    for (const double v : {s.p_feasible_strict, s.p_feasible_thesis})
      text.append(",").append(analysis::study_number(v));
    text.append(s.pareto ? ",1," : ",0,").append(analysis::study_number(s.stability)).append("\n");
  }
  return text;
}

std::vector<bool> completed_chunks(const analysis::Study& study, const std::string& dir) {
  std::vector<bool> done(study.chunks(), false);
  for (std::size_t k = 0; k < done.size(); ++k) {
    const fs::path path = fs::path(dir) / "chunks" / analysis::chunk_file_name(k);
    std::error_code ec;
    if (fs::exists(path, ec)) done[k] = analysis::complete_chunk_rows(study, k, read_file(path)).has_value();
  }
  return done;
}

void write_chunk(const std::string& dir, std::size_t chunk, const std::string& text) {
  write_file_atomically((fs::path(dir) / "chunks" / analysis::chunk_file_name(chunk)).string(), text);
}

std::vector<PointSummary> assemble_study(const analysis::Study& study, const std::string& dir) {
  std::string rows;
  for (std::size_t k = 0; k < study.chunks(); ++k) {
    const fs::path path = fs::path(dir) / "chunks" / analysis::chunk_file_name(k);
    const auto body = analysis::complete_chunk_rows(study, k, read_file(path));
    if (!body)
      throw Error({path.string(), 0, "chunk"}, "expected a complete chunk " + std::to_string(k) +
                                                   " of this study, got none (run the study again "
                                                   "with --resume)");
    rows += *body;
  }
  const auto summary = summarize_study(study, rows);
  write_file_atomically((fs::path(dir) / "runs.csv").string(),
                        study_json_header(study) + analysis::study_runs_header() + "\n" + rows);
  write_file_atomically((fs::path(dir) / "summary.csv").string(), summary_csv(summary));
  return summary;
}

}  // namespace holotrack::io
