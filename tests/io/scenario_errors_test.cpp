// Every way a scenario can be wrong gives one holotrack::Error naming the scenario file, the line (found here
// by searching the text the test wrote) and the dotted key.
#include <gtest/gtest.h>

#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"
#include "scenario_files.hpp"

namespace holotrack {
namespace {

using test::base_scenario;
using test::line_of;
using test::replace;

struct Case {
  const char* name;
  std::string text;                // the scenario
  std::string key;                 // expected dotted key
  std::string needle;              // text of the line the error must point at
  std::vector<std::string> parts;  // fragments the message must contain
};

void expect_error(const Case& c) {
  SCOPED_TRACE(c.name);
  test::TempFolder dir;
  const std::string path = dir.write("scenario.yaml", c.text);
  try {
    io::load_scenario(path);
    ADD_FAILURE() << "loaded without error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, path) << e.what();
    EXPECT_EQ(e.where().line, line_of(c.text, c.needle)) << e.what();
    EXPECT_EQ(e.where().key, c.key) << e.what();
    for (const auto& part : c.parts)
      EXPECT_NE(e.message().find(part), std::string::npos) << "'" << part << "' not in: " << e.what();
  }
}

const std::string kStartQ = "q_rad: [pi/6, -pi/6, pi/3, pi/4, -pi/3, pi/4, 0]";
const std::string kTip = "  tip_link: thesis_end_effector\n";
const std::string kKc = "    k_b: 5\n";
const std::string kRows = "      rows: [[1, 0, 0, 0, 0, 0]]\n";
const std::string kSqpBlock = "  - name: sqp\n    type: sqp\n    alpha: 0.9\n";

TEST(ScenarioErrors, UnknownKeysSuggestTheNearest) {
  const std::string b = base_scenario();
  expect_error({"top level",
                replace(b, "model:\n", "modle:\n"),
                "modle",
                "modle:",
                {"unknown key 'modle'", "did you mean 'model'"}});
  expect_error({"in a method",
                replace(b, "    alpha: 0.9\n", "    aplha: 0.9\n"),
                "methods.sqp.aplha",
                "aplha",
                {"did you mean 'alpha'", "expected one of"}});
  expect_error({"another method's setting",
                replace(b, kKc, kKc + "    alpha: 0.3\n"),
                "methods.kc.alpha",
                "alpha: 0.3",
                {"setting of sqp methods"}});
  expect_error({"in a constraint",
                replace(b, kRows, kRows + "      ofset_m: [0, 0, 0]\n"),
                "task.constraints.elbow_plane.ofset_m",
                "ofset_m",
                {"did you mean 'offset_m'"}});
  expect_error({"key given twice",
                replace(b, "  period_s: 0.05\n", "  period_s: 0.05\n  period_s: 0.06\n"),
                "task.period_s",
                "period_s: 0.06",
                {"given twice"}});
}

TEST(ScenarioErrors, WrongTypesAndNonFiniteNumbers) {
  const std::string b = base_scenario();
  expect_error({"word for a number",
                replace(b, "period_s: 0.05", "period_s: fast"),
                "task.period_s",
                "period_s: fast",
                {"expected a number", "got 'fast'"}});
  expect_error({"NaN", replace(b, "period_s: 0.05", "period_s: .nan"), "task.period_s", "period_s", {"finite"}});
  expect_error({"inf in a vector",
                replace(b, "offset_m: [0.05, 0, 0]", "offset_m: [0.05, .inf, 0]"),
                "task.constraints.elbow_plane.offset_m[2]",
                "offset_m",
                {"finite"}});
  expect_error({"overflow", replace(b, "alpha: 0.9", "alpha: 1e999"), "methods.sqp.alpha", "alpha", {"finite"}});
  expect_error({"mapping for a number",
                replace(b, "duration_s: 40", "duration_s: {s: 40}"),
                "task.duration_s",
                "duration_s",
                {"got a mapping"}});
  expect_error({"bool",
                replace(b, "position_only: true", "position_only: maybe"),
                "task.position_only",
                "position_only",
                {"true or false", "'maybe'"}});
  expect_error({"integer",
                replace(b, "methods:\n", "plant:\n  type: kinematic\n  substeps: 2.5\nmethods:\n"),
                "plant.substeps",
                "substeps",
                {"integer"}});
  expect_error({"enum",
                replace(b, kKc, kKc + "    wb_push: sideways\n"),
                "methods.kc.wb_push",
                "wb_push",
                {"joint_space | task_null_space", "got 'sideways'"}});
  expect_error({"trajectory type",
                replace(b, "type: thesis_4_9", "type: thesis_4_10"),
                "task.trajectory.type",
                "thesis_4_10",
                {"thesis_4_9 | thesis_4_15 | sinusoids | waypoints", "did you mean 'thesis_4_15'"}});
  expect_error({"method type",
                replace(b, "    type: sqp\n", "    type: lqr\n"),
                "methods.sqp.type",
                "type: lqr",
                {"kc | qp | sqp"}});
}

TEST(ScenarioErrors, MissingKeysAndWrongLengths) {
  const std::string b = base_scenario();
  expect_error(
      {"missing duration", replace(b, "  duration_s: 40\n", ""), "task", "task:", {"missing key 'duration_s'"}});
  expect_error(
      {"missing method type", replace(b, "    type: kc\n", ""), "methods.kc", "- name: kc", {"missing key 'type'"}});
  expect_error({"short start",
                replace(b, kStartQ, "q_rad: [pi/6, -pi/6, pi/3, pi/4, -pi/3, pi/4]"),
                "start.q_rad",
                "q_rad",
                {"expected 7 values, got 6"}});
  expect_error({"both units",
                replace(b, kStartQ + "\n", kStartQ + "\n  q_deg: [30, -30, 60, 45, -60, 45, 0]\n"),
                "start.q_deg",
                "q_deg",
                {"q_rad or q_deg", "got both"}});
  expect_error({"vd length",
                replace(b, kRows, kRows + "      vd: {offset: [0, 0]}\n"),
                "task.constraints.elbow_plane.vd.offset",
                "vd:",
                {"expected 1 values, got 2"}});
  expect_error({"sinusoid term",
                replace(b, "    type: thesis_4_9\n", "    type: sinusoids\n    x: [{amplitude_mm: 15}]\n"),
                "task.trajectory.x[1]",
                "x: [",
                {"missing key 'omega_radps'"}});
  expect_error({"no waypoints",
                replace(b, "type: thesis_4_9", "type: waypoints"),
                "task.trajectory",
                "trajectory:",
                {"points_m, points_mm or file"}});
}

TEST(ScenarioErrors, OutOfRangeValues) {
  const std::string b = base_scenario();
  expect_error({"T = 0", replace(b, "period_s: 0.05", "period_s: 0"), "task.period_s", "period_s", {"T > 0"}});
  expect_error({"negative duration",
                replace(b, "duration_s: 40", "duration_s: -1"),
                "task.duration_s",
                "duration_s",
                {"duration > 0"}});
  expect_error(
      {"alpha > 1", replace(b, "alpha: 0.9", "alpha: 1.5"), "methods.sqp.alpha", "alpha: 1.5", {"alpha in [0, 1]"}});
  expect_error({"too few gains",
                replace(b, kKc, kKc + "    kp_per_s: [1, 2]\n"),
                "methods.kc.kp_per_s",
                "kp_per_s",
                {"expected 3 gains"}});
  // A default that the block's task makes invalid: 3 default gains for a 6-row (pose) task.
  expect_error({"failing default",
                replace(b, "position_only: true", "position_only: false"),
                "methods.kc.kp_per_s",
                "- name: kc",
                {"expected 6 gains", "the default value"}});
  expect_error({"negative bandwidth",
                replace(b, "methods:\n", "plant:\n  bandwidth_hz: -10\nmethods:\n"),
                "plant.bandwidth_hz",
                "bandwidth_hz",
                {"bandwidth > 0"}});
  expect_error({"method period",
                replace(b, "    alpha: 0.9\n", "    alpha: 0.9\n    period_s: -0.01\n"),
                "methods.sqp.period_s",
                "period_s: -0.01",
                {"T > 0"}});
}

TEST(ScenarioErrors, LimitsAndStart) {
  const std::string b = base_scenario();
  expect_error(
      {"lower > upper",
       replace(b, kTip, kTip + "  limits:\n    position_lower_rad: [-2.46, -2.15, 3.1, -0.05, -3.06, -1.57, -3.06]\n"),
       "model.limits.position_lower_rad[3]",
       "position_lower_rad",
       {"lower <= upper for joint 3 'right_e0'", "3.03"}});
  expect_error({"zero velocity limit",
                replace(b, kTip, kTip + "  limits:\n    velocity_max_radps: [2, 0, 2, 2, 4, 4, 4]\n"),
                "model.limits.velocity_max_radps[2]",
                "velocity_max_radps",
                {"velocity limit > 0"}});
  // Table 4.1: theta_1 <= 0.89 rad, so 1.0 is 0.11 rad (6.3 deg) beyond.
  expect_error({"start above a limit",
                replace(b, kStartQ, "q_rad: [1.0, -pi/6, pi/3, pi/4, -pi/3, pi/4, 0]"),
                "start.q_rad[1]",
                "q_rad",
                {"joint 1 'right_s0'", "is 0.11 rad (6.303 deg) above its upper limit 0.89 rad"}});
  expect_error({"start below a limit",
                replace(b, kStartQ, "q_deg: [30, -30, 60, -10, -60, 45, 0]"),
                "start.q_deg[4]",
                "q_deg",
                {"joint 4 'right_e1'", "below its lower limit -0.05 rad"}});
}

TEST(ScenarioErrors, Constraints) {
  const std::string b = base_scenario();
  expect_error({"not a unit row",
                replace(b, kRows, "      rows: [[2, 0, 0, 0, 0, 0]]\n"),
                "task.constraints.elbow_plane.rows[1]",
                "rows:",
                {"unit row"}});
  expect_error({"rotation row in a position task",
                replace(b, kRows, "      rows: [[0, 0, 0, 1, 0, 0]]\n"),
                "task.constraints.elbow_plane.rows[1]",
                "rows:",
                {"rotation row"}});
  expect_error({"dependent rows",
                replace(b, kRows, "      rows: [[1, 0, 0, 0, 0, 0], [1, 0, 0, 0, 0, 0]]\n"),
                "task.constraints.elbow_plane.rows",
                "rows:",
                {"linearly dependent"}});
  expect_error({"m >= b",
                replace(b, "link: right_lower_elbow", "frame: 1"),
                "task.constraints.elbow_plane.frame",
                "frame: 1",
                {"expected m < b"}});
  expect_error({"link off the chain",
                replace(b, "link: right_lower_elbow", "link: left_lower_elbow"),
                "task.constraints.elbow_plane.link",
                "left_lower_elbow",
                {"link 'left_lower_elbow' is not on the chain"}});
  expect_error({"link and frame",
                replace(b, kRows, kRows + "      frame: 4\n"),
                "task.constraints.elbow_plane.frame",
                "frame: 4",
                {"either link or frame"}});
  expect_error({"duplicate names",
                replace(b, kRows, kRows + "    - {name: elbow_plane, frame: 4, rows: [[0, 1, 0, 0, 0, 0]]}\n"),
                "task.constraints.elbow_plane.name",
                "{name: elbow_plane",
                {"unique constraint names", "first at line " + std::to_string(line_of(b, "- name: elbow_plane"))}});
}

TEST(ScenarioErrors, Methods) {
  const std::string b = base_scenario();
  expect_error({"duplicate names",
                replace(b, kSqpBlock, "  - {name: kc, type: sqp, alpha: 0.9}\n"),
                "methods.kc.name",
                "{name: kc",
                {"unique method names", "first at line " + std::to_string(line_of(b, "- name: kc"))}});
  // Without names the labels default to the types, which then collide.
  expect_error({"duplicate default names",
                replace(b, kSqpBlock, "  - {type: sqp}\n  - {type: sqp, alpha: 0.2}\n"),
                "methods[3]",
                "alpha: 0.2}",
                {"unique method names", "give each block a name"}});
  // The own SQP has one Hessian model (damped BFGS, docs/methods.md) and no key to choose it: `hessian` is unknown.
  expect_error({"sqp hessian",
                replace(b, kSqpBlock, kSqpBlock + "    hessian: bfgs\n"),
                "methods.sqp.hessian",
                "hessian: bfgs",
                {"unknown key 'hessian'"}});
}

TEST(ScenarioErrors, Waypoints) {
  const std::string b = base_scenario();
  const std::string points =
      "    type: waypoints\n    points_m:\n      - [0, 0, 0, 0]\n      - [2, 0, 0, 0.01]\n      - [1, 0, 0, 0]\n";
  expect_error({"times not increasing",
                replace(b, "    type: thesis_4_9\n", points),
                "task.trajectory.points_m[3]",
                "[1, 0, 0, 0]",
                {"increase strictly", "t = 1 s after 2 s"}});
  expect_error({"short point",
                replace(b, "    type: thesis_4_9\n", "    type: waypoints\n    points_mm: [[0, 0, 0]]\n"),
                "task.trajectory.points_mm[1]",
                "points_mm",
                {"expected 4 values, got 3"}});
  expect_error(
      {"points and file",
       replace(b, "    type: thesis_4_9\n", "    type: waypoints\n    points_m: [[0, 0, 0, 0]]\n    file: a.csv\n"),
       "task.trajectory.file",
       "file: a.csv",
       {"either"}});
  expect_error({"missing CSV",
                replace(b, "    type: thesis_4_9\n", "    type: waypoints\n    file: none.csv\n"),
                "task.trajectory.file",
                "file: none.csv",
                {"cannot read the waypoint file", "none.csv"}});
}

TEST(ScenarioErrors, MissingOrBadUrdf) {
  const std::string b = base_scenario();
  expect_error({"absolute path",
                replace(b, "urdf: " + test::thesis_urdf(), "urdf: /nonexistent/robot.urdf"),
                "model.urdf",
                "urdf:",
                {"no URDF file at '/nonexistent/robot.urdf'"}});
  expect_error({"tip link",
                replace(b, "tip_link: thesis_end_effector", "tip_link: no_such_link"),
                "model.tip_link",
                "tip_link",
                {"no link named 'no_such_link'", test::thesis_urdf()}});
  expect_error({"base link",
                replace(b, "base_link: base", "base_link: nowhere"),
                "model.base_link",
                "base_link",
                {"no link named 'nowhere'"}});
}

TEST(ScenarioErrors, RelativeUrdfIsResolvedAgainstTheScenarioFolder) {
  test::TempFolder dir;
  const std::string text = replace(base_scenario(), "urdf: " + test::thesis_urdf(), "urdf: robots/arm.urdf");
  const std::string path = dir.write("s.yaml", text);
  try {
    io::load_scenario(path);
    ADD_FAILURE() << "loaded without error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, path);
    EXPECT_EQ(e.where().line, line_of(text, "urdf:"));
    EXPECT_NE(e.message().find(dir.path("robots/arm.urdf")), std::string::npos) << e.what();
  }
}

TEST(ScenarioErrors, UrdfErrorsNameTheUrdf) {
  test::TempFolder dir;
  const std::string urdf = dir.write("broken.urdf", "<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n");
  const std::string path =
      dir.write("s.yaml", replace(base_scenario(), "urdf: " + test::thesis_urdf(), "urdf: broken.urdf"));
  try {
    io::load_scenario(path);
    ADD_FAILURE() << "loaded without error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, urdf) << e.what();
    EXPECT_GT(e.where().line, 0) << e.what();
  }
}

// A two-joint chain with a prismatic joint and a continuous joint without velocity limit.
const char* kSmallUrdf = R"(<robot name="small">
  <link name="base"/>
  <link name="slider"/>
  <link name="wheel"/>
  <joint name="slide" type="prismatic">
    <parent link="base"/>
    <child link="slider"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="0.2" velocity="0.5" effort="1"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="slider"/>
    <child link="wheel"/>
    <origin xyz="0.3 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
)";

std::string small_scenario(const std::string& start, const std::string& extra_model = "",
                           const std::string& constraints = "") {
  return "model:\n  urdf: small.urdf\n" + extra_model + "start:\n  " + start +
         "\ntask:\n  period_s: 0.01\n  duration_s: 1\n  trajectory: {type: thesis_4_9}\n" + constraints;
}

void expect_small_error(const std::string& text, const std::string& key, const std::string& needle,
                        const std::string& part) {
  test::expect_load_error(text, key, needle, part, {{"small.urdf", kSmallUrdf}});
}

TEST(ScenarioErrors, DegreesAreRefusedForPrismaticJoints) {
  expect_small_error(small_scenario("q_deg: [0, 10]"), "start.q_deg", "q_deg", "joint 1 'slide' is prismatic");
}

TEST(ScenarioErrors, ProblemValidationIsPlacedInTheFile) {
  // The URDF gives the continuous joint no velocity limit: the problem refuses it at model.urdf.
  expect_small_error(small_scenario("q_rad: [0, 0]"), "model.urdf", "urdf:", "velocity_max_radps");
  // Two one-row constraints on a two-joint chain leave no freedom.
  const std::string limits = "  limits:\n    velocity_max_radps: [0.5, 3]\n";
  const std::string two =
      "  constraints:\n    - {name: a, frame: 2, rows: [[0, 1, 0, 0, 0, 0]]}\n"
      "    - {name: b, frame: 2, rows: [[0, 0, 1, 0, 0, 0]]}\n";
  expect_small_error(small_scenario("q_rad: [0, 0]", limits, two), "task.constraints",
                     "constraints:", "fewer constraint rows");
}

TEST(ScenarioErrors, FileLevelProblems) {
  test::TempFolder dir;
  const std::string missing = dir.path("missing.yaml");
  try {
    io::load_scenario(missing);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, missing);
    EXPECT_EQ(e.where().line, 0);
    EXPECT_NE(e.message().find("no such file"), std::string::npos) << e.what();
  }
  const std::string empty = dir.write("empty.yaml", "# nothing here\n");
  try {
    io::load_scenario(empty);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, empty);
    EXPECT_NE(e.message().find("empty document"), std::string::npos) << e.what();
  }
  // A syntax error: yaml-cpp marks the flow sequence left open; its line is the one after the opening bracket.
  const std::string text = replace(base_scenario(), "period_s: 0.05", "period_s: [0.05");
  const std::string path = dir.write("syntax.yaml", text);
  try {
    io::load_scenario(path);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, path);
    EXPECT_GE(e.where().line, line_of(text, "period_s: [0.05"));
    EXPECT_LE(e.where().line, line_of(text, "period_s: [0.05") + 1);
    EXPECT_NE(e.message().find("YAML syntax error"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace holotrack
