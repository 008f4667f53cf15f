// The manipulability-index terms of the SQP objective (control/index_objectives.hpp) inside the horizon program:
// each term's value is -index with the index from the allocating implementation of indexes.hpp, its gradient in
// theta matches central differences of the stage objective, and the settings refuse what the terms cannot use.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "holotrack/control/horizon_problem.hpp"
#include "holotrack/error.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/indexes.hpp"
#include "support/thesis_problem.hpp"

namespace holotrack {
namespace {

constexpr int kFailedJoint = 4;  // right_w0

struct Term {
  std::string name;
  control::SqpObjectiveWeights weights;
};

std::vector<Term> terms() {
  std::vector<Term> out;
  const auto add = [&](const std::string& name, double control::SqpObjectiveWeights::*field) {
    control::SqpObjectiveWeights w;
    w.thesis = 0.0;
    w.*field = 1.0;
    w.failed_joints = {kFailedJoint};
    w.avoidance_link = "right_lower_elbow";
    w.avoidance_offset_m = Eigen::Vector3d(0.05, 0.0, 0.0);
    out.push_back({name, w});
  };
  add("min_semi_axis", &control::SqpObjectiveWeights::min_semi_axis);
  add("inverse_condition", &control::SqpObjectiveWeights::inverse_condition);
  add("polytope_volume", &control::SqpObjectiveWeights::polytope_volume);
  add("extended_manipulability", &control::SqpObjectiveWeights::extended_manipulability);
  add("null_space_manipulability", &control::SqpObjectiveWeights::null_space_manipulability);
  add("avoidance", &control::SqpObjectiveWeights::avoidance);
  return out;
}

control::SqpSettings settings(const control::SqpObjectiveWeights& w) {
  control::SqpSettings s;
  s.objective = w;
  return s;
}

// The index of a term by indexes.hpp at theta (allocating, SVD or Qhull based).
double reference_index(const std::string& name, const task::TrackingProblem& p, const Eigen::VectorXd& theta) {
  const model::Robot& robot = *p.robot;
  kinematics::Workspace ws(robot);
  kinematics::compute_forward(robot, theta, ws);
  kinematics::Matrix6X J(6, robot.dof()), JA(6, robot.dof());
  kinematics::point_jacobian(robot, ws, p.tip, J);
  const Eigen::MatrixXd Jp = J.topRows<3>();
  const auto& l = robot.limits();
  if (name == "min_semi_axis") return manipulability::velocity_ellipsoid(Jp).semi_axes[2];
  if (name == "inverse_condition") {
    const Eigen::VectorXd s = manipulability::velocity_ellipsoid(Jp).semi_axes;
    return s[2] / s[0];
  }
  if (name == "polytope_volume") return manipulability::velocity_polytope_volume(Jp, l.velocity_max);
  if (name == "extended_manipulability")
    return manipulability::extended_manipulability(Jp, theta, Eigen::VectorXd::Zero(robot.dof()), l.position_lower,
                                                   l.position_upper);
  if (name == "null_space_manipulability") {
    const int failed[] = {kFailedJoint};
    return manipulability::null_space_manipulability(Jp, failed);
  }
  const model::PointOnLink a = robot.point_on_link("a", "right_lower_elbow", Eigen::Vector3d(0.05, 0.0, 0.0));
  kinematics::point_jacobian(robot, ws, a, JA);
  return manipulability::avoidance_matrix(JA.topRows<3>(), Jp).squaredNorm();
}

TEST(IndexObjectives, EachTermIsMinusItsIndex) {
  const auto problem = test::thesis_4_5_problem(0.05, true);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-0.3, 0.3);
  for (const auto& t : terms()) {
    SCOPED_TRACE(t.name);
    control::HorizonProblem nlp(problem, settings(t.weights));
    for (int d = 0; d < 20; ++d) {
      Eigen::VectorXd theta = test::table_4_2_start(), u = Eigen::VectorXd::Zero(7), gt(7), gu(7);
      for (int i = 0; i < 7; ++i) theta[i] += uniform(rng);
      const double reference = reference_index(t.name, problem, theta);
      // The two computations differ by rounding only (SVD/Qhull vs closed forms): 1e-10 of the index.
      EXPECT_NEAR(nlp.stage_objective(theta, u, gt, gu), -reference, 1e-10 * std::abs(reference));
      EXPECT_EQ(gu.norm(), 0.0);  // a function of the angles only
    }
  }
}

// Central differences of the stage objective in theta. h = 1e-6: truncation (h^2 / 6) |f'''| ~ 1e-13 (third
// derivatives of order 1-100 here), rounding ~ eps |f| / h ~ 2e-10 |f| (the polytope volume is ~100 (m/s)^3, the
// others <= 1); the bound 1e-8 max(1, |f|) + 1e-6 |fd| covers both with a margin >= 10.
TEST(IndexObjectives, EachTermHasItsExactGradient) {
  const auto problem = test::thesis_4_5_problem(0.05, true);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> uniform(-0.3, 0.3);
  for (const auto& t : terms()) {
    SCOPED_TRACE(t.name);
    control::HorizonProblem nlp(problem, settings(t.weights));
    double worst = 0.0;
    for (int d = 0; d < 20; ++d) {
      Eigen::VectorXd theta = test::table_4_2_start(), u(7), gt(7), gu(7), a(7), b(7);
      for (int i = 0; i < 7; ++i) theta[i] += uniform(rng), u[i] = uniform(rng);
      const double f = nlp.stage_objective(theta, u, gt, gu);
      const double h = 1e-6, floor = 1e-8 * std::max(1.0, std::abs(f));
      for (int j = 0; j < 7; ++j) {
        Eigen::VectorXd tp = theta, tm = theta;
        tp[j] += h, tm[j] -= h;
        const double fd = (nlp.stage_objective(tp, u, a, b) - nlp.stage_objective(tm, u, a, b)) / (2 * h);
        EXPECT_NEAR(gt[j], fd, floor + 1e-6 * std::abs(fd)) << "theta " << j << ", f = " << f;
        worst = std::max(worst, std::abs(gt[j] - fd) / std::max({1.0, std::abs(fd), std::abs(f)}));
      }
    }
    std::printf("%-26s worst FD error %.2e\n", t.name.c_str(), worst);
  }
}

// Every index term at once in a 3-stage plan: the gradient of F(U) (the suffix sums over the stages) against central
// differences along every variable, with the tolerance of the stage test (|F| ~ 500: the polytope volumes).
TEST(IndexObjectives, HorizonGradientWithEveryTermMatchesCentralDifferences) {
  const auto problem = test::thesis_4_5_problem(0.05, true);
  control::SqpObjectiveWeights w = terms().front().weights;
  w.min_semi_axis = w.inverse_condition = w.polytope_volume = w.extended_manipulability = 1.0;
  w.null_space_manipulability = w.avoidance = 1.0;
  auto s = settings(w);
  s.horizon = 3;
  control::HorizonProblem nlp(problem, s);
  const int nv = nlp.variables(), ne = nlp.equalities();
  Eigen::VectorXd lower(nv), upper(nv), grad(nv), c(ne), gp(nv), cp(ne);
  Eigen::MatrixXd J(ne, nv), Jp(ne, nv);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uniform(-0.4, 0.4);
  nlp.set_step(test::table_4_2_start(), 0.7, Eigen::VectorXd::Zero(7), lower, upper);
  Eigen::VectorXd U(nv);
  for (int i = 0; i < nv; ++i) U[i] = uniform(rng);
  const double f = nlp.evaluate(U, grad, c, J);
  const double h = 1e-6, floor = 1e-8 * std::max(1.0, std::abs(f));
  for (int j = 0; j < nv; ++j) {
    Eigen::VectorXd Up = U, Um = U;
    Up[j] += h, Um[j] -= h;
    const double fd = (nlp.evaluate(Up, gp, cp, Jp) - nlp.evaluate(Um, gp, cp, Jp)) / (2 * h);
    EXPECT_NEAR(grad[j], fd, floor + 1e-6 * std::abs(fd)) << "variable " << j << ", F = " << f;
  }
}

TEST(IndexObjectives, SettingsNameTheKeyTheyRefuse) {
  const auto message = [](const control::SqpSettings& s) {
    try {
      s.validate("file.yaml", "methods.sqp");
    } catch (const Error& e) {
      return std::string(e.where().key) + ": " + e.what();
    }
    return std::string("accepted");
  };
  control::SqpSettings s;
  s.objective.polytope_volume = -1.0;
  EXPECT_NE(message(s).find("methods.sqp.objective.polytope_volume"), std::string::npos) << message(s);
  s = {};
  s.objective.null_space_manipulability = 1.0;
  EXPECT_NE(message(s).find("methods.sqp.objective.failed_joints"), std::string::npos) << message(s);
  s.objective.failed_joints = {2, 2};
  EXPECT_NE(message(s).find("distinct"), std::string::npos) << message(s);
  s = {};
  s.objective.avoidance = 1.0;
  EXPECT_NE(message(s).find("methods.sqp.objective.avoidance_point"), std::string::npos) << message(s);
  s.objective.avoidance_link = "right_lower_elbow";
  EXPECT_EQ(message(s), "accepted");
  s.objective.inverse_condition = NAN;
  EXPECT_NE(message(s).find("methods.sqp.objective.inverse_condition"), std::string::npos) << message(s);
  // An avoidance link that is not on the chain, a failed joint out of range: refused when the program is built.
  const auto problem = test::thesis_4_5_problem(0.05, true);
  control::SqpSettings bad;
  bad.objective.avoidance = 1.0;
  bad.objective.avoidance_link = "no_such_link";
  EXPECT_THROW(control::HorizonProblem(problem, bad), Error);
  bad = {};
  bad.objective.null_space_manipulability = 1.0;
  bad.objective.failed_joints = {7};
  EXPECT_THROW(control::HorizonProblem(problem, bad), Error);
}

}  // namespace
}  // namespace holotrack
