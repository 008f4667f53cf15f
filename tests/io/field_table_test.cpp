// The field tables (holotrack/io/field_table.hpp) as the scenario reader uses them: every out-of-range value,
// unknown key and wrong unit spelling is refused at the file, line and key of the YAML text written here (lines
// found by searching that text); every member the reader sets is reached by its table's key; docs/scenario.md
// holds exactly the generated schema tables.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "holotrack/control/settings_fields.hpp"
#include "holotrack/io/schema_markdown.hpp"
#include "scenario_files.hpp"

namespace holotrack {
namespace {

using io::FieldKind;

// The methods section with one block of `type` whose body is `lines` (each "    key: value").
std::string with_block(const std::string& type, const std::string& lines, const std::string& plant = "") {
  return test::thesis_4_5_scenario_head("fields", "1", true) + plant + "methods:\n  - name: m\n    type: " + type +
         "\n" + lines;
}

std::string with_plant(const std::string& lines) { return with_block("kc", "", "plant:\n  type: kinematic\n" + lines); }

// A value of field f outside its range (nullopt when the range is unbounded), as YAML text.
template <class S>
std::optional<std::string> out_of_range(const io::Field<S>& f) {
  const io::Range& r = f.range;
  if (std::isfinite(r.lo)) return io::format_field_number(r.lo_open ? r.lo : r.lo - 1.0);
  if (std::isfinite(r.hi)) return io::format_field_number(r.hi_open ? r.hi : r.hi + 1.0);
  return std::nullopt;
}

// For every bounded number of `table`: `block(key: bad)` is refused at that line and key, saying what was expected.
template <class S>
void expect_ranges_refused(const io::FieldTable<S>& table, const std::function<std::string(const std::string&)>& block,
                           const std::string& prefix, const std::string& indent) {
  int checked = 0;
  for (const auto& f : table) {
    if (f.kind != FieldKind::Number && f.kind != FieldKind::Integer && f.kind != FieldKind::Gains) continue;
    const auto bad = out_of_range(f);
    if (!bad) continue;
    const std::string key = f.si_key();
    const bool list = f.kind == FieldKind::Gains;
    const std::string value = list ? "[1, " + *bad + ", 1]" : *bad;  // its 2nd item; 3 task rows, or kv of 3 joints
    const std::string line = indent + key + ": " + value + "\n";
    // Integers are refused as they are read ("an integer in [lo, hi]"), numbers by the table's rule.
    const std::string part = f.kind == FieldKind::Integer ? "expected an integer in [" : "expected " + f.range.expected;
    if (list && f.per_joint) {
      test::expect_load_error(block(indent + key + ": [1, " + *bad + ", 1, 1, 1, 1, 1]\n"), prefix + key + "[2]",
                              key + ":", part);
    } else {
      test::expect_load_error(block(line), prefix + key + (list ? "[2]" : ""), key + ":", part);
    }
    ++checked;
  }
  EXPECT_GT(checked, 0) << prefix;
}

TEST(FieldTables, OutOfRangeValuesAreRefusedAtTheirLine) {
  expect_ranges_refused(
      control::kc_fields(), [](const std::string& l) { return with_block("kc", l); }, "methods.m.", "    ");
  expect_ranges_refused(
      control::qp_fields(), [](const std::string& l) { return with_block("qp", l); }, "methods.m.", "    ");
  expect_ranges_refused(
      control::sqp_fields(), [](const std::string& l) { return with_block("sqp", l); }, "methods.m.", "    ");
  expect_ranges_refused(
      control::sqp_objective_fields(), [](const std::string& l) { return with_block("sqp", "    objective:\n" + l); },
      "methods.m.objective.", "      ");
  expect_ranges_refused(io::PlantSpec::fields(), with_plant, "plant.", "  ");
}

TEST(FieldTables, UnknownKeysAndWrongUnitsAreRefusedAtTheirLine) {
  // A misspelt key: the nearest known one is suggested.
  test::expect_load_error(with_block("sqp", "    alpha: 0.5\n    epsilon_rads: 0.1\n"), "methods.m.epsilon_rads",
                          "epsilon_rads", "did you mean 'epsilon_radps'?");
  test::expect_load_error(with_block("qp", "    fd_delta_deg: 1\n"), "methods.m.fd_delta_deg", "fd_delta_deg",
                          "did you mean 'fd_delta_rad'?");
  // A unit the quantity has no spelling for, and two spellings of one quantity.
  test::expect_load_error(with_plant("  seed: 3\n  angle_noise_mm: 1\n"), "plant.angle_noise_mm", "angle_noise_mm",
                          "did you mean 'angle_noise_rad'?");
  // (at the later spelling of the table's, naming the line of the other)
  const std::string both =
      with_plant("  position_disturbance_mm: 5\n  bandwidth_hz: 10\n  position_disturbance_m: 0.005\n");
  test::expect_load_error(both, "plant.position_disturbance_mm", "position_disturbance_mm:",
                          "got both 'position_disturbance_m' (line " +
                              std::to_string(test::line_of(both, "position_disturbance_m:")) + ")");
  // A word outside the field's words, a list for a number.
  test::expect_load_error(with_block("kc", "    k_b: 1\n    velocity_limits: clip\n"), "methods.m.velocity_limits",
                          "velocity_limits", "expected one of clamp | scale");
  test::expect_load_error(with_block("qp", "    alpha_b: [1, 2]\n"), "methods.m.alpha_b", "alpha_b",
                          "expected a number");
  // A default that the task makes wrong: 3 gains of K_p for a full pose; at the block, named "(the default value)".
  std::string pose = with_block("kc", "    k_b: 1\n");
  pose = test::replace(pose, "  position_only: true\n", "  position_only: false\n");
  test::expect_load_error(pose, "methods.m.kp_per_s", "  - name: m", "expected 6 gains (one per task row), got 3");
}

// A value of f's type in its range and unlike `current` (the default), as YAML text.
template <class S>
std::string other_value(const io::Field<S>& f, const io::FieldValue& current, const io::FieldContext& context) {
  switch (f.kind) {
    case FieldKind::Number: {
      const double now = std::get<double>(current);
      for (const double x : {0.37, 0.5, 0.05, 2.5, 7.0, 1e-3})
        if (f.range.contains(x) && x != now) return io::format_field_number(x);
      break;
    }
    case FieldKind::Integer: {
      const long long now = std::get<long long>(current);
      return std::to_string(now + 1 <= static_cast<long long>(f.range.hi) ? now + 1 : now - 1);
    }
    case FieldKind::Flag: return std::get<bool>(current) ? "false" : "true";
    case FieldKind::Word:
      for (const auto& w : f.words)
        if (w != std::get<std::string>(current)) return w;
      break;
    case FieldKind::Gains: {
      std::string out = "[";
      const int n = f.per_joint ? context.dof : context.task_rows;
      for (int i = 0; i < n; ++i) out += (i ? ", " : "") + io::format_field_number(1.25 + i);
      return out + "]";
    }
    case FieldKind::Custom: break;
  }
  ADD_FAILURE() << f.key << ": no other value";
  return "";
}

// Every non-Custom field of `table` at a value other than the default, one "key: value" line each.
template <class S>
std::string every_key(const io::FieldTable<S>& table, const std::string& indent, const io::FieldContext& context) {
  const S defaults{};
  std::string out;
  for (const auto& f : table)
    if (f.get) out += indent + f.si_key() + ": " + other_value(f, f.get(defaults), context) + "\n";
  return out;
}

// Each field the table reads arrived in the struct with the value written, and none kept its default.
template <class S>
void expect_all_changed(const io::FieldTable<S>& table, const S& read) {
  const S defaults{};
  for (const auto& f : table) {
    if (f.get) {
      EXPECT_NE(f.get(read), f.get(defaults)) << f.key;
    }
  }
}

TEST(FieldTables, ArmErrorsAreReadInTheirUnitsAndNegativesRefused) {
  // The arm's kinematic errors (sim/arm_errors.hpp): mm and deg spellings read as SI (1e-15: one conversion's
  // rounding), a negative standard deviation refused at its line and key.
  const io::Scenario read = test::load_text(with_plant("  link_error_mm: 0.5\n  joint_offset_deg: 0.1\n"));
  EXPECT_NEAR(read.plant.link_error_m, 5e-4, 1e-15);
  EXPECT_NEAR(read.plant.joint_offset_rad, 0.1 * M_PI / 180.0, 1e-15);
  test::expect_load_error(with_plant("  seed: 3\n  link_error_mm: -1\n"), "plant.link_error_mm", "link_error_mm",
                          "a standard deviation >= 0");
  test::expect_load_error(with_plant("  joint_offset_rad: -0.001\n"), "plant.joint_offset_rad", "joint_offset_rad",
                          "a standard deviation >= 0");
}

TEST(FieldTables, EveryMemberTheReaderSetsHasItsKey) {
  const io::FieldContext context{3, 7};
  const std::string objective = "    objective:\n" + every_key(control::sqp_objective_fields(), "      ", context) +
                                "      failed_joints: [right_w0]\n"
                                "      avoidance_point: {link: right_lower_elbow, offset_mm: [50, 0, 0]}\n";
  const std::string plant = "plant:\n" + every_key(io::PlantSpec::fields(), "  ", context);
  const std::string text = test::thesis_4_5_scenario_head("fields", "1", true) + plant +
                           "methods:\n"
                           "  - name: kc\n    type: kc\n" +
                           every_key(control::kc_fields(), "    ", context) + "  - name: qp\n    type: qp\n" +
                           every_key(control::qp_fields(), "    ", context) + "  - name: sqp\n    type: sqp\n" +
                           every_key(control::sqp_fields(), "    ", context) + objective;
  SCOPED_TRACE(text);
  const io::Scenario s = test::load_text(text);
  ASSERT_EQ(s.methods.size(), 3u);
  const auto& kc = s.methods[0].kc;
  const auto& qp = s.methods[1].qp;
  const auto& sqp = s.methods[2].sqp;
  expect_all_changed(control::kc_fields(), kc);
  expect_all_changed(control::qp_fields(), qp);
  expect_all_changed(control::sqp_fields(), sqp);
  expect_all_changed(control::sqp_objective_fields(), sqp.objective);
  expect_all_changed(io::PlantSpec::fields(), s.plant);

  // Member by member, written out here rather than through the tables: a member that no key reaches keeps its
  // default and fails here.
  const control::KcSettings dkc;
  EXPECT_NE(kc.kp_per_s, dkc.kp_per_s);
  EXPECT_NE(kc.k_b, dkc.k_b);
  EXPECT_NE(kc.k_r, dkc.k_r);
  EXPECT_NE(kc.wb_push, dkc.wb_push);
  EXPECT_NE(kc.gradients, dkc.gradients);
  EXPECT_NE(kc.k_joint_limits, dkc.k_joint_limits);
  EXPECT_NE(kc.velocity_limits, dkc.velocity_limits);
  EXPECT_NE(kc.pinv_tolerance, dkc.pinv_tolerance);
  const control::QpSettings dqp;
  EXPECT_NE(qp.k1_per_s, dqp.k1_per_s);
  EXPECT_NE(qp.alpha_b, dqp.alpha_b);
  EXPECT_NE(qp.alpha_r, dqp.alpha_r);
  EXPECT_NE(qp.derivatives, dqp.derivatives);
  EXPECT_NE(qp.fd_delta_rad, dqp.fd_delta_rad);
  EXPECT_NE(qp.regularization, dqp.regularization);
  const control::SqpSettings dsqp;
  EXPECT_NE(sqp.alpha, dsqp.alpha);
  EXPECT_NE(sqp.epsilon_radps, dsqp.epsilon_radps);
  EXPECT_NE(sqp.tolerance, dsqp.tolerance);
  EXPECT_NE(sqp.max_iterations, dsqp.max_iterations);
  EXPECT_NE(sqp.time_budget_us, dsqp.time_budget_us);
  EXPECT_NE(sqp.smoothing_weight, dsqp.smoothing_weight);
  EXPECT_NE(sqp.backend, dsqp.backend);
  EXPECT_NE(sqp.horizon, dsqp.horizon);
  EXPECT_NE(sqp.horizon_metric, dsqp.horizon_metric);
  EXPECT_NE(sqp.latency_s, dsqp.latency_s);
  EXPECT_NE(sqp.tracking_gain_per_s, dsqp.tracking_gain_per_s);
  const control::SqpObjectiveWeights dw;
  const auto& w = sqp.objective;
  for (const auto& [name, got, def] : std::vector<std::tuple<const char*, double, double>>{
           {"thesis", w.thesis, dw.thesis},
           {"tip_manipulability", w.tip_manipulability, dw.tip_manipulability},
           {"joint_limit_distance", w.joint_limit_distance, dw.joint_limit_distance},
           {"velocity_norm", w.velocity_norm, dw.velocity_norm},
           {"relative_manipulability", w.relative_manipulability, dw.relative_manipulability},
           {"min_semi_axis", w.min_semi_axis, dw.min_semi_axis},
           {"inverse_condition", w.inverse_condition, dw.inverse_condition},
           {"polytope_volume", w.polytope_volume, dw.polytope_volume},
           {"extended_manipulability", w.extended_manipulability, dw.extended_manipulability},
           {"null_space_manipulability", w.null_space_manipulability, dw.null_space_manipulability},
           {"avoidance", w.avoidance, dw.avoidance}})
    EXPECT_NE(got, def) << name;
  EXPECT_EQ(w.failed_joints, std::vector<int>{4});  // right_w0 is the 5th joint
  EXPECT_EQ(w.avoidance_link, "right_lower_elbow");
  EXPECT_NEAR(w.avoidance_offset_m.x(), 0.05, 1e-15);  // 50 mm; 1e-15: one rounding of 50 * 1e-3
  const io::PlantSpec dp;
  const auto& p = s.plant;
  EXPECT_NE(p.kind, dp.kind);
  EXPECT_NE(p.bandwidth_hz, dp.bandwidth_hz);
  EXPECT_NE(p.substeps, dp.substeps);
  EXPECT_NE(p.latency_s, dp.latency_s);
  EXPECT_NE(p.encoder_resolution_rad, dp.encoder_resolution_rad);
  EXPECT_NE(p.angle_noise_rad, dp.angle_noise_rad);
  EXPECT_NE(p.position_disturbance_m, dp.position_disturbance_m);
  EXPECT_NE(p.seed, dp.seed);
  EXPECT_NE(p.timestep_s, dp.timestep_s);
  EXPECT_EQ(p.kv.size(), 7);
  EXPECT_NE(p.gravity_compensation, dp.gravity_compensation);
}

TEST(FieldTables, ValidateAndTheReaderGiveOneMessage) {
  // The struct's own validate() (no YAML) and the reader's error at the node come from the same rule.
  control::SqpSettings s;
  s.alpha = 1.5;
  try {
    s.validate("file.yaml", "methods.m");
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().key, "methods.m.alpha");
    EXPECT_EQ(e.message(), "expected alpha in [0, 1], got 1.5");
  }
  test::expect_load_error(with_block("sqp", "    alpha: 1.5\n"), "methods.m.alpha", "alpha: 1.5",
                          "expected alpha in [0, 1], got 1.5");
  io::PlantSpec plant;
  plant.kv = Eigen::VectorXd::Constant(3, 1.0);
  try {
    plant.validate(7, "file.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().key, "plant.kv");
    EXPECT_EQ(e.message(), "expected 7 gains (one per joint), got 3");
  }
}

TEST(FieldTables, DocsHoldTheGeneratedSchemaTables) {
  const std::string path = std::string(HOLOTRACK_SOURCE_DIR) + "/docs/scenario.md";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::stringstream text;
  text << in.rdbuf();
  for (const auto& name : io::schema_table_names())
    EXPECT_NE(text.str().find("<!-- schema:" + name + " -->\n"), std::string::npos) << "no table " << name;
  EXPECT_EQ(io::with_schema_tables(text.str(), path), text.str())
      << "docs/scenario.md's schema tables differ from the field tables: run holotrack schema --update " << path;
  // The generator replaces what is between the markers, and only that.
  const std::string doc = "prose\n<!-- schema:qp -->\n| stale |\n<!-- /schema -->\nmore prose\n";
  EXPECT_EQ(io::with_schema_tables(doc, "x.md"),
            "prose\n<!-- schema:qp -->\n" + io::schema_table("qp") + "<!-- /schema -->\nmore prose\n");
  EXPECT_THROW(io::with_schema_tables("<!-- schema:qp -->\n| a |\n", "x.md"), Error);
  EXPECT_THROW(io::with_schema_tables("<!-- schema:nope -->\n<!-- /schema -->\n", "x.md"), Error);
}

}  // namespace
}  // namespace holotrack
