// The static figures of the report (`holotrack report DIR --figures`, docs/outputs.md, "report.html"): the page
// opened in headless Chromium (tests/report/report_in_browser.py) renders every figure with data, the Pareto points
// it embeds and draws equal pareto.csv as parsed here, `holotrack report DIR --figures` reproduces the page and the
// figures from the files, the figure code tolerates absent and extra log columns, and a machine without matplotlib
// still gets its run and its page.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "support/cli_process.hpp"
#include "support/report_tools.hpp"
#include "support/thesis_scenario.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
namespace test = holotrack::test;

std::string python() { return test::report_python(); }
std::string chromium() { return test::chromium_path(); }

// CSV as holotrack writes it (no quoting); empty fields, trailing ones included, are kept.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t index(const std::string& name) const {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells(1);
  for (const char c : line) {
    if (c == ',')
      cells.emplace_back();
    else if (c != '\r')
      cells.back() += c;
  }
  return cells;
}

Csv read_csv(const fs::path& path) {
  std::ifstream in(path);
  Csv csv;
  std::string line;
  if (std::getline(in, line)) csv.header = split(line);
  while (std::getline(in, line))
    if (!line.empty()) csv.rows.push_back(split(line));
  return csv;
}

void write_csv(const fs::path& path, const Csv& csv) {
  std::ofstream out(path);
  auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << cells[i];
    out << "\n";
  };
  line(csv.header);
  for (const auto& r : csv.rows) line(r);
}

bool is_number(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

constexpr int kMethods = 3, kJoints = 7;

const std::vector<std::string> kRunFigures = {"path_3d",      "tracking_error", "constraint_velocity", "manipulability",
                                              "joint_angles", "joint_commands", "solve_time"};

class Report : public ::testing::Test {
 protected:
  // One run and one sweep into the same directory, shared by the tests (each writes its report at the end).
  static void SetUpTestSuite() {
    // Thesis 4.5 shortened to 2 s on an imperfect arm, one block of each method (the figures overlay three).
    temp_.emplace("holotrack_report_test");
    root_ = temp_->root();
    temp_->write("short.yaml",
                 test::short_imperfect_scenario("report_short", "\"a short scleronomic run for the report test\""));
  }
  static void TearDownTestSuite() { temp_.reset(); }

  // The shared run + sweep (ctest runs each test in its own process: only the tests that need it pay for it).
  static bool outputs() {
    if (run_.code < 0) {
      run_ = test::run_cli(root_, "run short.yaml --out both");
      sweep_ = test::run_cli(root_, "sweep short.yaml --alpha 0:0.125:1 --kb 0,50 --kr 0,10 --jobs 2 --out both");
      figures_ = test::run_cli(root_, "report both --figures");
    }
    EXPECT_EQ(run_.code, 0) << run_.err;
    EXPECT_EQ(sweep_.code, 0) << sweep_.err;
    EXPECT_EQ(figures_.code, 0) << figures_.err;
    return run_.code == 0 && sweep_.code == 0 && figures_.code == 0;
  }

  // What the browser rendered (report_in_browser.py); callers skip first when Chromium is not installed.
  static json browse(const fs::path& report) {
    std::string command = "'";
    command.append(python()).append("' '" HOLOTRACK_SOURCE_DIR "/tests/report/report_in_browser.py' '");
    command.append(report.string()).append("'");
    const test::ProcessResult r = test::run_shell(root_, command);
    EXPECT_EQ(r.code, 0) << "the browser harness failed (packages chromium, chromium-driver, python3-selenium, "
                            "python3-pil):\n"
                         << r.err;
    return r.code == 0 ? json::parse(r.out) : json{};
  }

  static std::optional<test::TempDirectory> temp_;
  static fs::path root_;
  static test::ProcessResult run_, sweep_, figures_;
};

std::optional<test::TempDirectory> Report::temp_;
fs::path Report::root_;
test::ProcessResult Report::run_, Report::sweep_, Report::figures_;

// Chromium is one of the set-up's packages (scripts/debian-packages.txt): without it the test fails.
#define REQUIRE_CHROMIUM() \
  ASSERT_TRUE(fs::exists(chromium())) << chromium() << " is not installed (Debian package chromium)"

const json* figure(const json& page, const std::string& name) {
  for (const auto& f : page["figures"])
    if (f["name"] == name) return &f;
  return nullptr;
}

// Rendered with data, not an empty frame: every data element of the SVG (gid data-..., one per plotted series)
// has a non-empty box in the page, and the screenshot (legend hidden) has coloured pixels, which it has none of
// once the data elements are hidden too: axes, text, grid, bands and limit lines are grey, data is coloured.
// 300 px: one visible 1-px data line across a ~700 px wide plot gives about 700; a frame without data gives 0.
void expect_rendered(const json& f, int data_elements) {
  const std::string name = f["name"];
  EXPECT_GT(f["width"].get<double>(), 200.0) << name;
  EXPECT_GT(f["height"].get<double>(), 200.0) << name;
  EXPECT_EQ(f["data_elements"].get<int>(), data_elements) << name;
  EXPECT_EQ(f["drawn"], f["data_elements"]) << name;
  EXPECT_GE(f["vertices"].get<int>(), data_elements) << name;
  EXPECT_GE(f["with_data"]["coloured_pixels"].get<int>(), 300) << name;
  EXPECT_EQ(f["without_data"]["coloured_pixels"].get<int>(), 0) << name;
}

TEST_F(Report, RunAndSweepWriteFiguresAndAPage) {
  ASSERT_TRUE(outputs());
  const fs::path dir = root_ / "both";
  EXPECT_NE(run_.out.find("report.html"), std::string::npos) << run_.out;
  EXPECT_NE(sweep_.out.find("report.html"), std::string::npos) << sweep_.out;
  EXPECT_NE(figures_.out.find("figures"), std::string::npos) << figures_.out;
  std::vector<std::string> names = kRunFigures;
  names.push_back("pareto_scatter");
  for (const auto& name : names)
    for (const char* ext : {".png", ".svg"}) {
      const std::string bytes = test::read_file(dir / "figures" / (name + ext));
      ASSERT_GT(bytes.size(), 1000u) << name << ext;
      if (std::string(ext) == ".png") {
        EXPECT_EQ(bytes.compare(1, 3, "PNG"), 0) << name;
      } else {
        EXPECT_NE(bytes.find("<svg"), std::string::npos) << name;
      }
    }
  const std::string page = test::read_file(dir / "report.html");
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("</html>"), std::string::npos);
  // Self-contained: no external script, style sheet or image.
  for (const char* pattern : {"<script src", "<link", "<img", "url(http", "src=\"http"})
    EXPECT_EQ(page.find(pattern), std::string::npos) << pattern;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) EXPECT_NE(entry.path().extension(), ".tmp");
}

TEST_F(Report, EveryFigureRendersWithDataInChromium) {
  REQUIRE_CHROMIUM();
  ASSERT_TRUE(outputs());
  const json page = browse(root_ / "both" / "report.html");
  ASSERT_TRUE(page.contains("figures"));
  EXPECT_EQ(page["title"], "holotrack report: report_short");
  EXPECT_TRUE(page["resources"].empty()) << page["resources"];  // opened from disk, fetched nothing
  std::set<std::string> names;
  for (const auto& f : page["figures"]) names.insert(f["name"].get<std::string>());
  for (const auto& name : kRunFigures) EXPECT_TRUE(names.count(name)) << name;
  EXPECT_TRUE(names.count("pareto_scatter"));

  // One series per method (and per axis, joint or constraint row), plus the references: p_d, v_d.
  const std::map<std::string, int> expected = {
      {"path_3d", 1 + kMethods},
      {"tracking_error", 3 * kMethods},
      {"constraint_velocity", 2 * kMethods + 1},  // commanded and achieved v_c per method, and v_d
      {"manipulability", 2 * kMethods},
      {"joint_angles", kJoints * kMethods},
      {"joint_commands", kJoints * kMethods}};
  for (const auto& [name, count] : expected) {
    const json* f = figure(page, name);
    ASSERT_NE(f, nullptr) << name;
    expect_rendered(*f, count);
  }
  // Solve time: one series per method, plus the marks of steps not 'solved' of the methods that have some.
  const json summary = json::parse(test::read_file(root_ / "both" / "summary.json"));
  int unsolved_series = 0;
  for (const auto& m : summary["methods"]) unsolved_series += m["status_counts"]["solved"] != m["rows"] ? 1 : 0;
  expect_rendered(*figure(page, "solve_time"), kMethods + unsolved_series);

  const Csv sweep = read_csv(root_ / "both" / "sweep.csv"), pareto = read_csv(root_ / "both" / "pareto.csv");
  const json& scatter = *figure(page, "pareto_scatter");
  const int runs = static_cast<int>(sweep.rows.size()), front = static_cast<int>(pareto.rows.size());
  ASSERT_GT(front, 0);
  // Every run, every Pareto point, and one label per distinct Pareto position.
  std::set<std::pair<std::string, std::string>> positions;
  for (const auto& r : pareto.rows) positions.insert({r[pareto.index("W_b")], r[pareto.index("W_r")]});
  expect_rendered(scatter, runs + front + static_cast<int>(positions.size()));
}

TEST_F(Report, ParetoPointsInThePageEqualParetoCsv) {
  REQUIRE_CHROMIUM();
  ASSERT_TRUE(outputs());
  const json page = browse(root_ / "both" / "report.html");
  ASSERT_TRUE(page.contains("embedded"));
  const Csv sweep = read_csv(root_ / "both" / "sweep.csv"), pareto = read_csv(root_ / "both" / "pareto.csv");
  const json& embedded = page["embedded"]["sweep"]["pareto"];
  ASSERT_EQ(embedded.size(), pareto.rows.size());
  // Field by field: the CSV text parsed here (strtod) against the JSON number the page carries, exactly (both are
  // the shortest round-trip text of one double); empty fields are null; text fields equal.
  for (std::size_t j = 0; j < pareto.rows.size(); ++j)
    for (std::size_t c = 0; c < pareto.header.size(); ++c) {
      const std::string& name = pareto.header[c];
      const std::string& text = pareto.rows[j][c];
      const json& value = embedded[j][name];
      double number = 0.0;
      if (text.empty()) {
        EXPECT_TRUE(value.is_null()) << j << " " << name;
      } else if (is_number(text, number)) {
        EXPECT_EQ(value.get<double>(), number) << j << " " << name;
      } else {
        EXPECT_EQ(value.get<std::string>(), text) << j << " " << name;
      }
    }

  // The drawn markers: screen x is affine in W_b and y in W_r. Fitted on the run markers (sweep.csv), the map must
  // put every highlighted marker at its pareto.csv point; 0.5 px: the SVG's coordinates have 1e-6 pt resolution
  // and a box centre of a symmetric marker is exact, so only the fit's rounding remains.
  const json& markers = page["markers"];
  ASSERT_EQ(markers["runs"].size(), sweep.rows.size());
  ASSERT_EQ(markers["pareto"].size(), pareto.rows.size());
  auto fit = [&](const char* column, int axis) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < sweep.rows.size(); ++i) {
      const double x = std::strtod(sweep.rows[i][sweep.index(column)].c_str(), nullptr);
      const double y = markers["runs"][std::to_string(i)][axis].get<double>();
      n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    return std::pair{slope, (sy - slope * sx) / n};
  };
  const auto [ax, bx] = fit("W_b", 0);
  const auto [ay, by] = fit("W_r", 1);
  EXPECT_GT(std::abs(ax), 1.0);  // the runs span the plot: the map is not degenerate
  for (std::size_t j = 0; j < pareto.rows.size(); ++j) {
    const double wb = std::strtod(pareto.rows[j][pareto.index("W_b")].c_str(), nullptr);
    const double wr = std::strtod(pareto.rows[j][pareto.index("W_r")].c_str(), nullptr);
    const json& centre = markers["pareto"][std::to_string(j)];
    EXPECT_NEAR(centre[0].get<double>(), ax * wb + bx, 0.5) << j;
    EXPECT_NEAR(centre[1].get<double>(), ay * wr + by, 0.5) << j;
  }

  // Hovering a Pareto point shows its block, weight and W_b; clicking keeps them.
  const auto hovered = page["hovered"].get<std::size_t>();
  ASSERT_LT(hovered, pareto.rows.size());
  const std::vector<std::string>& point = pareto.rows[hovered];
  const std::string label = point[pareto.index("label")];
  const std::string kind = point[pareto.index("kind")];
  EXPECT_TRUE(page["hover"]["displayed"].get<bool>());
  const std::string hover = page["hover"]["text"];
  EXPECT_EQ(hover.rfind(label + " (" + kind + ")", 0), 0u) << hover;
  if (kind == "sqp") {
    EXPECT_NE(hover.find("alpha=" + point[pareto.index("alpha")]), std::string::npos) << hover;
  }
  // W_b as shown (5 significant digits) against pareto.csv's: 1e-4 relative covers the rounding.
  const std::size_t at = hover.find("W_b ");
  ASSERT_NE(at, std::string::npos) << hover;
  const double shown = std::strtod(hover.c_str() + at + 4, nullptr);
  const double wb = std::strtod(point[pareto.index("W_b")].c_str(), nullptr);
  EXPECT_NEAR(shown, wb, 1e-4 * std::abs(wb)) << hover;
  EXPECT_EQ(page["click"].get<std::string>(), hover);
}

TEST_F(Report, ReportCommandReproducesThePageFromTheFiles) {
  ASSERT_TRUE(outputs());
  const fs::path dir = root_ / "both";
  std::map<std::string, std::string> before;
  before["report.html"] = test::read_file(dir / "report.html");
  for (const auto& e : fs::directory_iterator(dir / "figures"))
    before["figures/" + e.path().filename().string()] = test::read_file(e.path());
  ASSERT_GE(before.size(), 1u + 2u * (kRunFigures.size() + 1));
  fs::remove(dir / "report.html");
  fs::remove_all(dir / "figures");
  const test::ProcessResult r = test::run_cli(root_, "report both --figures");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const auto& [name, bytes] : before) EXPECT_EQ(test::read_file(dir / name), bytes) << name;  // byte for byte
}

// Another version of the log may lack columns and add others: the figures of absent columns are left out, and
// *_error_m / *_distance_m columns get a figure of their own.
TEST_F(Report, PlotsWhatTheLogsHold) {
  ASSERT_TRUE(outputs());
  const fs::path dir = root_ / "columns";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(root_ / "both" / "summary.json", dir / "summary.json");
  const json summary = json::parse(test::read_file(dir / "summary.json"));
  for (const auto& m : summary["methods"]) {
    const fs::path log = root_ / "both" / m["log"].get<std::string>();
    Csv csv = read_csv(log);
    std::vector<std::size_t> keep;
    for (std::size_t c = 0; c < csv.header.size(); ++c)
      if (csv.header[c] != "w_b" && csv.header[c] != "w_r") keep.push_back(c);
    Csv out;
    for (const std::size_t c : keep) out.header.push_back(csv.header[c]);
    out.header.push_back("rcm_error_m");
    out.header.push_back("obstacle_distance_m");
    const std::size_t ex = csv.index("e_x");
    for (const auto& row : csv.rows) {
      std::vector<std::string> cells;
      for (const std::size_t c : keep) cells.push_back(row[c]);
      cells.push_back(row[ex]);
      cells.push_back("0.25");
      out.rows.push_back(cells);
    }
    fs::create_directories((dir / m["log"].get<std::string>()).parent_path());
    write_csv(dir / m["log"].get<std::string>(), out);
  }
  // A figure of an earlier report that this directory no longer supports is removed with its page entry.
  fs::create_directories(dir / "figures");
  fs::copy_file(root_ / "both" / "figures" / "manipulability.png", dir / "figures" / "manipulability.png");
  const test::ProcessResult r = test::run_cli(root_, "report columns --static");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "figures" / "manipulability.png"));
  EXPECT_FALSE(fs::exists(dir / "figures" / "pareto_scatter.png"));  // no sweep here
  EXPECT_TRUE(fs::exists(dir / "figures" / "extra_columns.png"));
  REQUIRE_CHROMIUM();
  const json page = browse(dir / "report.html");
  ASSERT_TRUE(page.contains("figures"));
  EXPECT_EQ(figure(page, "manipulability"), nullptr);
  const json* extra = figure(page, "extra_columns");
  ASSERT_NE(extra, nullptr);
  expect_rendered(*extra, 2 * kMethods);
  expect_rendered(*figure(page, "tracking_error"), 3 * kMethods);
}

// Without a usable python3 the run still succeeds and says why there is no report; `holotrack report` fails with
// the reason. Without matplotlib the page is written and only --figures fails, saying what to install;
// --no-report draws nothing.
TEST_F(Report, RunSucceedsWithAWarningWhenThePlottingLibraryIsMissing) {
  const std::string missing = "HOLOTRACK_PYTHON=/nonexistent/python3 ";
  const test::ProcessResult r =
      test::run_shell(root_, missing + "'" + HOLOTRACK_CLI_PATH + "' run short.yaml --method kc --out nolib");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(root_ / "nolib" / "summary.json"));
  EXPECT_FALSE(fs::exists(root_ / "nolib" / "report.html"));
  EXPECT_NE(r.err.find("holotrack: warning: no report.html written: cannot run /nonexistent/python3"),
            std::string::npos)
      << r.err;
  const test::ProcessResult again = test::run_shell(root_, missing + "'" + HOLOTRACK_CLI_PATH + "' report nolib");
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("no report written"), std::string::npos) << again.err;

  // A python without matplotlib: the page is written; for the figures the script says what to install.
  const fs::path fake = root_ / "python_without_matplotlib";
  std::ofstream(fake) << "#!/bin/sh\nexec '" << python() << "' -c 'import sys; sys.modules[\"matplotlib\"] = None; "
                      << "sys.argv = sys.argv[1:]; sys.path.insert(0, sys.argv[0].rsplit(\"/\", 1)[0]); "
                      << "exec(open(sys.argv[0]).read())' \"$@\"\n";
  fs::permissions(fake, fs::perms::owner_all);
  const std::string without = "HOLOTRACK_PYTHON='" + fake.string() + "' '" + HOLOTRACK_CLI_PATH + "' report nolib";
  const test::ProcessResult page = test::run_shell(root_, without);
  EXPECT_EQ(page.code, 0) << page.err;
  EXPECT_TRUE(fs::exists(root_ / "nolib" / "report.html"));
  const test::ProcessResult nolib = test::run_shell(root_, without + " --figures");
  EXPECT_EQ(nolib.code, 2);
  EXPECT_NE(nolib.err.find("python3-matplotlib"), std::string::npos) << nolib.err;

  const test::ProcessResult quiet = test::run_cli(root_, "run short.yaml --method kc --no-report --out quiet");
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_FALSE(fs::exists(root_ / "quiet" / "report.html"));
  EXPECT_FALSE(fs::exists(root_ / "quiet" / "figures"));
  EXPECT_EQ(test::run_cli(root_, "report missing_directory").code, 2);
}

}  // namespace
