// Manipulability (velocity) polytope and its volume (eqs 2.52-2.54, from [46]), hull by Qhull.
#include <Eigen/SVD>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "holotrack/error.hpp"
#include "holotrack/manipulability/indexes.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace holotrack::manipulability {
namespace {

constexpr int kMaxJoints = 20;

void check_box(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& qd_min,
               const Eigen::Ref<const Eigen::VectorXd>& qd_max) {
  const Eigen::Index n = J.cols();
  if (qd_min.size() != n || qd_max.size() != n)
    throw Error({"", 0, "velocity_polytope"}, "expected " + std::to_string(n) + " velocity limits, got " +
                                                  std::to_string(qd_min.size()) + " and " +
                                                  std::to_string(qd_max.size()));
  if (n < 1 || n > kMaxJoints)
    throw Error({"", 0, "velocity_polytope"},
                "expected 1.." + std::to_string(kMaxJoints) + " joints (2^n vertices), got " + std::to_string(n));
  for (Eigen::Index i = 0; i < n; ++i)
    if (!std::isfinite(qd_min[i]) || !std::isfinite(qd_max[i]) || qd_min[i] > qd_max[i])
      throw Error({"", 0, "velocity_polytope"}, "expected finite qd_min <= qd_max at joint " + std::to_string(i + 1) +
                                                    ", got " + std::to_string(qd_min[i]) + " and " +
                                                    std::to_string(qd_max[i]));
}

// The convex-hull volume of the columns of V (dim x count) by Qhull; throws with Qhull's message.
double hull_volume(Eigen::MatrixXd& V) {
  char* text = nullptr;
  std::size_t text_size = 0;
  FILE* errors = open_memstream(&text, &text_size);
  auto qh = std::make_unique<qhT>();
  qh_zero(qh.get(), errors);
  char options[] = "qhull Qt";  // triangulated output; default merging handles the coplanar zonotope faces
  const int exitcode = qh_new_qhull(qh.get(), static_cast<int>(V.rows()), static_cast<int>(V.cols()), V.data(), False,
                                    options, nullptr, errors);
  double volume = 0.0;
  if (exitcode == 0) {
    qh_getarea(qh.get(), qh->facet_list);
    volume = qh->totvol;
  }
  qh_freeqhull(qh.get(), !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh.get(), &curlong, &totlong);
  std::fclose(errors);
  const std::string message(text ? text : "", text_size);
  std::free(text);
  if (exitcode != 0)
    throw Error({"", 0, "velocity_polytope"}, "qhull failed (" + std::to_string(exitcode) + "): " + message);
  return volume;
}

}  // namespace

Eigen::MatrixXd velocity_polytope_vertices(const Eigen::Ref<const Eigen::MatrixXd>& J,
                                           const Eigen::Ref<const Eigen::VectorXd>& qd_min,
                                           const Eigen::Ref<const Eigen::VectorXd>& qd_max) {
  check_box(J, qd_min, qd_max);
  const Eigen::Index n = J.cols(), count = Eigen::Index{1} << n;
  // Row m of eq 2.52 takes qd_max for joint i when bit n-1-i of m is set (the last joint varies fastest).
  const Eigen::VectorXd base = J * qd_min;
  const Eigen::MatrixXd steps = J * (qd_max - qd_min).asDiagonal();
  Eigen::MatrixXd V(J.rows(), count);
  for (Eigen::Index m = 0; m < count; ++m) {
    V.col(m) = base;
    for (Eigen::Index i = 0; i < n; ++i)
      if ((m >> (n - 1 - i)) & 1) V.col(m) += steps.col(i);  // v_m = J qd_m (eq 2.53)
  }
  return V;  // the transpose of V_wv (eq 2.54)
}

double velocity_polytope_volume(const Eigen::Ref<const Eigen::MatrixXd>& J,
                                const Eigen::Ref<const Eigen::VectorXd>& qd_min,
                                const Eigen::Ref<const Eigen::VectorXd>& qd_max) {
  check_box(J, qd_min, qd_max);
  const Eigen::Index k = J.rows();
  if (k < 2 || k > 6) throw Error({"", 0, "velocity_polytope"}, "expected 2..6 task rows, got " + std::to_string(k));
  // A zonotope spanned by the generators J_i (qd_max_i - qd_min_i) of rank < k is flat: volume 0
  // (and Qhull would reject the flat initial simplex).
  const Eigen::MatrixXd generators = J * (qd_max - qd_min).asDiagonal();
  const auto s = Eigen::JacobiSVD<Eigen::MatrixXd>(generators).singularValues();
  if (s.size() < k || !(s[k - 1] > 1e-12 * s[0])) return 0.0;
  Eigen::MatrixXd V = velocity_polytope_vertices(J, qd_min, qd_max);
  return hull_volume(V);
}

double velocity_polytope_volume(const Eigen::Ref<const Eigen::MatrixXd>& J,
                                const Eigen::Ref<const Eigen::VectorXd>& qd_max) {
  return velocity_polytope_volume(J, -qd_max, qd_max);
}

}  // namespace holotrack::manipulability
