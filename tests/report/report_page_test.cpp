// The files behind the 3D view (docs/outputs.md, "frames.json" and "holotrack view"): frames.json beside each log
// holds the logged tip, constraint row directions the constrained point really moves across, and the tip's
// velocity ellipsoid whose volume is `kin`'s w; `holotrack view` writes the pose `kin` computes, the scenario's
// obstacles as written in its file, and the desired path starting at the start tip.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "support/cli_process.hpp"
#include "support/csv_table.hpp"
#include "support/thesis_scenario.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
namespace test = holotrack::test;

class ReportPage : public ::testing::Test {
 protected:
  void SetUp() override { temp_.emplace("holotrack_report_page_test"); }
  fs::path root() const { return temp_->root(); }
  std::optional<test::TempDirectory> temp_;
};

Eigen::Vector3d vec(const json& a, std::size_t i = 0) {
  return {a[i].get<double>(), a[i + 1].get<double>(), a[i + 2].get<double>()};
}

// frames.json rounds to 10 um (and unit vectors to 1e-5): half of it per coordinate, plus the CSV's %.17g.
constexpr double kRounding = 6e-6;

TEST_F(ReportPage, RunWritesThePageAndFramesWithoutFigures) {
  temp_->write("short.yaml", test::short_imperfect_scenario("page_short"));
  const test::ProcessResult r = test::run_cli(root(), "run short.yaml --out out");
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path dir = root() / "out";
  EXPECT_FALSE(fs::exists(dir / "figures"));
  const std::string page = test::read_file(dir / "report.html");
  ASSERT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  for (const char* pattern : {"<script src", "<link", "<img", "url(http", "src=\"http", "sourceMappingURL"})
    EXPECT_EQ(page.find(pattern), std::string::npos) << pattern;
  const std::size_t data = page.find("id=\"holotrack-data\"");
  ASSERT_NE(data, std::string::npos);
  EXPECT_EQ(page.find("id=\"holotrack-data\"", data + 1), std::string::npos);  // embedded once
  EXPECT_LT(page.find("id=\"headline\""), page.find("id=\"summary-json\""));   // the table first

  const json summary = json::parse(test::read_file(dir / "summary.json"));
  for (const auto& m : summary["methods"]) {
    const fs::path log = dir / m["log"].get<std::string>();
    const json frames = json::parse(test::read_file(log.parent_path() / "frames.json"));
    EXPECT_EQ(frames["label"], m["label"]);
    EXPECT_EQ(frames["frames"], summary["robot"]["dof"].get<int>() + 1);
    const int rows = m["rows"];
    ASSERT_EQ(frames["row"].back(), rows - 1);
    ASSERT_EQ(frames["joints_m"].size(), frames["row"].size());
    ASSERT_EQ(frames["tip_m"].size(), frames["row"].size());
    ASSERT_EQ(frames["joints_m"][0].size(), 3u * frames["frames"].get<std::size_t>());
    ASSERT_EQ(frames["constraints"].size(), 1u);
    // Every sampled tip is log.csv's p_e - d of that row, to the rounding.
    const test::Csv csv = test::read_csv(log);
    const char* axes[] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      const std::vector<double> pe = csv.column(std::string("pe_") + axes[a]);
      const std::vector<double> d = csv.column(std::string("d_") + axes[a]);
      for (std::size_t s = 0; s < frames["row"].size(); ++s) {
        const std::size_t k = frames["row"][s];
        ASSERT_NEAR(frames["tip_m"][s][a].get<double>(), pe[k] - d[k], kRounding) << a << " row " << k;
      }
    }
  }
}

// With link-length and zero-offset errors the chain drawn is the plant's arm, not the model: the tool after the last
// joint is the model's on both (sim/arm_errors.hpp), so the drawn tip (log.csv's p_e - d, the arm's) keeps the
// distance to F_n it has without errors. Tolerance: two points rounded to 10 um per coordinate move the distance
// by at most 2 x 8.7e-6 m; drawn with the model's chain, at 2 mm and 0.5 deg the distance is off by up to 3-10 mm.
TEST_F(ReportPage, FramesDrawTheArmWithItsLinkErrors) {
  temp_->write("short.yaml", test::short_imperfect_scenario("page_arm"));
  const auto tool_distances = [&](const std::string& out, const std::string& settings) {
    const test::ProcessResult r =
        test::run_cli(root(), "run short.yaml --method kc --no-report --out " + out + settings);
    EXPECT_EQ(r.code, 0) << r.err;
    const json frames = json::parse(test::read_file(root() / out / "kc" / "frames.json"));
    const std::size_t last = 3 * (frames["frames"].get<std::size_t>() - 1);
    std::vector<double> out_m;
    for (std::size_t s = 0; s < frames["row"].size(); ++s)
      out_m.push_back((vec(frames["joints_m"][s], last) - vec(frames["tip_m"][s])).norm());
    return out_m;
  };
  const std::vector<double> exact = tool_distances("exact", "");
  const std::vector<double> errors =
      tool_distances("errors", " --set plant.link_error_mm=2 --set plant.joint_offset_deg=0.5");
  ASSERT_FALSE(exact.empty());
  ASSERT_EQ(errors.size(), exact.size());
  for (std::size_t s = 0; s < exact.size(); ++s) {
    ASSERT_NEAR(exact[s], exact[0], 2e-5) << "sample " << s;  // a rigid tool
    ASSERT_NEAR(errors[s], exact[0], 2e-5) << "sample " << s;
  }
}

// The elbow plane of thesis 4.3: one displacement row. The point's motion between samples is across the row's
// direction (drawn as the plane's normal): for the ideal plant and KC, which meets D V_c = 0 to 1e-15 (its
// max|vc-vd|), what is left is the curvature of the motion over a sample, below 2 % of the step here, and the
// rounding of the two points (5 um per coordinate: at most 1.7e-5 m on the step). A direction in the wrong frame
// (the base's x) gives a median of 28 %.
TEST_F(ReportPage, ConstraintDirectionsAreWhatThePointMovesAcross) {
  const test::ProcessResult r =
      test::run_cli(root(), "run '" HOLOTRACK_SOURCE_DIR
                            "/examples/thesis/scleronomic_simulation.yaml' --method kc_kb5_kr10 "
                            "--set plant.type=ideal --set task.duration_s=10 --out out --no-report");
  ASSERT_EQ(r.code, 0) << r.err;
  const json frames = json::parse(test::read_file(root() / "out" / "kc_kb5_kr10" / "frames.json"));
  const json& c = frames["constraints"][0];
  EXPECT_EQ(c["rows"], json::array({"displacement"}));
  int checked = 0;
  for (std::size_t s = 0; s + 1 < c["point_m"].size(); ++s) {
    const Eigen::Vector3d step = vec(c["point_m"][s + 1]) - vec(c["point_m"][s]);
    const Eigen::Vector3d n = (vec(c["direction"][s]) + vec(c["direction"][s + 1])).normalized();
    EXPECT_NEAR(vec(c["direction"][s]).norm(), 1.0, 1e-4);
    if (step.norm() < 2e-4) continue;  // 20 rounding steps: too short to tell a direction
    EXPECT_LT(std::abs(step.dot(n)), 0.02 * step.norm() + 2e-5) << "sample " << s;
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

// `kin --json` at a pose: its tip, constraint point and w (GramVolume), a second path to the same numbers.
json kin_at(const fs::path& cwd, const std::string& scenario, const std::string& q) {
  const test::ProcessResult k = test::run_cli(cwd, "kin '" + scenario + "' --json" + (q.empty() ? "" : " --q=" + q));
  EXPECT_EQ(k.code, 0) << k.err;
  return json::parse(k.out);
}

TEST_F(ReportPage, EllipsoidVolumeIsTheTipManipulability) {
  const std::string scenario = HOLOTRACK_SOURCE_DIR "/examples/thesis/scleronomic_experiment.yaml";
  const test::ProcessResult r = test::run_cli(root(), "view '" + scenario +
                                                          "' --q=0.3,-0.7,0.5,1.1,-0.4,0.9,0.2 "
                                                          "--out v");
  ASSERT_EQ(r.code, 0) << r.err;
  const json view = json::parse(test::read_file(root() / "v" / "view_frames.json"));
  const json kin = kin_at(root(), scenario, "0.3,-0.7,0.5,1.1,-0.4,0.9,0.2");
  Eigen::Matrix3d axes;
  for (int i = 0; i < 3; ++i) axes.col(i) = vec(view["tip_ellipsoid_m"][0], 3 * i);
  // Orthogonal semi-axes sqrt(lambda_i) v_i: |det| = prod sqrt(lambda_i) = sqrt(det J_v J_v') = w (eq 2.49);
  // each axis is off by its 1e-5 rounding, about 1e-5 relative on axes of order 1 m.
  EXPECT_NEAR(std::abs(axes.determinant()), kin["w"].get<double>(), 1e-4 * kin["w"].get<double>());
  EXPECT_NEAR(axes.col(0).dot(axes.col(1)), 0.0, 1e-4);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(view["tip_m"][0][a].get<double>(), kin["tip_position_m"][a].get<double>(), kRounding);
    EXPECT_NEAR(view["constraints"][0]["point_m"][0][a].get<double>(), kin["constraint_point_m"][a].get<double>(),
                kRounding);
  }
  EXPECT_TRUE(fs::exists(root() / "v" / "view.html"));
}

TEST_F(ReportPage, ViewWritesTheStartPoseObstaclesAndDesiredPath) {
  const std::string scenario = HOLOTRACK_SOURCE_DIR "/examples/obstacle.yaml";
  const test::ProcessResult r = test::run_cli(root(), "view '" + scenario + "' --out v");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("view.html"), std::string::npos) << r.out;
  const json view = json::parse(test::read_file(root() / "v" / "view_frames.json"));
  const json kin = kin_at(root(), scenario, "");
  // The start tip, and eq 4.9 is zero at t = 0: the desired path starts there. 20 s at T = 0.05 s: 401 points.
  const json& desired = view["desired"];
  ASSERT_EQ(desired["pd_m"].size(), 401u);
  EXPECT_DOUBLE_EQ(desired["t_s"].back().get<double>(), 20.0);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(view["tip_m"][0][a].get<double>(), kin["tip_position_m"][a].get<double>(), kRounding);
    EXPECT_NEAR(desired["pd_m"][0][a].get<double>(), kin["tip_position_m"][a].get<double>(), kRounding);
  }
  // The obstacles as examples/obstacle.yaml writes them, in m: the ball, and the table through z = 288.28 mm.
  const json& obstacles = view["obstacles"];
  ASSERT_EQ(obstacles.size(), 2u);
  EXPECT_EQ(obstacles[0]["shape"], "sphere");
  EXPECT_NEAR(vec(obstacles[0]["center_m"]).x(), 1.07225, 1e-9);
  EXPECT_NEAR(vec(obstacles[0]["center_m"]).y(), -0.04623, 1e-9);
  EXPECT_NEAR(obstacles[0]["radius_m"].get<double>(), 0.030, 1e-12);
  EXPECT_EQ(obstacles[1]["shape"], "plane");
  EXPECT_NEAR(obstacles[1]["offset_m"].get<double>(), 0.28828, 1e-9);
  // The bodies: the tool, a sphere at the tip (from == to), and the wrist capsule ending at the tip.
  const json& bodies = view["bodies"];
  ASSERT_EQ(bodies.size(), 2u);
  EXPECT_EQ(bodies[0]["name"], "tool");
  EXPECT_NEAR(bodies[1]["radius_m"].get<double>(), 0.020, 1e-12);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(bodies[0]["from_m"][0][a].get<double>(), kin["tip_position_m"][a].get<double>(), kRounding);
    EXPECT_NEAR(bodies[1]["to_m"][0][a].get<double>(), kin["tip_position_m"][a].get<double>(), kRounding);
  }
}

TEST_F(ReportPage, ViewOfTheRemoteCentreHasTheTrocarOnTheShaft) {
  const std::string scenario = HOLOTRACK_SOURCE_DIR "/examples/rcm_trocar.yaml";
  const test::ProcessResult r = test::run_cli(root(), "view '" + scenario + "' --out v");
  ASSERT_EQ(r.code, 0) << r.err;
  const json rcm = json::parse(test::read_file(root() / "v" / "view_frames.json"))["remote_centre"];
  ASSERT_TRUE(rcm.is_object());
  // At the start pose the trocar lies on the shaft (docs/constrained.md): its distance to the segment's line.
  const Eigen::Vector3d a = vec(rcm["shaft_start_m"][0]), b = vec(rcm["shaft_end_m"][0]), c = vec(rcm["trocar_m"]);
  const Eigen::Vector3d axis = (b - a).normalized();
  EXPECT_LT(((c - a) - (c - a).dot(axis) * axis).norm(), 3 * kRounding);
  EXPECT_GT((b - a).norm(), 1e-3);
}

TEST_F(ReportPage, ViewRefusesAWrongPose) {
  const test::ProcessResult r = test::run_cli(
      root(), "view '" HOLOTRACK_SOURCE_DIR "/examples/thesis/scleronomic_experiment.yaml' --q=0.1,0.2 --out v");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("--q"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("expected 7 joint values"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(root() / "v" / "view.html"));
}

}  // namespace
