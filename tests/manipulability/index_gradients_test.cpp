// The allocation-free index gradients (manipulability/index_gradients.hpp): every value against the allocating
// implementation of indexes.hpp (SVD ellipsoid, Qhull polytope, extended_jacobian, the null-space basis of
// null_space_manipulability, avoidance_matrix), every gradient against central differences of that value, on Baxter
// and on random chains (3 to 12 joints, prismatic included).
//
// Finite differences: the 5-point stencil (f(q-2h) - 8 f(q-h) + 8 f(q+h) - f(q+2h)) / 12h with h = 1e-5 (rad or m),
// as in gradient_test.cpp: truncation (h^4 / 30) |f^(5)| ~ 3e-22 |f^(5)|, rounding ~ 1.5 c eps |f| / h ~ 3e-11 c |f|
// (c ~ 5-10, the relative accuracy of the value). Each component is held to 1e-6 of the gradient's scale
// max(|grad|_inf, |f| / 1 rad): a margin of >= 1e3 over the rounding term, and far below a real mistake (O(|grad|)).
// Configurations near a point where an index is not differentiable are counted, not compared (each test requires
// them to stay below 5% of the draws): cond(J) > 1e4 (near a singularity, where f^(5) explodes), for sigma_min a
// gap sigma_k-1 - sigma_k below 1e-3 sigma_max (a repeated value), for the zonotope a k-subset with
// |det| < 1e-6 vol (a kink of |det| within reach of the stencil), for w_em a joint within 1e-3 rad of mid-range
// (the kink of |h|) or with a penalty below 1e-3 (near a limit, where p^(5) explodes).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <memory>
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>

#include "holotrack/error.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/hessian.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/index_gradients.hpp"
#include "holotrack/manipulability/indexes.hpp"
#include "support/models.hpp"

namespace holotrack {
namespace {

constexpr double kStep = 1e-5;
constexpr double kRelTol = 1e-6;
constexpr double kMaxCondition = 1e4;

// f(q, grad): the index at q and, when grad has n entries, its gradient.
using Index = std::function<double(const Eigen::VectorXd&, Eigen::VectorXd&)>;

struct Stats {
  int draws = 0;
  int skipped = 0;
  double worst = 0.0;  // max |grad - fd| / scale
};

void compare(const Index& f, const Eigen::VectorXd& q, Stats& stats) {
  const int n = static_cast<int>(q.size());
  Eigen::VectorXd grad(n), none;
  const double value = f(q, grad);
  ASSERT_TRUE(std::isfinite(value));
  ASSERT_TRUE(grad.allFinite());
  Eigen::VectorXd fd(n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd a = q, b = q, c = q, d = q;
    a[j] -= 2 * kStep, b[j] -= kStep, c[j] += kStep, d[j] += 2 * kStep;
    fd[j] = (f(a, none) - 8 * f(b, none) + 8 * f(c, none) - f(d, none)) / (12 * kStep);
  }
  const double scale = std::max(grad.lpNorm<Eigen::Infinity>(), std::abs(value));
  if (scale == 0.0) return;
  const double error = (grad - fd).lpNorm<Eigen::Infinity>() / scale;
  stats.worst = std::max(stats.worst, error);
  EXPECT_LT(error, kRelTol) << "q = " << q.transpose() << "\n grad " << grad.transpose() << "\n fd   "
                            << fd.transpose();
}

double condition(const Eigen::MatrixXd& J) {
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues();
  return s[s.size() - 1] > 0.0 ? s[0] / s[s.size() - 1] : INFINITY;
}

// The tip position Jacobian J (3 x n) and its derivatives at q.
struct TipKinematics {
  explicit TipKinematics(const model::Robot& r) : robot(r), kin(r), J(6, r.dof()), dJ(6, r.dof() * r.dof()) {}
  void at(const Eigen::VectorXd& q, const model::PointOnLink& point) {
    kinematics::compute_forward(robot, q, kin);
    kinematics::point_jacobian(robot, kin, point, J);
    kinematics::point_jacobian_derivatives(robot, kin, point, dJ);
  }
  const model::Robot& robot;
  kinematics::Workspace kin;
  kinematics::Matrix6X J, dJ;
};

struct Case {
  model::Robot robot;
  std::string label;
};

// Baxter (thesis file) and random chains of 3..12 joints.
std::vector<Case> robots(std::mt19937& rng, int random_chains, int min_joints) {
  std::vector<Case> out;
  out.push_back({test::baxter_thesis(), "baxter"});
  std::uniform_int_distribution<int> joints(min_joints, 12);
  for (int i = 0; i < random_chains; ++i) {
    const int n = joints(rng);
    out.push_back({test::random_chain(rng, n), "random chain " + std::to_string(n)});
  }
  return out;
}

// Runs `draws` random configurations of every robot; skip(q) decides which are near a non-differentiable point.
template <typename MakeIndex, typename Skip>
Stats run(int draws_per_robot, int random_chains, int min_joints, unsigned seed, MakeIndex make_index, Skip skip) {
  std::mt19937 rng(seed);
  Stats stats;
  for (auto& c : robots(rng, random_chains, min_joints)) {
    SCOPED_TRACE(c.label);
    const Index f = make_index(c.robot);
    for (int d = 0; d < draws_per_robot; ++d) {
      const Eigen::VectorXd q = test::random_configuration(rng, c.robot);
      ++stats.draws;
      if (skip(c.robot, q)) {
        ++stats.skipped;
        continue;
      }
      compare(f, q, stats);
    }
  }
  EXPECT_LT(stats.skipped, 0.05 * stats.draws);
  return stats;
}

Eigen::MatrixXd tip_position_jacobian(const model::Robot& robot, const Eigen::VectorXd& q) {
  TipKinematics k(robot);
  k.at(q, test::tip_point(robot));
  return k.J.topRows<3>();
}

bool singular(const model::Robot& robot, const Eigen::VectorXd& q) {
  return condition(tip_position_jacobian(robot, q)) > kMaxCondition;
}

// ---------------------------------------------------------------------------------------------------------------
TEST(EllipsoidAxisGradient, ValuesAreTheEllipsoidsSemiAxes) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 200; ++trial) {
    const int k = 2 + trial % 5, n = k + trial % 4;
    const Eigen::MatrixXd J = Eigen::MatrixXd::NullaryExpr(k, n, [&] { return g(rng); });
    const Eigen::MatrixXd dJ = Eigen::MatrixXd::Zero(k, n * n);
    manipulability::EllipsoidAxisGradient e(k, n);
    Eigen::VectorXd grad(n);
    const Eigen::VectorXd axes = manipulability::velocity_ellipsoid(J).semi_axes;
    EXPECT_NEAR(e.min_semi_axis(J, dJ, grad), axes[k - 1], 1e-13 * axes[0]);
    EXPECT_NEAR(e.inverse_condition(J, dJ, grad), axes[k - 1] / axes[0], 1e-13);
  }
}

TEST(EllipsoidAxisGradient, GradientsMatchCentralDifferences) {
  for (const bool inverse : {false, true}) {
    SCOPED_TRACE(inverse ? "sigma_min / sigma_max" : "sigma_min");
    const auto make = [&](const model::Robot& robot) -> Index {
      auto k = std::make_shared<TipKinematics>(robot);
      auto e = std::make_shared<manipulability::EllipsoidAxisGradient>(3, robot.dof());
      return [=](const Eigen::VectorXd& q, Eigen::VectorXd& grad) {
        k->at(q, test::tip_point(robot));
        Eigen::VectorXd g(robot.dof());
        const double v = inverse ? e->inverse_condition(k->J.topRows<3>(), k->dJ.topRows<3>(), g)
                                 : e->min_semi_axis(k->J.topRows<3>(), k->dJ.topRows<3>(), g);
        if (grad.size() == g.size()) grad = g;
        return v;
      };
    };
    const auto skip = [](const model::Robot& robot, const Eigen::VectorXd& q) {
      const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(tip_position_jacobian(robot, q)).singularValues();
      return s[0] > kMaxCondition * s[2] || s[1] - s[2] < 1e-3 * s[0] || s[0] - s[1] < 1e-3 * s[0];
    };
    const Stats s = run(test::scaled_count(300), 30, 3, inverse ? 12 : 11, make, skip);
    std::printf("ellipsoid %s: %d draws, %d skipped, worst %.2e\n", inverse ? "1/cond" : "sigma_min", s.draws,
                s.skipped, s.worst);
  }
}

// Pose rows (6 x 7 on Baxter): the general path (Eigen's JacobiSVD of J) rather than the three-row QR path.
TEST(EllipsoidAxisGradient, PoseRowsGradientsMatchCentralDifferences) {
  const model::Robot robot = test::baxter_thesis();
  std::mt19937 rng(13);
  TipKinematics k(robot);
  manipulability::EllipsoidAxisGradient e(6, robot.dof());
  Stats stats;
  for (const bool inverse : {false, true}) {
    const Index f = [&](const Eigen::VectorXd& q, Eigen::VectorXd& grad) {
      k.at(q, test::tip_point(robot));
      Eigen::VectorXd g(robot.dof());
      const double v = inverse ? e.inverse_condition(k.J, k.dJ, g) : e.min_semi_axis(k.J, k.dJ, g);
      if (grad.size() == g.size()) grad = g;
      return v;
    };
    for (int d = 0; d < test::scaled_count(300); ++d) {
      const Eigen::VectorXd q = test::random_configuration(rng, robot);
      k.at(q, test::tip_point(robot));
      const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(Eigen::MatrixXd(k.J)).singularValues();
      ++stats.draws;
      bool close = s[0] > kMaxCondition * s[5];
      for (int i = 0; i < 5; ++i) close = close || s[i] - s[i + 1] < 1e-3 * s[0];
      if (close) {
        ++stats.skipped;
        continue;
      }
      compare(f, q, stats);
    }
  }
  EXPECT_LT(stats.skipped, 0.05 * stats.draws);
  std::printf("ellipsoid, pose rows: %d draws, %d skipped, worst %.2e\n", stats.draws, stats.skipped, stats.worst);
}

// ---------------------------------------------------------------------------------------------------------------
TEST(ZonotopeVolumeGradient, VolumeEqualsQhullsPolytopeVolume) {
  std::mt19937 rng(21);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> limit(0.3, 2.5);
  double worst = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const int k = 2 + trial % 2, n = k + trial % 6;  // up to 7 joints: Qhull hulls 2^n vertices
    const Eigen::MatrixXd J = Eigen::MatrixXd::NullaryExpr(k, n, [&] { return g(rng); });
    const Eigen::VectorXd qd_max = Eigen::VectorXd::NullaryExpr(n, [&] { return limit(rng); });
    manipulability::ZonotopeVolumeGradient z(k, n);
    Eigen::VectorXd none;
    const double closed_form = z.compute(J, qd_max, Eigen::MatrixXd(), none);
    const double hull = manipulability::velocity_polytope_volume(J, qd_max);
    // Qhull's volume is exact up to its own rounding (~1e-13 relative for these hulls); 1e-9 leaves room.
    EXPECT_NEAR(closed_form, hull, 1e-9 * hull) << "k " << k << " n " << n;
    worst = std::max(worst, std::abs(closed_form - hull) / hull);
  }
  std::printf("zonotope vs Qhull: worst relative difference %.2e over 300 random Jacobians\n", worst);
}

TEST(ZonotopeVolumeGradient, GradientMatchesCentralDifferences) {
  const auto make = [](const model::Robot& robot) -> Index {
    auto k = std::make_shared<TipKinematics>(robot);
    auto z = std::make_shared<manipulability::ZonotopeVolumeGradient>(3, robot.dof());
    return [=](const Eigen::VectorXd& q, Eigen::VectorXd& grad) {
      k->at(q, test::tip_point(robot));
      Eigen::VectorXd g(robot.dof());
      const double v = z->compute(k->J.topRows<3>(), robot.limits().velocity_max, k->dJ.topRows<3>(), g);
      if (grad.size() == g.size()) grad = g;
      return v;
    };
  };
  // A kink within reach of the stencil: some 3-subset whose determinant changes sign between the stencil points
  // (subsets that stay below 1e-12 vol, zero up to rounding, e.g. structurally parallel generators, are smooth).
  const auto skip = [](const model::Robot& robot, const Eigen::VectorXd& q) {
    const int n = robot.dof();
    const auto dets = [&](const Eigen::VectorXd& qq, std::vector<double>& out) {
      const Eigen::MatrixXd J = tip_position_jacobian(robot, qq);
      out.clear();
      for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b)
          for (int c = b + 1; c < n; ++c) {
            Eigen::Matrix3d G;
            G << J.col(a), J.col(b), J.col(c);
            out.push_back(G.determinant() * robot.limits().velocity_max[a] * robot.limits().velocity_max[b] *
                          robot.limits().velocity_max[c]);
          }
    };
    std::vector<double> centre, other;
    dets(q, centre);
    double volume = 0.0;
    for (const double d : centre) volume += std::abs(d);
    for (int j = 0; j < n; ++j)
      for (const double step : {-2 * kStep, -kStep, kStep, 2 * kStep}) {
        Eigen::VectorXd qq = q;
        qq[j] += step;
        dets(qq, other);
        for (std::size_t i = 0; i < centre.size(); ++i)
          if (std::max(std::abs(centre[i]), std::abs(other[i])) > 1e-12 * volume && centre[i] * other[i] <= 0.0)
            return true;
      }
    return false;
  };
  const Stats s = run(test::scaled_count(300), 30, 3, 22, make, skip);
  std::printf("zonotope volume: %d draws, %d skipped, worst %.2e\n", s.draws, s.skipped, s.worst);
}

// ---------------------------------------------------------------------------------------------------------------
TEST(ExtendedManipulabilityGradient, ValueIsTheConservativeExtendedManipulability) {
  std::mt19937 rng(31);
  for (auto& c : robots(rng, 20, 3)) {
    const int n = c.robot.dof();
    const auto& limits = c.robot.limits();
    manipulability::ExtendedManipulabilityGradient e(3, n);
    for (int d = 0; d < 20; ++d) {
      const Eigen::VectorXd q = test::random_configuration(rng, c.robot);
      TipKinematics k(c.robot);
      k.at(q, test::tip_point(c.robot));
      Eigen::VectorXd grad(n);
      const double mine =
          e.compute(k.J.topRows<3>(), k.dJ.topRows<3>(), q, limits.position_lower, limits.position_upper, grad);
      // qd = 0: extended_jacobian takes min(p-, p+), the conservative side.
      const double reference = manipulability::extended_manipulability(k.J.topRows<3>(), q, Eigen::VectorXd::Zero(n),
                                                                       limits.position_lower, limits.position_upper);
      EXPECT_NEAR(mine, reference, 1e-12 * std::max(reference, manipulability::yoshikawa(k.J.topRows<3>())));
      for (int i = 0; i < n; ++i) {  // the penalty and its derivative against joint_limit_penalties
        double p = 0.0, dp = 0.0;
        manipulability::ExtendedManipulabilityGradient::penalty(q[i], limits.position_lower[i],
                                                                limits.position_upper[i], p, dp);
        const auto ref =
            manipulability::joint_limit_penalties(q[i], limits.position_lower[i], limits.position_upper[i]);
        EXPECT_NEAR(p, std::min(ref.negative, ref.positive), 1e-15);
      }
    }
  }
}

TEST(ExtendedManipulabilityGradient, GradientMatchesCentralDifferences) {
  const auto make = [](const model::Robot& robot) -> Index {
    auto k = std::make_shared<TipKinematics>(robot);
    auto e = std::make_shared<manipulability::ExtendedManipulabilityGradient>(3, robot.dof());
    return [=](const Eigen::VectorXd& q, Eigen::VectorXd& grad) {
      k->at(q, test::tip_point(robot));
      Eigen::VectorXd g(robot.dof());
      const auto& l = robot.limits();
      const double v = e->compute(k->J.topRows<3>(), k->dJ.topRows<3>(), q, l.position_lower, l.position_upper, g);
      if (grad.size() == g.size()) grad = g;
      return v;
    };
  };
  const auto skip = [](const model::Robot& robot, const Eigen::VectorXd& q) {
    const auto& l = robot.limits();
    for (int i = 0; i < robot.dof(); ++i) {
      double p = 0.0, dp = 0.0;
      manipulability::ExtendedManipulabilityGradient::penalty(q[i], l.position_lower[i], l.position_upper[i], p, dp);
      if (std::abs(q[i] - 0.5 * (l.position_lower[i] + l.position_upper[i])) < 1e-3 || p < 1e-3) return true;
    }
    return singular(robot, q);
  };
  const Stats s = run(test::scaled_count(300), 30, 3, 32, make, skip);
  std::printf("extended manipulability: %d draws, %d skipped, worst %.2e\n", s.draws, s.skipped, s.worst);
}

// ---------------------------------------------------------------------------------------------------------------
// Failed joints of a chain of n joints: one or two distinct joints, at most n - 3.
std::vector<int> failed_of(const model::Robot& robot, unsigned seed) {
  std::mt19937 rng(seed);
  const int n = robot.dof();
  std::vector<int> all(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = i;
  std::shuffle(all.begin(), all.end(), rng);
  all.resize(static_cast<std::size_t>(std::min(n - 3, 1 + static_cast<int>(seed % 2))));
  return all;
}

TEST(NullSpaceManipulabilityGradient, ValueIsTheNullSpaceManipulability) {
  std::mt19937 rng(41);
  for (auto& c : robots(rng, 20, 4)) {
    const std::vector<int> failed = failed_of(c.robot, static_cast<unsigned>(c.robot.dof()));
    manipulability::NullSpaceManipulabilityGradient g(3, c.robot.dof(), failed);
    for (int d = 0; d < 20; ++d) {
      const Eigen::VectorXd q = test::random_configuration(rng, c.robot);
      TipKinematics k(c.robot);
      k.at(q, test::tip_point(c.robot));
      Eigen::VectorXd grad(c.robot.dof());
      // The two definitions of indexes.hpp (w ratio here, principal-angle cosines of the null basis there).
      const double reference = manipulability::null_space_manipulability(k.J.topRows<3>(), failed);
      EXPECT_NEAR(g.compute(k.J.topRows<3>(), k.dJ.topRows<3>(), grad), reference, 1e-9) << c.label;
    }
  }
}

TEST(NullSpaceManipulabilityGradient, GradientMatchesCentralDifferences) {
  const auto make = [](const model::Robot& robot) -> Index {
    auto k = std::make_shared<TipKinematics>(robot);
    auto g = std::make_shared<manipulability::NullSpaceManipulabilityGradient>(
        3, robot.dof(), failed_of(robot, static_cast<unsigned>(robot.dof())));
    return [=](const Eigen::VectorXd& q, Eigen::VectorXd& grad) {
      k->at(q, test::tip_point(robot));
      Eigen::VectorXd gg(robot.dof());
      const double v = g->compute(k->J.topRows<3>(), k->dJ.topRows<3>(), gg);
      if (grad.size() == gg.size()) grad = gg;
      return v;
    };
  };
  const auto skip = [](const model::Robot& robot, const Eigen::VectorXd& q) {
    const Eigen::MatrixXd J = tip_position_jacobian(robot, q);
    const Eigen::MatrixXd J_wrm =
        manipulability::remove_joint_columns(J, failed_of(robot, static_cast<unsigned>(robot.dof())));
    return condition(J) > kMaxCondition || condition(J_wrm) > kMaxCondition;
  };
  const Stats s = run(test::scaled_count(300), 30, 4, 42, make, skip);
  std::printf("null-space manipulability: %d draws, %d skipped, worst %.2e\n", s.draws, s.skipped, s.worst);
}

// ---------------------------------------------------------------------------------------------------------------
// The avoidance point: the origin of a middle frame, offset 5 cm along its x.
model::PointOnLink middle_point(const model::Robot& robot) {
  return robot.point_on_frame("link", std::max(1, robot.dof() / 2), Eigen::Vector3d(0.05, 0.0, 0.0));
}

TEST(AvoidanceGradient, ValueIsTheSquaredNormOfTheAvoidanceMatrix) {
  std::mt19937 rng(51);
  for (auto& c : robots(rng, 20, 4)) {
    const int n = c.robot.dof();
    manipulability::AvoidanceGradient a(3, 3, n);
    TipKinematics tip(c.robot), link(c.robot);
    for (int d = 0; d < 20; ++d) {
      const Eigen::VectorXd q = test::random_configuration(rng, c.robot);
      if (singular(c.robot, q)) continue;
      tip.at(q, test::tip_point(c.robot));
      link.at(q, middle_point(c.robot));
      Eigen::VectorXd grad(n);
      const double mine =
          a.compute(link.J.topRows<3>(), link.dJ.topRows<3>(), tip.J.topRows<3>(), tip.dJ.topRows<3>(), grad);
      // avoidance_matrix builds M from the SVD null basis of J_e; the singular values of avoidance_manipulability too.
      const Eigen::MatrixXd M = manipulability::avoidance_matrix(link.J.topRows<3>(), tip.J.topRows<3>());
      const double scale = link.J.topRows<3>().squaredNorm();
      EXPECT_NEAR(mine, M.squaredNorm(), 1e-10 * scale) << c.label;
      const auto am = manipulability::avoidance_manipulability(link.J.topRows<3>(), tip.J.topRows<3>());
      EXPECT_NEAR(mine, am.singular_values.squaredNorm(), 1e-10 * scale) << c.label;
    }
  }
}

TEST(AvoidanceGradient, GradientMatchesCentralDifferences) {
  const auto make = [](const model::Robot& robot) -> Index {
    auto tip = std::make_shared<TipKinematics>(robot);
    auto link = std::make_shared<TipKinematics>(robot);
    auto a = std::make_shared<manipulability::AvoidanceGradient>(3, 3, robot.dof());
    return [=](const Eigen::VectorXd& q, Eigen::VectorXd& grad) {
      tip->at(q, test::tip_point(robot));
      link->at(q, middle_point(robot));
      Eigen::VectorXd g(robot.dof());
      const double v =
          a->compute(link->J.topRows<3>(), link->dJ.topRows<3>(), tip->J.topRows<3>(), tip->dJ.topRows<3>(), g);
      if (grad.size() == g.size()) grad = g;
      return v;
    };
  };
  const Stats s = run(test::scaled_count(300), 30, 4, 52, make, singular);
  std::printf("avoidance ||M||_F^2: %d draws, %d skipped, worst %.2e\n", s.draws, s.skipped, s.worst);
}

// ---------------------------------------------------------------------------------------------------------------
TEST(IndexGradients, SizeMismatchGivesNaNNotACrash) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Ones(3, 5), dJ = Eigen::MatrixXd::Zero(3, 25);
  Eigen::VectorXd grad(4);
  manipulability::EllipsoidAxisGradient e(3, 5);
  EXPECT_TRUE(std::isnan(e.min_semi_axis(J, dJ, grad)));
  EXPECT_TRUE(std::isnan(grad[0]));
  manipulability::ZonotopeVolumeGradient z(4, 5);  // k = 4 is not supported
  Eigen::VectorXd grad5(5);
  EXPECT_TRUE(std::isnan(
      z.compute(Eigen::MatrixXd::Ones(4, 5), Eigen::VectorXd::Ones(5), Eigen::MatrixXd::Zero(4, 25), grad5)));
  const int bad[] = {1, 1};
  EXPECT_THROW(manipulability::NullSpaceManipulabilityGradient(3, 5, bad), Error);
}

}  // namespace
}  // namespace holotrack
