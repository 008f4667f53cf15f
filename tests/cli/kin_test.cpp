// `holotrack kin` as a user runs it: a subprocess of the built CLI, its JSON checked against the thesis' table,
// finite differences of its own positions, and an independent determinant; its errors as one line and code 2.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace holotrack {
namespace {

struct Result {
  int exit_code = -1;
  std::string out, err;
};

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("holotrack_kin_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs the CLI with the given arguments (each single-quoted for the shell).
Result run(const std::vector<std::string>& args) {
  std::string command = std::string("'") + HOLOTRACK_CLI_PATH + "'";
  for (const auto& a : args) command += " '" + a + "'";
  const std::string err_path = temp_path("stderr.txt");
  command += " 2>'" + err_path + "'";
  Result r;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = read(err_path);
  std::filesystem::remove(err_path);
  return r;
}

const std::string kExperiment = std::string(HOLOTRACK_SOURCE_DIR) + "/examples/thesis/scleronomic_experiment.yaml";

nlohmann::json kin_json(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args{"kin", kExperiment, "--json"};
  args.insert(args.end(), extra.begin(), extra.end());
  const Result r = run(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

std::string q_option(const Eigen::VectorXd& q) {
  std::string out = "--q=";
  char buffer[40];
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    std::snprintf(buffer, sizeof buffer, "%.17g", q[i]);  // round-trips the double
    if (i) out += ',';
    out += buffer;
  }
  return out;
}

Eigen::VectorXd vec(const nlohmann::json& a) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) v[static_cast<Eigen::Index>(i)] = a[i].get<double>();
  return v;
}

Eigen::MatrixXd jacobian(const nlohmann::json& r) {
  Eigen::MatrixXd J(6, static_cast<Eigen::Index>(r["jacobian"][0].size()));
  for (int row = 0; row < 6; ++row) J.row(row) = vec(r["jacobian"][static_cast<std::size_t>(row)]).transpose();
  return J;
}

// R = Rz(yaw) Ry(pitch) Rx(roll), thesis eq 2.8, written out here rather than taken from the library.
Eigen::Matrix3d rotation(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST(KinCommand, TipPositionIsTable43) {
  const auto r = kin_json();
  const Eigen::VectorXd p_mm = 1e3 * vec(r["tip_position_m"]);
  // Table 4.3 prints whole millimetres of the thesis' tool length; 5 mm is Baxter's published accuracy (4.2).
  EXPECT_NEAR(p_mm[0], 1071.0, 5.0);
  EXPECT_NEAR(p_mm[1], -109.0, 5.0);
  EXPECT_NEAR(p_mm[2], 326.0, 5.0);
  EXPECT_EQ(r["joint_names"].size(), 7u);
  EXPECT_EQ(r["joint_names"][0], "right_s0");
  EXPECT_EQ(r["constraint"], "elbow_plane");
  EXPECT_GT(r["w_b"].get<double>(), 0.0);
  EXPECT_GT(r["w_r"].get<double>(), 0.0);
  EXPECT_EQ(r["jacobian"].size(), 6u);
}

TEST(KinCommand, JacobianEqualsCentralDifferencesOfItsOwnPoses) {
  const auto r0 = kin_json();
  const Eigen::VectorXd q0 = vec(r0["q_rad"]);
  const Eigen::MatrixXd J = jacobian(r0);
  const Eigen::Matrix3d R0 = rotation(vec(r0["tip_rpy_rad"]));
  const double h = 1e-6;
  double worst_v = 0.0, worst_w = 0.0;
  for (Eigen::Index j = 0; j < q0.size(); ++j) {
    Eigen::VectorXd plus = q0, minus = q0;
    plus[j] += h;
    minus[j] -= h;
    const auto rp = kin_json({q_option(plus)});
    const auto rm = kin_json({q_option(minus)});
    const Eigen::Vector3d dp = (vec(rp["tip_position_m"]) - vec(rm["tip_position_m"])) / (2 * h);
    worst_v = std::max(worst_v, (dp - J.block<3, 1>(0, j)).lpNorm<Eigen::Infinity>());
    // omega^ = R' R^T: the angular rows from the printed orientations.
    const Eigen::Matrix3d dR = (rotation(vec(rp["tip_rpy_rad"])) - rotation(vec(rm["tip_rpy_rad"]))) / (2 * h);
    const Eigen::Matrix3d W = dR * R0.transpose();
    const Eigen::Vector3d omega(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
    worst_w = std::max(worst_w, (0.5 * omega - J.block<3, 1>(3, j)).lpNorm<Eigen::Infinity>());
  }
  // The JSON carries 17 significant digits, so the difference sees the FK's own rounding, a few eps * 1.1 m
  // ~ 1e-15 m, divided by 2h: ~1e-9. The truncation h^2 |p'''| / 6 (|p'''| < 2 m) is ~3e-13.
  EXPECT_LT(worst_v, 1e-8);
  EXPECT_LT(worst_w, 1e-8);
}

TEST(KinCommand, WIsTheDeterminantOfThePositionRows) {
  const auto r = kin_json();
  const Eigen::MatrixXd Jv = jacobian(r).topRows(3);
  // Eq 2.49 evaluated directly (LU determinant of the 3 x 3 Gram matrix), not through the library's QR.
  const double w = std::sqrt((Jv * Jv.transpose()).determinant());
  EXPECT_NEAR(r["w"].get<double>(), w, 1e-12 * w);  // cond(J J^T) ~ 1e2: both agree to ~1e-14 relative
}

TEST(KinCommand, ToolOffsetOverrideMovesTheTipAlongItsZ) {
  const auto r0 = kin_json();
  const auto r1 = kin_json({"--set", "model.tool_offset_m=[0, 0, 0.1]"});
  // The tip link's frame is the tip's frame: 0.1 m along its z axis, the third column of R.
  const Eigen::Vector3d moved = vec(r1["tip_position_m"]) - vec(r0["tip_position_m"]);
  EXPECT_LT((moved - 0.1 * rotation(vec(r0["tip_rpy_rad"])).col(2)).norm(), 1e-12);
  // Options before the positional take one value each and leave the scenario path alone.
  const Result before =
      run({"kin", "--set", "model.tool_offset_m=[0, 0, 0.1]", q_option(vec(r0["q_rad"])), kExperiment, "--json"});
  ASSERT_EQ(before.exit_code, 0) << before.err;
  EXPECT_EQ(nlohmann::json::parse(before.out)["tip_position_m"], r1["tip_position_m"]);
}

TEST(KinCommand, TableAgreesWithJson) {
  const auto r = kin_json();
  const Result table = run({"kin", kExperiment});
  EXPECT_EQ(table.exit_code, 0) << table.err;
  char x[32];
  std::snprintf(x, sizeof x, "%.2f", 1e3 * r["tip_position_m"][0].get<double>());
  EXPECT_NE(table.out.find("tip position"), std::string::npos);
  EXPECT_NE(table.out.find(x), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("right_w2"), std::string::npos);
}

int line_count(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

TEST(KinCommand, BadScenarioIsOneLineAndExitCode2) {
  std::string text = read(kExperiment);
  const std::string from = "    k_b: 5 ";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "    k_bb: 5");
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n';
  const std::string path = temp_path("bad.yaml");
  std::ofstream(path) << text;  // the URDF path is relative to the scenario: resolve it as the error shows
  const Result r = run({"kin", path, "--json"});
  std::filesystem::remove(path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  // The URDF is checked before the methods, and it is not next to the copy: the first error is model.urdf.
  const std::string urdf_line = std::to_string(
      1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(text.find("  urdf:")), '\n')));
  EXPECT_EQ(r.err.rfind("holotrack: " + path + ":" + urdf_line + ": model.urdf: no URDF file at ", 0), 0u) << r.err;

  // With the URDF path made absolute the scenario's own mistake is reported, at its line and key.
  const std::string urdf = std::string(HOLOTRACK_SOURCE_DIR) + "/models/baxter/baxter_right_arm_thesis.urdf";
  const auto u = text.find("../../models/baxter/baxter_right_arm_thesis.urdf");
  ASSERT_NE(u, std::string::npos);
  text.replace(u, std::string("../../models/baxter/baxter_right_arm_thesis.urdf").size(), urdf);
  std::ofstream(path) << text;
  const Result k = run({"kin", path});
  std::filesystem::remove(path);
  EXPECT_EQ(k.exit_code, 2);
  EXPECT_EQ(line_count(k.err), 1) << k.err;
  EXPECT_EQ(
      k.err.rfind("holotrack: " + path + ":" + std::to_string(line) + ": methods.kc_kb5_kr10.k_bb: unknown key 'k_bb'",
                  0),
      0u)
      << k.err;
}

TEST(KinCommand, UsageErrorsExitWith2) {
  const Result missing = run({"kin", "/nonexistent/scenario.yaml"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err, "holotrack: /nonexistent/scenario.yaml: no such file\n");

  const Result short_q = run({"kin", kExperiment, "--q=0,0"});
  EXPECT_EQ(short_q.exit_code, 2);
  EXPECT_EQ(short_q.err, "holotrack: --q: expected 7 joint values q1,...,qn, got 2\n");

  const Result bad_q = run({"kin", kExperiment, "--q=0,0,0,x,0,0,0"});
  EXPECT_EQ(bad_q.exit_code, 2);
  EXPECT_NE(bad_q.err.find("joint 4, got 'x'"), std::string::npos) << bad_q.err;

  for (const auto& args :
       std::vector<std::vector<std::string>>{{"kin"}, {"frobnicate"}, {"kin", kExperiment, "--nope"}, {}}) {
    const Result r = run(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(line_count(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("holotrack: ", 0), 0u) << r.err;
  }
}

TEST(KinCommand, VersionAndHelpExitWith0) {
  const Result version = run({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("holotrack ", 0), 0u) << version.out;
  const Result help = run({"kin", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--json"), std::string::npos);
}

}  // namespace
}  // namespace holotrack
