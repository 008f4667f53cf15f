// Weight grids, feasibility, and the parallel sweep: results independent of the thread count, Pareto sets equal to
// a brute-force dominance check, CSV outputs read back. The sweep drives a controller written here (resolved rate
// with a null-space push along grad w_b and grad w_r weighted like eq 3.83), so it does not depend on the methods.
#include "holotrack/analysis/sweep.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <numbers>
#include <sstream>

#include "holotrack/control/command_guard.hpp"
#include "holotrack/error.hpp"
#include "holotrack/io/csv_log.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/constrained.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

using std::numbers::pi;

TEST(Grid, RangesListsAndSingleValues) {
  const auto alpha = analysis::parse_grid("0:0.01:1", "--alpha");
  ASSERT_EQ(alpha.size(), 101u);                                                            // the thesis' 101 weights
  for (int i = 0; i <= 100; ++i) EXPECT_EQ(alpha[static_cast<std::size_t>(i)], i / 100.0);  // no accumulated drift
  EXPECT_EQ(alpha[77], 0.77);
  const auto kb = analysis::parse_grid("0:5:1000", "--kb");
  ASSERT_EQ(kb.size(), 201u);
  EXPECT_EQ(kb.back(), 1000.0);
  EXPECT_EQ(kb[3], 15.0);
  EXPECT_EQ(analysis::parse_grid("0,5,10", "--kr"), (std::vector<double>{0, 5, 10}));
  EXPECT_EQ(analysis::parse_grid("0.3", "--alpha"), (std::vector<double>{0.3}));
  EXPECT_EQ(analysis::parse_grid("1:1:1", "--alpha"), (std::vector<double>{1.0}));
  const auto uneven = analysis::parse_grid("0:0.3:1", "--alpha");
  ASSERT_EQ(uneven.size(), 4u);
  EXPECT_NEAR(uneven[3], 0.9, 1e-15);
  for (const char* bad : {"0:1", "1:0:2", "2:1:1", "x", "1,,2", "", "0:0.1:nan", "1:2:3:4"}) {
    try {
      analysis::parse_grid(bad, "--alpha");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.where().key, "--alpha");
    }
  }
}

TEST(Grid, CopiesOfTheBlockWithEachWeight) {
  control::MethodSpec sqp;
  sqp.label = "sqp_a";
  sqp.kind = control::MethodKind::Sqp;
  sqp.sqp.epsilon_radps = 0.3;
  const std::vector<double> a{0.0, 0.5, 1.0};
  const auto jobs = analysis::alpha_grid(sqp, a);
  ASSERT_EQ(jobs.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(jobs[i].sqp.alpha, a[i]);
    EXPECT_EQ(jobs[i].sqp.epsilon_radps, 0.3);
    EXPECT_EQ(jobs[i].label, "sqp_a");
  }
  control::MethodSpec kc;
  kc.kind = control::MethodKind::Kc;
  const std::vector<double> kb{0, 500, 1000}, kr{0, 5};
  const auto gains = analysis::gain_grid(kc, kb, kr);
  ASSERT_EQ(gains.size(), 6u);
  EXPECT_EQ(gains[3].kc.k_b, 500.0);
  EXPECT_EQ(gains[3].kc.k_r, 5.0);
  control::MethodSpec qp;
  qp.kind = control::MethodKind::Qp;
  const auto weights = analysis::qp_weight_grid(qp, kb, kr);
  EXPECT_EQ(weights[5].qp.alpha_b, 1000.0);
  EXPECT_EQ(weights[5].qp.alpha_r, 5.0);
}

TEST(Feasibility, StatusesErrorAndConstraintLevel) {
  analysis::Metrics m;
  m.status_counts[0] = 100;
  m.max_abs_error_m = 0.009;  // with the arm's accuracy offset: not what feasibility judges
  m.max_abs_error_without_offset_m = 0.004;
  m.vc.max_abs = 0.02;
  m.vc_end.max_abs = 0.001;
  const analysis::WindowMaxima unused;  // the strict rule reads the whole-run metrics only
  using analysis::Rejection;
  auto judge = [&](control::MethodKind kind, const analysis::FeasibilityRule& rule) {
    return analysis::judge(m, unused, kind, rule);
  };
  analysis::FeasibilityRule rule;
  EXPECT_EQ(judge(control::MethodKind::Kc, rule), Rejection::None);
  rule.max_abs_vc_error = 0.01;
  EXPECT_EQ(judge(control::MethodKind::Kc, rule), Rejection::Constraint);  // judged on vc
  EXPECT_EQ(judge(control::MethodKind::Sqp, rule), Rejection::None);       // judged on vc_end
  m.max_abs_error_without_offset_m = 0.006;
  EXPECT_EQ(judge(control::MethodKind::Sqp, rule), Rejection::Error);
  m.max_abs_error_without_offset_m = 0.001;
  m.status_counts[static_cast<std::size_t>(control::StepStatus::Fallback)] = 1;
  EXPECT_EQ(judge(control::MethodKind::Sqp, rule), Rejection::Steps);
  m.status_counts[static_cast<std::size_t>(control::StepStatus::Fallback)] = 0;
  m.status_counts[static_cast<std::size_t>(control::StepStatus::MaxIterations)] = 3;  // a best iterate: accepted
  EXPECT_EQ(judge(control::MethodKind::Sqp, rule), Rejection::None);
  m.max_abs_error_without_offset_m = std::nan("");
  EXPECT_EQ(judge(control::MethodKind::Sqp, rule), Rejection::Error);
}

// The thesis rule on a synthetic log: an error spike in the start-up and one at the end, a constraint excursion in
// the middle, infeasible steps. Its window maxima against a brute-force scan with the window written out by hand.
TEST(Feasibility, TheThesisRuleJudgesOnlyItsWindowAndNotTheStatuses) {
  const int rows = 201;  // t = 0, 0.05, ..., 10 s
  sim::Log log(rows, 1, 1);
  log.t_s = Eigen::VectorXd::LinSpaced(rows, 0.0, 10.0);
  log.e_m = Eigen::Matrix3Xd::Constant(3, rows, 0.001);
  log.d_m = Eigen::Matrix3Xd::Constant(3, rows, 0.0005);  // |e + d| = 1.5 mm everywhere but the spikes
  log.vc_plant = Eigen::MatrixXd::Constant(1, rows, 0.002);
  log.vd = Eigen::MatrixXd::Constant(1, rows, 0.001);  // |vc_plant - vd| = 1 mm/s everywhere but the excursion
  log.e_m(1, 40) = 0.02;                               // t = 2 s: in the start-up
  log.e_m(2, 195) = -0.03;                             // t = 9.75 s: in the last second
  log.vc_plant(0, 100) = 0.011;                        // t = 5 s: 10 mm/s, inside the window [5, 9] s
  double brute_e = 0.0, brute_v = 0.0;
  int brute_rows = 0;
  for (int k = 0; k < rows; ++k) {
    const double t = 0.05 * k;
    if (t < 5.0 - 1e-12 || t > 9.0 + 1e-12) continue;
    ++brute_rows;
    for (int a = 0; a < 3; ++a) brute_e = std::max(brute_e, std::abs(log.e_m(a, k) + log.d_m(a, k)));
    brute_v = std::max(brute_v, std::abs(log.vc_plant(0, k) - log.vd(0, k)));
  }
  const analysis::WindowMaxima w = analysis::window_maxima(log, 5.0, 1.0);
  EXPECT_EQ(w.rows, brute_rows);
  EXPECT_EQ(w.error_without_offset_m, brute_e);
  EXPECT_EQ(w.vc_plant_error, brute_v);
  EXPECT_NEAR(w.vc_plant_error, 0.010, 1e-15);
  EXPECT_NEAR(w.error_without_offset_m, 0.0015, 1e-15);  // both spikes are outside

  analysis::Metrics m;  // the whole-run metrics of the same run: the strict rule sees the spikes and the statuses
  m.status_counts[static_cast<std::size_t>(control::StepStatus::Infeasible)] = 7;
  m.max_abs_error_without_offset_m = 0.0295;
  analysis::FeasibilityRule thesis;
  thesis.kind = analysis::FeasibilityKind::Thesis;
  thesis.max_abs_vc_error = 0.005;
  EXPECT_EQ(analysis::judge(m, w, control::MethodKind::Sqp, thesis), analysis::Rejection::Constraint);
  thesis.max_abs_vc_error = 0.02;
  EXPECT_EQ(analysis::judge(m, w, control::MethodKind::Sqp, thesis), analysis::Rejection::None);
  thesis.max_abs_error_m = 0.001;
  EXPECT_EQ(analysis::judge(m, w, control::MethodKind::Sqp, thesis), analysis::Rejection::Error);
  EXPECT_EQ(analysis::judge(m, w, control::MethodKind::Sqp, analysis::FeasibilityRule{}), analysis::Rejection::Steps);
  // A window that starts at 0 takes the start-up spike in.
  EXPECT_NEAR(analysis::window_maxima(log, 0.0, 1.0).error_without_offset_m, 0.0205, 1e-15);
}

// u = M^+ [K e + p_d'; v_d] + k P (c_b g_b / |g_b| + c_r g_r / |g_r|), P the projector onto null(M), g the exact
// gradients of w_b and w_r; (c_b, c_r) = (1 - alpha, alpha) for SQP blocks, (k_b, k_r) / 1000 for KC blocks.
class WeightedNullSpace final : public control::Controller {
 public:
  WeightedNullSpace(const task::TrackingProblem& p, double c_b, double c_r)
      : p_(p), c_b_(c_b), c_r_(c_r), kin_(*p.robot), cj_(*p.robot, p.tip, p.constraints.front(), true) {}
  std::string name() const override { return "weighted_null_space"; }
  void step(const Eigen::Ref<const Eigen::VectorXd>& theta, double t, const Eigen::Ref<const Eigen::VectorXd>&,
            control::Command& command) noexcept override {
    const int n = p_.dof();
    kinematics::compute_forward(*p_.robot, theta, kin_);
    cj_.compute(kin_, true);
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(4, n);
    M.topRows(3) = cj_.tip_jacobian().topRows(3);
    M.block(3, 0, 1, cj_.b()) = cj_.constraint_rows();
    Eigen::Vector3d pd, pd_dot;
    p_.trajectory->evaluate(t, pd, pd_dot);
    Eigen::Vector4d rhs;
    rhs.head<3>() = 2.5 * (pd - kinematics::point_position_m(kin_, p_.tip)) + pd_dot;
    rhs[3] = 0.0;
    const Eigen::MatrixXd pinv = M.transpose() * (M * M.transpose()).inverse();
    const Eigen::VectorXd z = c_b_ * cj_.grad_w_b() / (cj_.grad_w_b().norm() + 1e-300) +
                              c_r_ * cj_.grad_w_r() / (cj_.grad_w_r().norm() + 1e-300);
    command.u = pinv * rhs + 0.3 * (z - pinv * (M * z));
    command.info = {};
    command.info.guard_clipped = control::guard_command(p_.robot->limits(), theta, p_.period_s, command.u);
  }

 private:
  const task::TrackingProblem& p_;
  double c_b_, c_r_;
  kinematics::Workspace kin_;
  manipulability::ConstrainedJacobian cj_;
};

sim::ControllerFactory test_factory() {
  return [](const task::TrackingProblem& p, const control::MethodSpec& m) -> std::unique_ptr<control::Controller> {
    if (m.kind == control::MethodKind::Sqp) {
      if (m.sqp.alpha == 0.123) throw Error({"", 0, "methods." + m.label}, "refused for the test");
      return std::make_unique<WeightedNullSpace>(p, 1.0 - m.sqp.alpha, m.sqp.alpha);
    }
    return std::make_unique<WeightedNullSpace>(p, m.kc.k_b / 1000.0, m.kc.k_r / 1000.0);
  };
}

// Thesis 4.5 in code: Baxter, Table 4.2, eq 4.9, the plane constraint of eq 4.10 at L_c = 50 mm past F_4.
io::Scenario thesis_scenario(double duration_s) {
  io::Scenario s;
  s.source = "test";
  s.name = "sweep_test";
  s.problem.robot = std::make_shared<const model::Robot>(test::baxter_thesis());
  s.problem.tip = test::tip_point(*s.problem.robot);
  s.start_q.resize(7);
  s.start_q << pi / 6, -pi / 6, pi / 3, pi / 4, -pi / 3, pi / 4, 0.0;
  kinematics::Workspace ws(*s.problem.robot);
  kinematics::compute_forward(*s.problem.robot, s.start_q, ws);
  s.problem.trajectory = std::make_shared<task::SinusoidTrajectory>(
      task::SinusoidTrajectory::thesis_4_9(kinematics::point_position_m(ws, s.problem.tip)));
  task::HolonomicConstraint c;
  c.name = "plane";
  c.point = s.problem.robot->point_on_frame("c", 4, Eigen::Vector3d(0.05, 0, 0));
  c.D = Eigen::MatrixXd::Zero(1, 6);
  c.D(0, 0) = 1.0;
  c.vd = task::ConstraintVelocity::zero(1);
  s.problem.constraints.push_back(c);
  s.problem.period_s = 0.05;
  s.duration_s = duration_s;
  return s;
}

std::vector<control::MethodSpec> sweep_jobs(const std::vector<double>& alpha) {
  control::MethodSpec sqp;
  sqp.label = "sqp";
  sqp.kind = control::MethodKind::Sqp;
  control::MethodSpec kc;
  kc.label = "kc";
  kc.kind = control::MethodKind::Kc;
  auto jobs = analysis::alpha_grid(sqp, alpha);
  const std::vector<double> kb{0, 250, 500, 1000}, kr{0, 500};
  const auto gains = analysis::gain_grid(kc, kb, kr);
  jobs.insert(jobs.end(), gains.begin(), gains.end());
  return jobs;
}

bool same_metrics(const analysis::Metrics& a, const analysis::Metrics& b) {
  return a.ise == b.ise && a.iae == b.iae && a.itae == b.itae && a.itse == b.itse && a.l2 == b.l2 && a.W_b == b.W_b &&
         a.W_r == b.W_r && a.vc.max_abs == b.vc.max_abs && a.vc_end.rms == b.vc_end.rms &&
         a.max_abs_error_m == b.max_abs_error_m &&
         a.max_abs_error_without_offset_m == b.max_abs_error_without_offset_m && a.status_counts == b.status_counts &&
         a.min_joint_margin_rad == b.min_joint_margin_rad;
}

TEST(Sweep, ResultsDoNotDependOnTheThreadCount) {
  const io::Scenario s = thesis_scenario(3.0);
  const auto jobs = sweep_jobs(analysis::parse_grid("0:0.1:1", "--alpha"));
  analysis::FeasibilityRule rule;
  int last = 0;
  std::mutex mutex;
  const auto one = analysis::run_sweep(s, jobs, 1, rule, test_factory(), [&](int done, int total) {
    std::lock_guard lock(mutex);
    EXPECT_EQ(total, static_cast<int>(jobs.size()));
    last = std::max(last, done);
  });
  EXPECT_EQ(last, static_cast<int>(jobs.size()));
  ASSERT_EQ(one.size(), jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    EXPECT_EQ(one[i].method.label, jobs[i].label);
    EXPECT_EQ(one[i].method.sqp.alpha, jobs[i].sqp.alpha);
    EXPECT_EQ(one[i].metrics.rows, 61);
  }
  // The weights really change the outcome (otherwise the Pareto test below would be vacuous).
  EXPECT_NE(one[0].metrics.W_r, one[10].metrics.W_r);
  for (const int threads : {2, 3, 64}) {
    const auto many = analysis::run_sweep(s, jobs, threads, rule, test_factory());
    ASSERT_EQ(many.size(), one.size());
    for (std::size_t i = 0; i < one.size(); ++i) {
      EXPECT_TRUE(same_metrics(one[i].metrics, many[i].metrics)) << "job " << i << " threads " << threads;
      EXPECT_EQ(one[i].rejection, many[i].rejection);
    }
  }
}

TEST(Sweep, AJobErrorIsRethrown) {
  const io::Scenario s = thesis_scenario(0.5);
  const auto jobs = sweep_jobs({0.5, 0.123, 0.6});
  EXPECT_THROW(analysis::run_sweep(s, jobs, 2, {}, test_factory()), Error);
}

// Brute force of eq 3.72 over the feasible rows of one label (or all).
std::vector<std::size_t> brute_front(const std::vector<analysis::SweepResult>& r, const std::string* label) {
  std::vector<std::size_t> out;
  auto in = [&](std::size_t i) { return r[i].feasible() && (!label || r[i].method.label == *label); };
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!in(i)) continue;
    bool dominated = false;
    for (std::size_t j = 0; j < r.size() && !dominated; ++j) {
      if (!in(j)) continue;
      const double bi = r[i].metrics.W_b, ri = r[i].metrics.W_r, bj = r[j].metrics.W_b, rj = r[j].metrics.W_r;
      dominated = bj >= bi && rj >= ri && (bj > bi || rj > ri);
    }
    if (!dominated) out.push_back(i);
  }
  return out;
}

std::vector<std::vector<std::string>> read_rows(const std::string& path, std::vector<std::string>& header) {
  std::ifstream in(path);
  std::string line;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::string cell;
    std::stringstream ss(s);
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    if (!s.empty() && s.back() == ',') out.emplace_back();
    return out;
  };
  std::getline(in, line);
  header = split(line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) rows.push_back(split(line));
  return rows;
}

TEST(Sweep, ParetoSetsEqualBruteForceAndTheCsvFilesAgree) {
  const io::Scenario s = thesis_scenario(4.0);
  const auto jobs = sweep_jobs(analysis::parse_grid("0:0.05:1", "--alpha"));
  analysis::FeasibilityRule rule;
  rule.max_abs_error_m = 0.002;
  auto results = analysis::run_sweep(s, jobs, 2, rule, test_factory());
  // Mark a few runs infeasible by hand, to see them excluded.
  for (std::size_t i = 0; i < results.size(); i += 4) results[i].rejection = analysis::Rejection::Error;
  // The weighted sums land on a trade-off curve; add feasible runs that are dominated, and an exact duplicate.
  for (const std::size_t i : {std::size_t{1}, std::size_t{2}, std::size_t{5}}) {
    analysis::SweepResult worse = results[i];
    worse.metrics.W_b *= 0.999;
    worse.metrics.W_r *= 0.999;
    worse.rejection = analysis::Rejection::None;
    results.push_back(worse);
  }
  results.push_back(results[2]);
  const auto front = analysis::pareto_by_label(results);
  const auto overall = analysis::pareto_overall(results);
  std::vector<std::size_t> expected;
  for (const std::string label : {"kc", "sqp"}) {
    const auto part = brute_front(results, &label);
    expected.insert(expected.end(), part.begin(), part.end());
  }
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(front, expected);
  EXPECT_EQ(overall, brute_front(results, nullptr));
  EXPECT_FALSE(front.empty());
  const auto feasible = std::count_if(results.begin(), results.end(), [](const auto& r) { return r.feasible(); });
  EXPECT_LT(static_cast<long>(front.size()), feasible);  // some runs are dominated: the filter did work

  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("holotrack_sweep_test_" + std::to_string(::getpid()));
  io::write_sweep_csv(results, (dir / "sweep.csv").string());
  io::write_pareto_csv(results, front, overall, (dir / "pareto.csv").string());
  std::vector<std::string> sweep_header, pareto_header;
  const auto sweep_rows = read_rows((dir / "sweep.csv").string(), sweep_header);
  const auto pareto_rows = read_rows((dir / "pareto.csv").string(), pareto_header);
  ASSERT_EQ(sweep_rows.size(), results.size());
  ASSERT_EQ(pareto_rows.size(), front.size());
  auto col = [](const std::vector<std::string>& h, const std::string& name) {
    return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
  };
  const std::size_t wb = col(sweep_header, "W_b"), wr = col(sweep_header, "W_r"), feas = col(sweep_header, "feasible"),
                    label = col(sweep_header, "label"), alpha = col(sweep_header, "alpha");
  ASSERT_LT(feas, sweep_header.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    ASSERT_EQ(sweep_rows[i].size(), sweep_header.size());
    EXPECT_EQ(std::strtod(sweep_rows[i][wb].c_str(), nullptr), results[i].metrics.W_b);  // %.17g round trip
    EXPECT_EQ(sweep_rows[i][feas], results[i].feasible() ? "1" : "0");
    EXPECT_EQ(sweep_rows[i][label], results[i].method.label);
    if (results[i].method.kind == control::MethodKind::Sqp)
      EXPECT_EQ(std::strtod(sweep_rows[i][alpha].c_str(), nullptr), results[i].method.sqp.alpha);
    else
      EXPECT_EQ(sweep_rows[i][alpha], "");
  }
  // pareto.csv is the brute-force front of sweep.csv's own rows, per label.
  std::vector<std::vector<std::string>> expected_rows;
  for (const std::string lab : {"kc", "sqp"})
    for (std::size_t i = 0; i < sweep_rows.size(); ++i) {
      const auto& r = sweep_rows[i];
      if (r[label] != lab || r[feas] != "1") continue;
      bool dominated = false;
      for (const auto& q : sweep_rows) {
        if (q[label] != lab || q[feas] != "1") continue;
        const double bi = std::strtod(r[wb].c_str(), nullptr), ri = std::strtod(r[wr].c_str(), nullptr);
        const double bj = std::strtod(q[wb].c_str(), nullptr), rj = std::strtod(q[wr].c_str(), nullptr);
        dominated = dominated || (bj >= bi && rj >= ri && (bj > bi || rj > ri));
      }
      if (!dominated) expected_rows.push_back(r);
    }
  std::vector<std::vector<std::string>> got;
  for (auto r : pareto_rows) {
    r.pop_back();  // pareto_overall
    got.push_back(r);
  }
  auto by_text = [](const std::vector<std::string>& a, const std::vector<std::string>& b) { return a < b; };
  std::sort(got.begin(), got.end(), by_text);
  std::sort(expected_rows.begin(), expected_rows.end(), by_text);
  EXPECT_EQ(got, expected_rows);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace holotrack
