// The pages in headless Chromium with the network off (tests/report/report_interactive.py, one browser for all):
// the report of every thesis scenario (examples/thesis/*.yaml, shortened) and `holotrack view`'s page. No console
// errors and nothing fetched; the headline table equal to summary.json with the best of each row marked; a
// method's toggle removing its lines; the 3D view moving with the slider and drawing the tip where the logged tip
// projects; the cursor shared by the slider and the plots; on the page of a sweep with its logs kept, a click on a
// point drawing that run's curves (equal to its log.csv) and a point whose log is gone saying so. Chromium missing is
// a failure, not a skip.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <utility>

#include "support/cli_process.hpp"
#include "support/csv_table.hpp"
#include "support/report_tools.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
namespace test = holotrack::test;

const char* const kThesisScenarios[] = {"preliminary", "rheonomic", "scleronomic_experiment", "scleronomic_simulation"};

// The tip of the last logged row as log.csv has it without the plant's offset: p_e - d = FK(true theta).
Eigen::Vector3d logged_tip(const fs::path& log) {
  const test::Csv csv = test::read_csv(log);
  Eigen::Vector3d p;
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a)
    p[a] = csv.column(std::string("pe_") + axes[a]).back() - csv.column(std::string("d_") + axes[a]).back();
  return p;
}

// The projection of a point by the view's camera (three.js matrices, column-major), in CSS pixels of the canvas:
// computed here, not by three.js, so the drawn pixels are checked against the logged numbers.
Eigen::Vector2d project(const json& camera, const Eigen::Vector3d& p) {
  auto matrix = [](const json& e) {
    Eigen::Matrix4d m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = e[4 * c + r].get<double>();
    return m;
  };
  const Eigen::Vector4d clip = matrix(camera["projection"]) * matrix(camera["inverse_world"]) * p.homogeneous();
  const double w = camera["width"], h = camera["height"];
  return {(clip.x() / clip.w() + 1) / 2 * w, (1 - clip.y() / clip.w()) / 2 * h};
}

// The thesis scenarios' reports and the RCM scenario's view page, written in dir and opened by the harness; the
// harness' JSON, one object per page (the view page last).
json pages_in_chromium(const fs::path& dir) {
  std::string pages;
  // 6 s of each scenario: past the start-up of every method (the SQPs' first 2 s), a few seconds of browser work.
  for (const char* name : kThesisScenarios) {
    const test::ProcessResult r = test::run_cli(dir, std::string("run '" HOLOTRACK_SOURCE_DIR "/examples/thesis/") +
                                                         name + ".yaml' --set task.duration_s=6 --out " + name);
    EXPECT_EQ(r.code, 0) << name << ": " << r.err;
    pages += " '" + (dir / name / "report.html").string() + "'";
  }
  const test::ProcessResult v =
      test::run_cli(dir, "view '" HOLOTRACK_SOURCE_DIR "/examples/rcm_trocar.yaml' --out view");
  EXPECT_EQ(v.code, 0) << v.err;
  pages += " '" + (dir / "view" / "view.html").string() + "'";
  // The default scenario's sweep with the logs kept (3 weights of 6 s), then one point's log removed and the page
  // drawn again: a point with a log and a point without.
  const test::ProcessResult s =
      test::run_cli(dir, "sweep '" HOLOTRACK_SOURCE_DIR
                         "/examples/thesis/scleronomic_experiment.yaml' --method sqp_a090 "
                         "--alpha 0:0.5:1 --set task.duration_s=6 --keep-logs --jobs 2 --no-report --out sweep");
  EXPECT_EQ(s.code, 0) << s.err;
  fs::remove_all(dir / "sweep" / "runs" / "sqp_a090" / "alpha_1");
  const test::ProcessResult report = test::run_cli(dir, "report sweep");
  EXPECT_EQ(report.code, 0) << report.err;
  pages += " '" + (dir / "sweep" / "report.html").string() + "'";
  const test::ProcessResult b = test::run_shell(
      dir, "'" + test::report_python() + "' '" HOLOTRACK_SOURCE_DIR "/tests/report/report_interactive.py'" + pages);
  EXPECT_EQ(b.code, 0) << "the browser harness failed (chromium, chromium-driver, python3-selenium, python3-pil):\n"
                       << b.err;
  return b.code == 0 ? json::parse(b.out) : json::array();
}

void expect_offline_without_errors(const json& pages) {
  for (const json& page : pages) {
    EXPECT_TRUE(page["resources"].empty()) << page["path"] << page["resources"];
    EXPECT_TRUE(page["console"].empty()) << page["path"] << page["console"];
  }
}

void expect_headline_is_summary(const json& pages, const fs::path& root) {
  for (std::size_t p = 0; p < std::size(kThesisScenarios); ++p) {
    SCOPED_TRACE(kThesisScenarios[p]);
    const json summary = json::parse(test::read_file((root / kThesisScenarios[p]) / "summary.json"));
    const json& methods = summary["methods"];
    const json& rows = pages[p]["headline"]["rows"];
    ASSERT_EQ(pages[p]["headline"]["methods"].size(), methods.size());
    auto expect_row = [&](const std::string& row, auto value, bool higher_is_better) {
      ASSERT_TRUE(rows.contains(row)) << row;
      double best = higher_is_better ? -INFINITY : INFINITY;
      for (const auto& m : methods) best = higher_is_better ? std::max(best, value(m)) : std::min(best, value(m));
      for (std::size_t i = 0; i < methods.size(); ++i) {
        EXPECT_EQ(rows[row][i]["value"].get<double>(), value(methods[i])) << row << " " << i;
        EXPECT_EQ(rows[row][i]["best"].get<bool>(), value(methods[i]) == best) << row << " " << i;
      }
    };
    expect_row(
        "max_abs_error", [](const json& m) { return 1e3 * m["max_abs_error_m"].get<double>(); }, false);
    expect_row(
        "ise_y", [](const json& m) { return 1e6 * m["ise"][1].get<double>(); }, false);
    expect_row(
        "W_r", [](const json& m) { return m["W_r"].get<double>(); }, true);
    expect_row(
        "max_velocity_ratio", [](const json& m) { return m["max_velocity_ratio"].get<double>(); }, false);
    expect_row(
        "steps_not_solved",
        [](const json& m) { return m["rows"].get<double>() - m["status_counts"]["solved"].get<double>(); }, false);
    expect_row(
        "solve_p99", [](const json& m) { return m["solve_us"]["p99"].get<double>(); }, false);
  }
}

void expect_toggle_removes_series(const json& pages) {
  for (std::size_t p = 0; p < std::size(kThesisScenarios); ++p) {
    const json& toggle = pages[p]["toggle"];
    EXPECT_EQ(toggle["method"], pages[p]["methods"][0][0]) << kThesisScenarios[p];
    EXPECT_GT(toggle["pixels_before"].get<int>(), 300) << kThesisScenarios[p] << toggle;
    // Antialiased neighbours of other colours may fall within the colour tolerance: 5 % of the lines' pixels.
    EXPECT_LT(toggle["pixels_after"].get<int>(), toggle["pixels_before"].get<int>() / 20) << kThesisScenarios[p];
    EXPECT_EQ(toggle["visibility"][0], false) << kThesisScenarios[p];
  }
}

// The first and last slider positions draw different arms; at the last one the drawn tip is where the camera puts
// the last logged tip, within 3 px (the magenta ball's centroid: 18 mm across, ~15 px; antialiasing and the parts
// of it that other colours tint move the centroid by about a pixel).
void expect_arm_moves_to_logged_tip(const json& pages, const fs::path& root) {
  for (std::size_t p = 0; p < std::size(kThesisScenarios); ++p) {
    SCOPED_TRACE(kThesisScenarios[p]);
    const json& view = pages[p]["view"];
    EXPECT_GT(view["changed"].get<int>(), 500) << view["changed"];
    EXPECT_EQ(view["slider"], "1000");
    ASSERT_FALSE(view["tip_drawn"].is_null());
    const json& camera = view["camera"];
    const json summary = json::parse(test::read_file((root / kThesisScenarios[p]) / "summary.json"));
    const json& method = summary["methods"][0];
    ASSERT_EQ(camera["method"], method["label"]);
    const fs::path log = (root / kThesisScenarios[p]) / method["log"].get<std::string>();
    const Eigen::Vector2d expected = project(camera, logged_tip(log));
    EXPECT_NEAR(view["tip_drawn"][0].get<double>(), expected.x(), 3.0) << view;
    EXPECT_NEAR(view["tip_drawn"][1].get<double>(), expected.y(), 3.0) << view;
    // A point per constraint of frames.json, a plane (a mesh) per displacement row, an axis (a line) per rotation
    // row; the thesis' constrained scenarios have one displacement row (eq 4.10), the preliminary none.
    const json frames = json::parse(test::read_file(log.parent_path() / "frames.json"));
    json drawn = json::array();
    for (const auto& c : frames["constraints"]) {
      json rows = json::array();
      for (const auto& kind : c["rows"]) rows.push_back(kind == "displacement" ? "Mesh" : "Line");
      drawn.push_back(rows);
    }
    EXPECT_EQ(frames["constraints"].size(), summary["constraint_rows"].get<std::size_t>());
    const json& objects = view["objects"];
    EXPECT_EQ(objects["constraint_points"], frames["constraints"].size());
    EXPECT_EQ(objects["constraint_rows"], drawn);
    EXPECT_TRUE(objects["ellipsoid"].get<bool>());
  }
}

// The slider at 1/4 puts every plot's cursor at the view's time; hovering the tracking-error plot moves the view
// (its time and slider) and the other plots to the hovered time.
void expect_shared_cursor(const json& pages) {
  for (std::size_t p = 0; p < std::size(kThesisScenarios); ++p) {
    SCOPED_TRACE(kThesisScenarios[p]);
    const json& slider = pages[p]["cursor"]["slider"];
    const double t = slider["time"];
    EXPECT_NEAR(t, 0.25 * 6.0, 0.05);  // 6 s; the slider has 1000 steps, the view snaps to no grid
    ASSERT_FALSE(slider["plots"].empty());
    // The plots select the logged time nearest to t: within half the longest period (QP's 0.012 s, SQP's 0.05 s).
    for (const auto& [id, x] : slider["plots"].items()) {
      ASSERT_FALSE(x.is_null()) << id;
      EXPECT_NEAR(x.get<double>(), t, 0.025 + 1e-9) << id;
    }
    const json& hover = pages[p]["cursor"]["hover"];
    ASSERT_FALSE(hover["hovered"].is_null()) << hover;
    const double hovered = hover["hovered"];
    EXPECT_NE(hovered, t);
    EXPECT_DOUBLE_EQ(hover["time"].get<double>(), hovered) << hover;
    EXPECT_NEAR(hover["slider"].get<double>(), 1000 * hovered / 6.0, 1.0) << hover;
    for (const auto& [id, x] : hover["plots"].items()) EXPECT_DOUBLE_EQ(x.get<double>(), hovered) << id;
  }
}

// holotrack view of the RCM scenario: the pose drawn with its tip where the start tip projects, the trocar and the
// shaft drawn, and the slider moving the desired point.
void expect_view_page_draws_start_pose(const json& pages, const fs::path& root) {
  const json& page = pages[std::size(kThesisScenarios)];
  const json& view = page["view"];
  EXPECT_GT(view["changed"].get<int>(), 20) << view["changed"];  // the desired point, ~8 px across, moved
  ASSERT_FALSE(view["tip_drawn"].is_null());
  const json frames = json::parse(test::read_file((root / "view") / "view_frames.json"));
  const test::ProcessResult k = test::run_cli(root, "kin '" HOLOTRACK_SOURCE_DIR "/examples/rcm_trocar.yaml' --json");
  ASSERT_EQ(k.code, 0) << k.err;
  const json kin = json::parse(k.out);
  const json& tip = kin["tip_position_m"];
  const Eigen::Vector3d start_tip(tip[0].get<double>(), tip[1].get<double>(), tip[2].get<double>());
  const Eigen::Vector2d expected = project(view["camera"], start_tip);
  EXPECT_NEAR(view["tip_drawn"][0].get<double>(), expected.x(), 3.0) << view;
  EXPECT_NEAR(view["tip_drawn"][1].get<double>(), expected.y(), 3.0) << view;
  const json& objects = view["objects"];
  EXPECT_TRUE(objects["shaft"].get<bool>());
  bool trocar = false;
  for (const auto& name : objects["names"]) trocar = trocar || name == "trocar";
  EXPECT_TRUE(trocar) << objects;
  EXPECT_EQ(frames["constraints"].size(), objects["constraint_points"].get<std::size_t>());
}

// "other methods ghosted" on the first report with two arms, the selected one switched off: at the last time every
// joint of every other method, projected here from its frames.json, is drawn (within 2 px of a pixel the check box
// changed: the joint balls are 70 mm across, about 20 px); a joint hidden behind another ghost's counts as well.
void expect_ghosts_drawn_where_their_frames_are(const json& pages, const fs::path& root) {
  std::size_t p = 0;
  while (p < std::size(kThesisScenarios) && !pages[p].contains("ghosts")) ++p;
  ASSERT_LT(p, std::size(kThesisScenarios)) << "no report with two arms";
  SCOPED_TRACE(kThesisScenarios[p]);
  const json& ghosts = pages[p]["ghosts"];
  ASSERT_GE(ghosts["methods"].size(), 2u);
  std::set<std::pair<int, int>> changed;
  for (const auto& xy : ghosts["changed"]) changed.insert({xy[0].get<int>(), xy[1].get<int>()});
  EXPECT_GT(changed.size(), 300u);
  for (std::size_t m = 1; m < ghosts["methods"].size(); ++m) {
    const std::string label = ghosts["methods"][m];
    const json frames = json::parse(test::read_file(root / kThesisScenarios[p] / label / "frames.json"));
    const json& joints = frames["joints_m"].back();
    ASSERT_GE(joints.size(), 9u) << label;
    for (std::size_t j = 0; j + 2 < joints.size(); j += 3) {
      const Eigen::Vector2d at = project(
          ghosts["camera"], {joints[j].get<double>(), joints[j + 1].get<double>(), joints[j + 2].get<double>()});
      bool drawn = false;
      for (int dx = -2; dx <= 2 && !drawn; ++dx)
        for (int dy = -2; dy <= 2 && !drawn; ++dy)
          drawn =
              changed.count({static_cast<int>(std::lround(at.x())) + dx, static_cast<int>(std::lround(at.y())) + dy});
      EXPECT_TRUE(drawn) << label << " joint frame " << j / 3 << " at " << at.transpose();
    }
  }
}

// The sweep page: clicking the point of alpha = 0 draws its run's curves, every drawn value that of the kept
// log.csv read here (the page holds 6 significant digits, report_series.py: |drawn - logged| <= 5e-6 |logged|, and
// the error plot's mm are 1e3 m, one more rounding); the page loaded one script, that run's series.js, from disk.
// Clicking the point whose log was removed (alpha = 1) says there is none and draws nothing; a row of the Pareto
// table selects its run as its point does.
void expect_sweep_click_loads_the_kept_log(const json& page, const fs::path& root) {
  ASSERT_TRUE(page.contains("clicks")) << page;
  const test::Csv sweep = test::read_csv(root / "sweep" / "sweep.csv");
  ASSERT_EQ(sweep.rows.size(), 3u);
  ASSERT_EQ(page["logs"].size(), 3u);
  EXPECT_EQ(page["logs"][0], "runs/sqp_a090/alpha_0/series.js");
  EXPECT_EQ(page["logs"][1], "runs/sqp_a090/alpha_0.5/series.js");
  EXPECT_TRUE(page["logs"][2].is_null()) << page["logs"];
  ASSERT_EQ(page["clicks"].size(), 2u) << page["clicks"];

  const json& loaded = page["clicks"][0];
  ASSERT_EQ(loaded["clicked"], 0);
  ASSERT_EQ(loaded["run"], 0) << "the click selected another point";
  ASSERT_EQ(loaded["state"], "loaded") << loaded["status"];
  EXPECT_FALSE(loaded["hidden"].get<bool>());
  ASSERT_EQ(loaded["scripts"].size(), 1u) << loaded["scripts"];
  const std::string resource = loaded["scripts"][0];
  EXPECT_EQ(resource.rfind("file://", 0), 0u) << resource;
  EXPECT_NE(resource.find("/sweep/runs/sqp_a090/alpha_0/series.js"), std::string::npos) << resource;
  // The log the test reads: the folder of the row's label and alpha, as docs/outputs.md names it.
  const std::string alpha = sweep.rows[0][sweep.col("alpha")];
  const test::Csv log = test::read_csv(root / "sweep" / "runs" / "sqp_a090" / ("alpha_" + alpha) / "log.csv");
  auto expect_plot = [&](const std::string& id, const std::vector<std::string>& columns, double scale) {
    SCOPED_TRACE(id);
    ASSERT_TRUE(loaded["plots"].contains(id)) << loaded["plots"].size();
    const json& plot = loaded["plots"][id];
    ASSERT_EQ(plot["labels"].size(), columns.size() + 1);
    ASSERT_EQ(plot["rows"].size(), log.rows.size());
    const std::vector<double> t = log.column("t");
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const std::vector<double> v = log.column(columns[c]);
      for (std::size_t k = 0; k < t.size(); ++k) {
        const json& row = plot["rows"][k];
        ASSERT_NEAR(row[0].get<double>(), t[k], 5e-6 * t[k] + 1e-300) << k;
        ASSERT_NEAR(row[c + 1].get<double>(), scale * v[k], 5e-6 * std::abs(scale * v[k]) + 1e-15) << columns[c];
      }
    }
  };
  expect_plot("sweep-run-plot-error", {"e_x", "e_y", "e_z"}, 1e3);
  expect_plot("sweep-run-plot-manipulability", {"w_b", "w_r"}, 1.0);
  std::vector<std::string> theta, u;
  for (int j = 1; j <= 7; ++j) {
    theta.push_back("theta_" + std::to_string(j));
    u.push_back("u_" + std::to_string(j));
  }
  expect_plot("sweep-run-plot-theta", theta, 1.0);
  expect_plot("sweep-run-plot-u", u, 1.0);

  const json& missing = page["clicks"][1];
  EXPECT_EQ(missing["clicked"], 2);
  EXPECT_EQ(missing["run"], 2);
  EXPECT_EQ(missing["state"], "no log");
  EXPECT_TRUE(missing["hidden"].get<bool>());
  EXPECT_TRUE(missing["plots"].empty());
  EXPECT_NE(missing["status"].get<std::string>().find("alpha=1: no log kept"), std::string::npos) << missing;

  // Then a row of the Pareto table, whose run kept its log: it selects that run as its point does, and draws its
  // curves (the point clicked before it had none).
  ASSERT_TRUE(page.contains("table_click")) << "no Pareto row with a kept log: " << page["pareto_runs"];
  const json& row = page["table_click"];
  const json& run = page["pareto_runs"][row["pareto"].get<std::size_t>()];
  ASSERT_TRUE(run.is_number()) << page["pareto_runs"];
  EXPECT_EQ(row["run"], run) << row;
  EXPECT_EQ(row["state"], "loaded") << row;
  EXPECT_EQ(row["plots"].size(), loaded["plots"].size()) << row;
  const std::size_t r = run.get<std::size_t>();
  EXPECT_EQ(row["selected"], sweep.rows[r][sweep.col("label")] + " alpha=" + sweep.rows[r][sweep.col("alpha")]) << row;
}

// One harness run for all checks (a ctest process per test: a browser session costs tens of seconds). Without
// Chromium there is nothing to judge the pages by: a failure (the package chromium), never a skip.
TEST(ReportBrowser, ThesisReportsAndTheViewPageWorkOfflineInChromium) {
  ASSERT_TRUE(fs::exists(test::chromium_path())) << test::chromium_path() << " is not installed (Debian: chromium)";
  test::TempDirectory temp("holotrack_report_browser_test");
  const json pages = pages_in_chromium(temp.root());
  ASSERT_EQ(pages.size(), std::size(kThesisScenarios) + 2) << "the harness did not run";
  expect_offline_without_errors(pages);
  expect_headline_is_summary(pages, temp.root());
  expect_toggle_removes_series(pages);
  expect_arm_moves_to_logged_tip(pages, temp.root());
  expect_shared_cursor(pages);
  expect_view_page_draws_start_pose(pages, temp.root());
  expect_ghosts_drawn_where_their_frames_are(pages, temp.root());
  expect_sweep_click_loads_the_kept_log(pages.back(), temp.root());
}

// The README's picture (docs/images/report_3d.png), regenerated from the default run's report at t = 20 s: the
// arm in the first method's colour with its tip and the ellipsoid, and no console errors.
TEST(ReportScreenshot, TheReadmesViewOfTheDefaultRun) {
  ASSERT_TRUE(fs::exists(test::chromium_path())) << test::chromium_path() << " is not installed (Debian: chromium)";
  test::TempDirectory temp("holotrack_report_screenshot");
  const test::ProcessResult r = test::run_cli(
      temp.root(), "run '" HOLOTRACK_SOURCE_DIR "/examples/thesis/scleronomic_experiment.yaml' --out exp");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string png = HOLOTRACK_SOURCE_DIR "/docs/images/report_3d.png";
  const test::ProcessResult b = test::run_shell(
      temp.root(), "'" + test::report_python() + "' '" HOLOTRACK_SOURCE_DIR "/tests/report/report_screenshot.py' '" +
                       (temp.root() / "exp" / "report.html").string() + "' 20 '" + png + "'");
  ASSERT_EQ(b.code, 0) << b.err;
  const json shot = json::parse(b.out);
  EXPECT_TRUE(shot["console"].empty()) << shot["console"];
  EXPECT_GT(shot["width"].get<int>(), 600);
  EXPECT_GT(shot["tip_pixels"].get<int>(), 30) << shot;       // the 18 mm ball, ~15 px across, partly covered
  EXPECT_GT(shot["method_pixels"].get<int>(), 2000) << shot;  // the links of the arm
  EXPECT_EQ(test::read_file(png).rfind("\x89PNG", 0), 0u);
}

}  // namespace
