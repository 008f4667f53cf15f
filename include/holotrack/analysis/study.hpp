#pragma once
// Robustness studies (docs/study.md): a grid of method settings (variants x alpha of eq 3.83) crossed with seeds,
// each seed drawing the plant's parameters (latency, bandwidth, encoder, noise, accuracy offset, the arm's link and
// zero-offset errors) and a perturbed
// start configuration. Run r of the study is (grid point r / seeds, seed r % seeds); its draws come from a
// counter-based generator (SplitMix64 of a key made of the study's random_seed, the seed, the grid point when
// plants are not shared, and the parameter), so a run gives the same row wherever and in whatever order it runs.
// Runs are cut into chunks of chunk_runs consecutive runs; run_study_chunk is a pure function of (study, chunk).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "holotrack/analysis/feasibility.hpp"
#include "holotrack/io/scenario.hpp"

namespace holotrack::analysis {

// A plant parameter's distribution: fixed a; uniform on [a, b]; normal (mean a, std b) clipped at 0; or one of
// `choices`, equally likely.
struct Distribution {
  enum class Kind { Fixed, Uniform, Normal, Choice };
  Kind kind = Kind::Fixed;
  double a = 0.0, b = 0.0;
  std::vector<double> choices;
  // From two independent uniforms on [0, 1).
  double draw(double u1, double u2) const;
};

// One variant of the method block: a name and the scenario overrides (holotrack run --set spelling) it applies.
struct StudyVariant {
  std::string name;
  std::vector<std::pair<std::string, std::string>> overrides;
};

// The plant parameters a seed draws; unset: the scenario's value.
struct PlantDistributions {
  std::optional<Distribution> latency_s, bandwidth_hz, encoder_resolution_rad, angle_noise_rad, position_disturbance_m;
  std::optional<Distribution> link_error_m, joint_offset_rad;  // the arm's kinematic errors (sim/arm_errors.hpp)
  double start_radius_rad = 0.0;  // start configuration uniform in the ball |dq| <= radius (clipped to the limits)
};

struct Study {
  std::string source;                     // the study file
  std::string scenario_text;              // the scenario path as written in the study file
  std::string method;                     // the method block (label or type) every run uses
  std::vector<StudyVariant> variants;     // at least one
  std::vector<double> alpha;              // eq 3.83 weights of an sqp block; empty: the block's own
  std::vector<io::Scenario> scenarios;    // one per variant, loaded with its overrides
  std::vector<std::size_t> method_index;  // the block of each scenario
  int seeds = 1;
  std::uint64_t random_seed = 1;
  bool common_plants = true;  // seed s draws the same plant at every grid point (paired comparisons)
  int chunk_runs = 8;
  PlantDistributions plant;
  FeasibilityRule strict, thesis;  // the sweep's two rules (thesis: v_c on the arm within 5 mm/s)
  int bootstrap_resamples = 1000;
  std::uint64_t bootstrap_seed = 1;
  std::uint64_t fingerprint = 0;  // of the study file's and the scenario file's bytes

  std::size_t alpha_count() const { return alpha.empty() ? 1 : alpha.size(); }
  std::size_t points() const { return variants.size() * alpha_count(); }
  std::size_t runs() const { return points() * static_cast<std::size_t>(seeds); }
  std::size_t chunks() const { return (runs() + chunk_runs - 1) / static_cast<std::size_t>(chunk_runs); }
  // Grid point p = variant * alpha_count() + alpha index.
  std::size_t variant_of(std::size_t point) const { return point / alpha_count(); }
  // The alpha of point p (the block's own when no grid is given).
  double alpha_of(std::size_t point) const;
};

// Counter-based uniform on [0, 1): SplitMix64 over the words of the key, 53 bits.
double keyed_uniform(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d);

// What run r drew and measured (the row of runs.csv).
struct StudyRun {
  std::size_t run = 0, point = 0;
  int seed = 0;
  unsigned plant_seed = 0;
  double latency_s = 0, bandwidth_hz = 0, encoder_resolution_rad = 0, angle_noise_rad = 0, position_disturbance_m = 0;
  double link_error_m = 0, joint_offset_rad = 0;
  double start_offset_rad = 0;  // |q(0) - scenario start|
  Metrics metrics;
  Rejection strict = Rejection::None, thesis = Rejection::None;
};

// The scenario and method of run r with its draws applied (no simulation).
struct PreparedRun {
  io::Scenario scenario;
  control::MethodSpec method;
  StudyRun record;  // draws filled, metrics empty
};
PreparedRun prepare_run(const Study& study, std::size_t run);

// Runs r (simulation, metrics, both rules). Deterministic.
StudyRun run_study_run(const Study& study, std::size_t run);

// v with the fewest digits (15 to 17) that read back bit for bit; "nan", "inf" as printf writes them.
std::string study_number(double v);

// The CSV header of runs.csv and one row (numbers as study_number writes them).
std::string study_runs_header();
std::string study_run_row(const StudyRun& run, const std::string& variant, double alpha);

// Chunk k: runs [k chunk_runs, min((k + 1) chunk_runs, runs)). The chunk file's text: a first line
// "# holotrack-study-chunk <fingerprint> <k> <rows>", then one row per run. Throws holotrack::Error for k out of
// range.
std::string run_study_chunk(const Study& study, std::size_t chunk);
std::string chunk_file_name(std::size_t chunk);  // chunk_000012.csv

// The rows of a chunk file when it is complete and of this study (header and row count); nullopt otherwise.
std::optional<std::string> complete_chunk_rows(const Study& study, std::size_t chunk, const std::string& file_text);

}  // namespace holotrack::analysis
