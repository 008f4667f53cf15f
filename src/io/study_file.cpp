// load_study: the study file's keys in order (docs/study.md), then the scenario of every variant.
#include "holotrack/io/study_file.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "holotrack/analysis/sweep.hpp"
#include "holotrack/io/sweep_journal.hpp"
#include "holotrack/io/yaml_reader.hpp"
#include "holotrack/sim/run.hpp"

namespace holotrack::io {
namespace {

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// `- key=value` items in the --set spelling.
std::vector<std::pair<std::string, std::string>> read_overrides(const YamlNode& node) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const YamlNode& item : node.items()) {
    try {
      out.push_back(parse_override(item.as_string()));
    } catch (const Error& e) {
      item.fail(e.message());
    }
  }
  return out;
}

// A number (fixed), or {uniform: [lo, hi]}, {normal: [mean, std]}, {choice: [v1, ...]}; values >= 0.
analysis::Distribution read_distribution(const YamlNode& node) {
  analysis::Distribution d;
  if (!node.is_map()) {
    d.a = node.as_number();
    if (d.a < 0.0) node.fail("expected a value >= 0, got " + std::to_string(d.a));
    return d;
  }
  node.check_keys({"uniform", "normal", "choice"});
  if (node.yaml().size() != 1) node.fail("expected one of uniform, normal or choice");
  if (const auto u = node.find("uniform")) {
    const Eigen::VectorXd v = u->as_vector(2);
    if (!(v[0] >= 0.0 && v[1] >= v[0])) u->fail("expected [lo, hi] with 0 <= lo <= hi");
    return {analysis::Distribution::Kind::Uniform, v[0], v[1], {}};
  }
  if (const auto n = node.find("normal")) {
    const Eigen::VectorXd v = n->as_vector(2);
    if (!(v[1] >= 0.0)) n->fail("expected [mean, std] with std >= 0");
    return {analysis::Distribution::Kind::Normal, v[0], v[1], {}};
  }
  const YamlNode c = node.child("choice");
  const Eigen::VectorXd v = c.as_vector(-1);
  if (v.minCoeff() < 0.0) c.fail("expected values >= 0");
  return {analysis::Distribution::Kind::Choice, 0.0, 0.0, std::vector<double>(v.begin(), v.end())};
}

void read_plant(const YamlNode& node, analysis::PlantDistributions& plant) {
  node.expect_map();
  node.check_keys({"latency_s", "bandwidth_hz", "encoder_resolution_rad", "angle_noise_rad", "position_disturbance_m",
                   "link_error_m", "joint_offset_rad", "start_radius_rad"});
  if (const auto n = node.find("latency_s")) plant.latency_s = read_distribution(*n);
  if (const auto n = node.find("bandwidth_hz")) {
    plant.bandwidth_hz = read_distribution(*n);
    const auto& d = *plant.bandwidth_hz;
    const bool positive = d.kind == analysis::Distribution::Kind::Choice
                              ? *std::min_element(d.choices.begin(), d.choices.end()) > 0.0
                          : d.kind == analysis::Distribution::Kind::Normal ? d.a - 4.0 * d.b > 0.0
                                                                           : d.a > 0.0;
    if (!positive) n->fail("expected a bandwidth > 0 Hz (a normal's mean at least 4 std above 0)");
  }
  if (const auto n = node.find("encoder_resolution_rad")) plant.encoder_resolution_rad = read_distribution(*n);
  if (const auto n = node.find("angle_noise_rad")) plant.angle_noise_rad = read_distribution(*n);
  if (const auto n = node.find("position_disturbance_m")) plant.position_disturbance_m = read_distribution(*n);
  if (const auto n = node.find("link_error_m")) plant.link_error_m = read_distribution(*n);  // any plant type
  if (const auto n = node.find("joint_offset_rad")) plant.joint_offset_rad = read_distribution(*n);
  if (const auto n = node.find("start_radius_rad")) {
    plant.start_radius_rad = n->as_number();
    if (plant.start_radius_rad < 0.0) n->fail("expected a radius >= 0 rad");
  }
}

void read_feasible(const YamlNode& node, analysis::Study& study) {
  node.expect_map();
  node.check_keys({"error_mm", "start_s", "end_s", "vc"});
  study.thesis.kind = analysis::FeasibilityKind::Thesis;
  study.thesis.max_abs_vc_error = 0.005;  // 5 mm/s on the arm, as holotrack sweep --feasible thesis
  if (const auto n = node.find("error_mm")) {
    const double e = n->as_number();
    if (!(e > 0.0)) n->fail("expected a bound > 0 mm");
    study.strict.max_abs_error_m = study.thesis.max_abs_error_m = 1e-3 * e;
  }
  if (const auto n = node.find("start_s")) study.thesis.window_start_s = n->as_number();
  if (const auto n = node.find("end_s")) study.thesis.window_end_s = n->as_number();
  if (const auto n = node.find("vc")) study.strict.max_abs_vc_error = n->as_number();
}

// The scenario of one variant, its method block checked for what the study needs.
void load_variant(analysis::Study& study, const YamlNode& method_node, const std::string& scenario_path,
                  const std::vector<std::pair<std::string, std::string>>& common, const analysis::StudyVariant& v) {
  auto overrides = common;
  overrides.insert(overrides.end(), v.overrides.begin(), v.overrides.end());
  io::Scenario s = load_scenario(scenario_path, overrides);
  std::size_t index = 0;
  try {
    index = sim::select_methods(s, {study.method}, "method").front();
  } catch (const Error& e) {
    method_node.fail(e.message());
  }
  const control::MethodSpec& m = s.methods[index];
  if (!study.alpha.empty() && m.kind != control::MethodKind::Sqp)
    method_node.fail("expected an sqp block for an alpha grid, got " + m.label + " (" + control::to_string(m.kind) +
                     ")");
  if (m.kind == control::MethodKind::Sqp && m.sqp.time_budget_us > 0.0)
    method_node.fail(
        "expected a block without time_budget_us (a wall-clock budget makes a run depend on the "
        "machine), got " +
        std::to_string(m.sqp.time_budget_us) + " us");
  study.scenarios.push_back(std::move(s));
  study.method_index.push_back(index);
}

}  // namespace

analysis::Study load_study(const std::string& path) {
  const YamlDocument doc = parse_yaml_file(path);
  const YamlNode root = YamlNode::root(doc);
  if (root.is_null()) root.fail("expected a mapping of study keys, got an empty document");
  root.expect_map();
  root.check_keys({"scenario", "method", "set", "alpha", "variants", "seeds", "random_seed", "common_plants",
                   "chunk_runs", "plant", "feasible", "bootstrap"});
  analysis::Study study;
  study.source = path;
  const YamlNode scenario_node = root.child("scenario");
  study.scenario_text = scenario_node.as_string();
  namespace fs = std::filesystem;
  const fs::path scenario_path = fs::path(path).parent_path() / study.scenario_text;
  if (!fs::exists(scenario_path)) scenario_node.fail("expected a scenario file, got no file " + scenario_path.string());
  const YamlNode method_node = root.child("method");
  study.method = method_node.as_string();
  std::vector<std::pair<std::string, std::string>> common;
  if (const auto n = root.find("set")) common = read_overrides(*n);
  if (const auto n = root.find("alpha")) {
    if (n->is_sequence()) {
      const Eigen::VectorXd a = n->as_vector(-1);
      study.alpha.assign(a.begin(), a.end());
    } else {
      try {
        study.alpha = analysis::parse_grid(n->as_string(), n->key());
      } catch (const Error& e) {
        n->fail(e.message());
      }
    }
    for (const double a : study.alpha)
      if (!(a >= 0.0 && a <= 1.0)) n->fail("expected weights in [0, 1], got " + std::to_string(a));
  }
  if (const auto n = root.find("variants")) {
    for (const YamlNode& item : n->named_items()) {
      item.expect_map();
      item.check_keys({"name", "set"});
      analysis::StudyVariant v{item.child("name").as_string(), {}};
      if (const auto s = item.find("set")) v.overrides = read_overrides(*s);
      for (const auto& other : study.variants)
        if (other.name == v.name) item.child("name").fail("expected a name no other variant has, got " + v.name);
      study.variants.push_back(std::move(v));
    }
    if (study.variants.empty()) n->fail("expected at least one variant");
  } else {
    study.variants.push_back({"base", {}});
  }
  study.seeds = static_cast<int>(root.child("seeds").as_integer(2, 1000000));
  if (const auto n = root.find("random_seed"))
    study.random_seed = static_cast<std::uint64_t>(n->as_integer(0, 1LL << 62));
  if (const auto n = root.find("common_plants")) study.common_plants = n->as_bool();
  if (const auto n = root.find("chunk_runs")) study.chunk_runs = static_cast<int>(n->as_integer(1, 100000));
  if (const auto n = root.find("plant")) read_plant(*n, study.plant);
  study.thesis.kind = analysis::FeasibilityKind::Thesis;
  study.thesis.max_abs_vc_error = 0.005;
  if (const auto n = root.find("feasible")) read_feasible(*n, study);
  if (const auto n = root.find("bootstrap")) {
    n->expect_map();
    n->check_keys({"resamples", "seed"});
    if (const auto r = n->find("resamples")) study.bootstrap_resamples = static_cast<int>(r->as_integer(1, 1000000));
    if (const auto s = n->find("seed")) study.bootstrap_seed = static_cast<std::uint64_t>(s->as_integer(0, 1LL << 62));
  }
  for (const auto& v : study.variants) load_variant(study, method_node, scenario_path.string(), common, v);
  const bool varied = study.plant.latency_s || study.plant.bandwidth_hz || study.plant.encoder_resolution_rad ||
                      study.plant.angle_noise_rad || study.plant.position_disturbance_m;
  if (varied && study.scenarios.front().plant.kind == PlantKind::Ideal)
    root.child("plant").fail(
        "expected a scenario with a kinematic or mujoco plant for plant distributions, got "
        "the ideal plant (set plant.type=kinematic)");
  study.fingerprint = sweep_fingerprint(file_bytes(path) + '\0' + file_bytes(scenario_path.string()));
  return study;
}

}  // namespace holotrack::io
