#include "holotrack/solvers/dense_qp.hpp"

#include "holotrack/solvers/lower_inverse_factor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace holotrack::solvers {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Givens rotation G = [c s; -s c] with G [a; b] = [h; 0], h >= 0.
struct Givens {
  double c, s, h;
};

Givens make_givens(double a, double b) {
  const double h = std::sqrt(a * a + b * b);
  if (h == 0.0) return {1.0, 0.0, 0.0};
  return {a / h, b / h, h};
}

// J <- J G' on columns (a, b): the same rotation seen from the other side of Q. top[c] is the first row of
// column c that may be nonzero (the rows above are exactly zero); both columns start at the smaller one after.
void rotate_columns(Eigen::MatrixXd& J, std::vector<int>& top, int n, int a, int b, const Givens& G) {
  const int first = std::min(top[a], top[b]);
  top[a] = top[b] = first;
  double* ja = J.col(a).data();
  double* jb = J.col(b).data();
  for (int i = first; i < n; ++i) {
    const double va = ja[i], vb = jb[i];
    ja[i] = G.c * va + G.s * vb;
    jb[i] = G.c * vb - G.s * va;
  }
}

// Each lower <= upper (false on NaN); no lower side at +inf, no upper side at -inf.
bool valid_limits(const Eigen::Ref<const Eigen::VectorXd>& lo, const Eigen::Ref<const Eigen::VectorXd>& hi) {
  return (lo.array() <= hi.array()).all() && (lo.array() < kInf).all() && (hi.array() > -kInf).all();
}

}  // namespace

const char* to_string(QpStatus status) noexcept {
  switch (status) {
    case QpStatus::Solved: return "solved";
    case QpStatus::Infeasible: return "infeasible";
    case QpStatus::MaxIterations: return "max iterations";
    case QpStatus::NonConvex: return "non-convex";
    case QpStatus::InvalidInput: return "invalid input";
  }
  return "invalid status";
}

const char* DenseQpSettings::validate() const noexcept {
  if (max_iterations < 0) return "max_iterations must be >= 0";
  if (!(feasibility_tolerance > 0.0 && feasibility_tolerance < kInf)) return "feasibility_tolerance must be positive";
  if (!(dependence_tolerance > 0.0 && dependence_tolerance < 1.0)) return "dependence_tolerance must be in (0, 1)";
  return nullptr;
}

struct DenseQp::Problem {
  const Eigen::Ref<const Eigen::MatrixXd>& H;
  const Eigen::Ref<const Eigen::VectorXd>& g;
  const Eigen::Ref<const Eigen::MatrixXd>& Ae;
  const Eigen::Ref<const Eigen::VectorXd>& be;
  const Eigen::Ref<const Eigen::MatrixXd>& Ai;
  const Eigen::Ref<const Eigen::VectorXd>& cl;
  const Eigen::Ref<const Eigen::VectorXd>& cu;
  const Eigen::Ref<const Eigen::VectorXd>& xl;
  const Eigen::Ref<const Eigen::VectorXd>& xu;
};

DenseQp::DenseQp(int n_max, int m_eq_max, int m_in_max, const DenseQpSettings& settings)
    : settings_(settings), n_max_(n_max), m_eq_max_(m_eq_max), m_in_max_(m_in_max) {
  if (n_max < 1 || m_eq_max < 0 || m_in_max < 0)
    throw std::invalid_argument("DenseQp: need n_max >= 1, m_eq_max >= 0, m_in_max >= 0");
  L_.resize(n_max, n_max);
  J_.resize(n_max, n_max);
  R_.resize(n_max, n_max);
  x_.resize(n_max);
  u_.resize(n_max + 1);
  d_.resize(n_max);
  z_.resize(n_max);
  r_.resize(n_max);
  work_.resize(n_max);
  eq_work_.resize(m_eq_max);
  row_ax_.resize(m_in_max);
  row_scale_.resize(m_in_max);
  lambda_eq_ = Eigen::VectorXd::Zero(m_eq_max);
  lambda_in_ = Eigen::VectorXd::Zero(m_in_max);
  lambda_b_ = Eigen::VectorXd::Zero(n_max);
  active_.resize(n_max);
  top_.resize(n_max);
  guess_.resize(n_max);
  row_side_.assign(m_in_max, ActiveSide::Inactive);
  bound_side_.assign(n_max, ActiveSide::Inactive);
}

// Constraint ids: [0, m_eq) equalities, then rows (2 i + upper), then bounds (2 j + upper).
DenseQp::Constraint DenseQp::decode(int id) const {
  if (id < m_eq_) return {Constraint::Equality, id, false};
  id -= m_eq_;
  if (id < 2 * m_in_) return {Constraint::Row, id / 2, id % 2 == 1};
  id -= 2 * m_in_;
  return {Constraint::Bound, id / 2, id % 2 == 1};
}

bool DenseQp::input_is_valid(const Problem& p, Eigen::Index x_size) const {
  const Eigen::Index n = p.H.rows(), m_eq = p.Ae.rows(), m_in = p.Ai.rows();
  const bool sizes = n >= 1 && n <= n_max_ && p.H.cols() == n && p.g.size() == n && x_size == n && m_eq <= m_eq_max_ &&
                     (m_eq == 0 || p.Ae.cols() == n) && p.be.size() == m_eq && m_in <= m_in_max_ &&
                     (m_in == 0 || p.Ai.cols() == n) && p.cl.size() == m_in && p.cu.size() == m_in &&
                     p.xl.size() == p.xu.size() && (p.xl.size() == 0 || p.xl.size() == n);
  if (!sizes || !valid_limits(p.cl, p.cu) || !valid_limits(p.xl, p.xu)) return false;
  return !settings_.check_finite ||
         (p.H.allFinite() && p.g.allFinite() && p.Ae.allFinite() && p.be.allFinite() && p.Ai.allFinite());
}

// G-I step 0: H = L L' and J = L^-T (Q = I, no active constraint).
bool DenseQp::factorise(const Eigen::Ref<const Eigen::MatrixXd>& H) {
  const int n = int(H.rows());
  auto L = L_.topLeftCorner(n, n);
  L.triangularView<Eigen::Lower>() = H;
  return cholesky_inverse_transpose(L, J_.topLeftCorner(n, n));
}

double DenseQp::rhs(const Problem& p, int id) const {
  const Constraint c = decode(id);
  switch (c.kind) {
    case Constraint::Equality: return p.be[c.index];
    case Constraint::Row: return c.upper ? -p.cu[c.index] : p.cl[c.index];
    case Constraint::Bound: return c.upper ? -p.xu[c.index] : p.xl[c.index];
  }
  return 0.0;
}

double DenseQp::slack(const Problem& p, int id) const {
  const Constraint c = decode(id);
  const auto x = x_.head(n_);
  double value = 0.0;
  switch (c.kind) {
    case Constraint::Equality: value = p.Ae.row(c.index).dot(x); break;
    case Constraint::Row: value = p.Ai.row(c.index).dot(x); break;
    case Constraint::Bound: value = x[c.index]; break;
  }
  return (c.upper ? -value : value) - rhs(p, id);
}

// With a start factor that has leading zeros, a row's trailing zeros are left out of the product (exactly: they
// only add 0 * J), and so are the columns of J that are zero in the rows left (top_). For the staircase rows of a
// multi-stage program with a lower-triangular start factor this is about a quarter of the product, and d keeps trailing
// zeros, which add_active skips.
void DenseQp::compute_d(const Problem& p, int id) {
  const Constraint c = decode(id);
  const double sign = c.upper ? -1.0 : 1.0;
  const auto J = J_.topLeftCorner(n_, n_);
  auto d = d_.head(n_);
  auto product = [&](const auto& a) {
    if (!leading_zeros_) {  // a dense start factor (the solver's own L^-T): the plain product
      d.noalias() = sign * J.transpose() * a.transpose();
      return;
    }
    int length = n_;
    while (length > 0 && a[length - 1] == 0.0) --length;
    int columns = n_;
    while (columns > 0 && top_[columns - 1] >= length) --columns;
    d.tail(n_ - columns).setZero();
    if (columns > 0)
      d.head(columns).noalias() = sign * J.topLeftCorner(length, columns).transpose() * a.head(length).transpose();
  };
  switch (c.kind) {
    case Constraint::Equality: product(p.Ae.row(c.index)); break;
    case Constraint::Row: product(p.Ai.row(c.index)); break;
    case Constraint::Bound: d = sign * J.row(c.index).transpose(); break;
  }
}

// d = J'n splits into d1 (range of the active normals) and d2 (the rest): n depends on the
// active normals when d2 is negligible.
bool DenseQp::d_is_dependent() const {
  return d_.segment(q_, n_ - q_).norm() <= settings_.dependence_tolerance * d_.head(n_).norm();
}

// Appends the constraint whose d = J'n is in d_: rotations fold d2 into d(q) (J <- J G'
// keeps d = J'n), and d(0..q) becomes R's new column.
void DenseQp::add_active(int id) {
  for (int j = n_ - 1; j > q_; --j) {
    if (d_[j] == 0.0) continue;
    const Givens G = make_givens(d_[j - 1], d_[j]);
    d_[j - 1] = G.h;
    d_[j] = 0.0;
    rotate_columns(J_, top_, n_, j - 1, j, G);
  }
  R_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
  active_[q_] = id;
  ++q_;
  const Constraint c = decode(id);
  const ActiveSide side = c.upper ? ActiveSide::Upper : ActiveSide::Lower;
  if (c.kind == Constraint::Row) row_side_[c.index] = side;
  if (c.kind == Constraint::Bound) bound_side_[c.index] = side;
}

// Removes active constraint `position`; u_ (with the pending entry u_[q]) shifts with it.
// Deleting R's column leaves it upper Hessenberg; rotations of rows (i, i+1), mirrored on
// J's columns, make it triangular again.
void DenseQp::drop_active(int position) {
  const Constraint c = decode(active_[position]);
  if (c.kind == Constraint::Row) row_side_[c.index] = ActiveSide::Inactive;
  if (c.kind == Constraint::Bound) bound_side_[c.index] = ActiveSide::Inactive;
  for (int k = position; k + 1 < q_; ++k) {
    R_.col(k).head(k + 2) = R_.col(k + 1).head(k + 2);
    active_[k] = active_[k + 1];
    u_[k] = u_[k + 1];
  }
  u_[q_ - 1] = u_[q_];
  --q_;
  for (int i = position; i < q_; ++i) {
    const Givens G = make_givens(R_(i, i), R_(i + 1, i));
    R_(i, i) = G.h;
    R_(i + 1, i) = 0.0;
    for (int k = i + 1; k < q_; ++k) {
      const double a = R_(i, k), b = R_(i + 1, k);
      R_(i, k) = G.c * a + G.s * b;
      R_(i + 1, k) = G.c * b - G.s * a;
    }
    rotate_columns(J_, top_, n_, i, i + 1, G);
  }
}

// Minimiser of f on the active constraints (as equalities) and its multipliers, from scratch.
// In y = J^-1 x the Hessian is I (J'HJ = I) and the active constraints read R'y1 = b_A:
// y1 = R^-T b_A, y2 = -J2'g, x = J y, u = R^-1 (y1 + J1'g).
void DenseQp::solve_on_active_set(const Problem& p) {
  const int n = n_, q = q_;
  const auto J = J_.topLeftCorner(n, n);
  const auto R = R_.topLeftCorner(q, q).triangularView<Eigen::Upper>();
  auto Jg = work_.head(n);
  auto y = z_.head(n);  // z_ is free outside the dual iterations
  Jg.noalias() = J.transpose() * p.g;
  for (int j = 0; j < q; ++j) y[j] = rhs(p, active_[j]);
  R.transpose().solveInPlace(y.head(q));
  y.tail(n - q) = -Jg.tail(n - q);
  x_.head(n).noalias() = J * y;
  u_.head(q) = y.head(q) + Jg.head(q);
  R.solveInPlace(u_.head(q));
}

// G-I step 1: the inactive side with the largest violation, scaled by 1 / max(1, ||row||); -1 if none.
int DenseQp::most_violated(const Problem& p) {
  const auto x = x_.head(n_);
  double worst = settings_.feasibility_tolerance;
  int id = -1;
  auto consider = [&](double violation, int candidate) {
    if (violation > worst) {
      worst = violation;
      id = candidate;
    }
  };
  if (m_in_ > 0) row_ax_.head(m_in_).noalias() = p.Ai * x;
  for (int i = 0; i < m_in_; ++i) {
    if (row_side_[i] != ActiveSide::Inactive) continue;
    consider((p.cl[i] - row_ax_[i]) * row_scale_[i], m_eq_ + 2 * i);
    consider((row_ax_[i] - p.cu[i]) * row_scale_[i], m_eq_ + 2 * i + 1);
  }
  if (has_bounds_) {
    for (int j = 0; j < n_; ++j) {
      if (bound_side_[j] != ActiveSide::Inactive) continue;
      consider(p.xl[j] - x[j], m_eq_ + 2 * m_in_ + 2 * j);
      consider(x[j] - p.xu[j], m_eq_ + 2 * m_in_ + 2 * j + 1);
    }
  }
  return id;
}

// G-I step 0, generalised to a warm start: begin at the minimiser on the equalities (always
// active) plus the guessed constraints, then drop guessed constraints with negative multipliers
// until (x, active set) is an S-pair, i.e. dual feasible.
QpStatus DenseQp::initialise(const Problem& p, int& iterations) {
  for (int i = 0; i < m_eq_; ++i) {
    compute_d(p, i);
    if (!d_is_dependent()) add_active(i);
  }
  for (int k = 0; k < guess_count_; ++k) {
    if (!std::isfinite(rhs(p, guess_[k]))) continue;  // that side is unbounded now
    compute_d(p, guess_[k]);
    if (!d_is_dependent()) add_active(guess_[k]);
  }
  for (;;) {
    solve_on_active_set(p);
    int worst = -1;
    for (int j = 0; j < q_; ++j)
      if (active_[j] >= m_eq_ && u_[j] < 0.0 && (worst < 0 || u_[j] < u_[worst])) worst = j;
    if (worst < 0) break;
    if (iterations >= settings_.max_iterations) return QpStatus::MaxIterations;
    ++iterations;
    drop_active(worst);
  }
  // An equality left out as dependent either holds on the others' intersection or contradicts them.
  for (int i = 0; i < m_eq_; ++i)
    if (std::abs(slack(p, i)) > settings_.feasibility_tolerance * std::max(1.0, p.Ae.row(i).norm()))
      return QpStatus::Infeasible;
  return QpStatus::Solved;
}

// G-I steps 1 and 2 from an S-pair: add the most violated constraint, dropping blocking ones
// (partial steps) on the way, until nothing is violated.
QpStatus DenseQp::dual_iterations(const Problem& p, int& iterations) {
  const int n = n_;
  for (;;) {
    const int id = most_violated(p);  // G-I step 1
    if (id < 0) return QpStatus::Solved;
    u_[q_] = 0.0;  // u+ = (u, 0)
    for (;;) {
      if (iterations >= settings_.max_iterations) return QpStatus::MaxIterations;
      ++iterations;
      // G-I step 2(a): primal direction z = J2 d2, negative dual direction r = R^-1 d1.
      compute_d(p, id);
      const bool dependent = d_is_dependent();
      if (!dependent) z_.head(n).noalias() = J_.topLeftCorner(n, n).rightCols(n - q_) * d_.segment(q_, n - q_);
      r_.head(q_) = d_.head(q_);
      R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(r_.head(q_));
      // G-I step 2(b): partial step t1 (largest keeping inequality multipliers >= 0), full step t2.
      double t1 = kInf;
      int block = -1;
      for (int j = 0; j < q_; ++j) {
        if (active_[j] < m_eq_ || r_[j] <= 0.0) continue;
        if (u_[j] / r_[j] < t1) {
          t1 = u_[j] / r_[j];
          block = j;
        }
      }
      const double t2 = dependent ? kInf : std::max(0.0, -slack(p, id)) / d_.segment(q_, n - q_).squaredNorm();
      // G-I step 2(c): no step can satisfy the constraint in primal or dual space: infeasible.
      if (block < 0 && dependent) return QpStatus::Infeasible;
      const double t = std::min(t1, t2);
      u_.head(q_) -= t * r_.head(q_);
      u_[q_] += t;
      if (!dependent) x_.head(n) += t * z_.head(n);
      if (t2 <= t1) {  // full step: the constraint becomes active, back to step 1
        add_active(id);
        break;
      }
      u_[block] = 0.0;  // partial step: drop the blocking constraint, back to step 2(a)
      drop_active(block);
    }
  }
}

QpInfo DenseQp::finish(const Problem& p, QpStatus status, int iterations, Eigen::Ref<Eigen::VectorXd> x) {
  const int n = n_;
  x = x_.head(n);
  auto lambda_eq = lambda_eq_.head(m_eq_);
  auto lambda_in = lambda_in_.head(m_in_);
  auto lambda_b = lambda_b_.head(n);
  lambda_eq.setZero();
  lambda_in.setZero();
  lambda_b.setZero();
  for (int j = 0; j < q_; ++j) {
    const Constraint c = decode(active_[j]);
    const double lambda = c.upper ? -u_[j] : u_[j];
    if (c.kind == Constraint::Equality) lambda_eq[c.index] = lambda;
    if (c.kind == Constraint::Row) lambda_in[c.index] = lambda;
    if (c.kind == Constraint::Bound) lambda_b[c.index] = lambda;
  }

  QpInfo info;
  info.status = status;
  info.iterations = iterations;
  info.active_count = q_;
  if (!settings_.compute_residuals) return info;
  auto residual = work_.head(n);
  residual.noalias() = p.H * x;
  info.objective = x.dot(0.5 * residual + p.g);
  residual += p.g - lambda_b;
  if (m_eq_ > 0) residual.noalias() -= p.Ae.transpose() * lambda_eq;
  if (m_in_ > 0) residual.noalias() -= p.Ai.transpose() * lambda_in;
  info.dual_residual = residual.lpNorm<Eigen::Infinity>();

  double primal = 0.0;
  if (m_eq_ > 0) {
    eq_work_.head(m_eq_).noalias() = p.Ae * x;
    primal = (eq_work_.head(m_eq_) - p.be).cwiseAbs().maxCoeff();
  }
  if (m_in_ > 0) {
    auto ax = row_ax_.head(m_in_);
    ax.noalias() = p.Ai * x;
    primal = std::max({primal, (p.cl - ax).maxCoeff(), (ax - p.cu).maxCoeff()});
  }
  if (has_bounds_) primal = std::max({primal, (p.xl - x).maxCoeff(), (x - p.xu).maxCoeff()});
  info.primal_residual = primal;
  return info;
}

QpInfo DenseQp::solve(const Eigen::Ref<const Eigen::MatrixXd>& H, const Eigen::Ref<const Eigen::VectorXd>& g,
                      const Eigen::Ref<const Eigen::MatrixXd>& Ae, const Eigen::Ref<const Eigen::VectorXd>& be,
                      const Eigen::Ref<const Eigen::MatrixXd>& Ai, const Eigen::Ref<const Eigen::VectorXd>& cl,
                      const Eigen::Ref<const Eigen::VectorXd>& cu, const Eigen::Ref<const Eigen::VectorXd>& xl,
                      const Eigen::Ref<const Eigen::VectorXd>& xu, Eigen::Ref<Eigen::VectorXd> x) noexcept {
  const Problem p{H, g, Ae, be, Ai, cl, cu, xl, xu};
  QpInfo info;
  if (settings_.validate() != nullptr || !input_is_valid(p, x.size())) {
    info.status = QpStatus::InvalidInput;
    return info;
  }
  if (!factorise(H)) {
    info.status = QpStatus::NonConvex;
    return info;
  }
  return solve_factored(p, x);
}

QpInfo DenseQp::solve_with_inverse_factor(
    const Eigen::Ref<const Eigen::MatrixXd>& inverse_factor, const Eigen::Ref<const Eigen::MatrixXd>& H,
    const Eigen::Ref<const Eigen::VectorXd>& g, const Eigen::Ref<const Eigen::MatrixXd>& Ae,
    const Eigen::Ref<const Eigen::VectorXd>& be, const Eigen::Ref<const Eigen::MatrixXd>& Ai,
    const Eigen::Ref<const Eigen::VectorXd>& cl, const Eigen::Ref<const Eigen::VectorXd>& cu,
    const Eigen::Ref<const Eigen::VectorXd>& xl, const Eigen::Ref<const Eigen::VectorXd>& xu,
    Eigen::Ref<Eigen::VectorXd> x) noexcept {
  const Problem p{H, g, Ae, be, Ai, cl, cu, xl, xu};
  QpInfo info;
  if (settings_.validate() != nullptr || !input_is_valid(p, x.size()) || inverse_factor.rows() != H.rows() ||
      inverse_factor.cols() != H.rows() || (settings_.check_finite && !inverse_factor.allFinite())) {
    info.status = QpStatus::InvalidInput;
    return info;
  }
  const int n = int(H.rows());
  J_.topLeftCorner(n, n) = inverse_factor;
  return solve_factored(p, x);
}

QpInfo DenseQp::solve_factored(const Problem& p, Eigen::Ref<Eigen::VectorXd> x) {
  const auto& H = p.H;
  const auto& Ae = p.Ae;
  const auto& Ai = p.Ai;
  const auto& xl = p.xl;

  // Warm start: the previous active set (its inequality sides) when the sizes are unchanged.
  const int n = int(H.rows()), m_eq = int(Ae.rows()), m_in = int(Ai.rows());
  const bool bounds = xl.size() > 0;
  guess_count_ = 0;
  if (settings_.warm_start && previous_valid_ && n == n_ && m_eq == m_eq_ && m_in == m_in_ && bounds == has_bounds_)
    for (int j = 0; j < q_; ++j)
      if (active_[j] >= m_eq) guess_[guess_count_++] = active_[j];

  n_ = n;
  m_eq_ = m_eq;
  m_in_ = m_in;
  has_bounds_ = bounds;
  q_ = 0;
  std::fill_n(row_side_.begin(), m_in, ActiveSide::Inactive);
  std::fill_n(bound_side_.begin(), n, ActiveSide::Inactive);
  if (m_in > 0) row_scale_.head(m_in) = Ai.rowwise().norm().cwiseMax(1.0).cwiseInverse();

  leading_zeros_ = false;
  for (int c = 0; c < n; ++c) {  // the start factor's leading zeros (none for L^-T; a lower-triangular F has them)
    const double* column = J_.col(c).data();
    int first = 0;
    while (first < n && column[first] == 0.0) ++first;
    top_[c] = first;
    leading_zeros_ = leading_zeros_ || first > 0;
  }

  int iterations = 0;
  QpStatus status = initialise(p, iterations);
  if (status == QpStatus::Solved) status = dual_iterations(p, iterations);
  if (status == QpStatus::Solved) solve_on_active_set(p);  // refine x and u from the final factorisation
  previous_valid_ = true;
  return finish(p, status, iterations, x);
}

}  // namespace holotrack::solvers
