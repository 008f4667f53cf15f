#include "ipopt_program.hpp"

#include <coin/IpIpoptData.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace holotrack::bench {
namespace {

// Ipopt's infinity (nlp_lower_bound_inf / nlp_upper_bound_inf default to -1e19 / 1e19).
double finite_or_ipopt_infinity(double v) { return std::isfinite(v) ? v : std::copysign(1e20, v); }

}  // namespace

IpoptProgram::IpoptProgram(solvers::SmoothProblem& problem)
    : problem_(problem),
      n_(problem.variables()),
      m_(problem.equalities()),
      p_(problem.inequalities()),
      r_(problem.linear_rows().count()),
      lower_(Eigen::VectorXd::Zero(n_)),
      upper_(Eigen::VectorXd::Zero(n_)),
      x_(Eigen::VectorXd::Constant(n_, std::numeric_limits<double>::quiet_NaN())),
      grad_(n_),
      c_(m_),
      h_(p_),
      g_(m_ + p_ + r_),
      c_jac_(m_, n_),
      h_jac_(p_, n_),
      g_jac_(m_ + p_ + r_, n_),
      x_start_(Eigen::VectorXd::Zero(n_)),
      x_result_(Eigen::VectorXd::Zero(n_)),
      z_lower_(Eigen::VectorXd::Zero(n_)),
      z_upper_(Eigen::VectorXd::Zero(n_)),
      lambda_(Eigen::VectorXd::Zero(m_ + p_ + r_)) {
  if (r_ > 0) g_jac_.bottomRows(r_) = *problem.linear_rows().matrix;
}

void IpoptProgram::set_bounds(const Eigen::Ref<const Eigen::VectorXd>& lower,
                              const Eigen::Ref<const Eigen::VectorXd>& upper) {
  lower_ = lower;
  upper_ = upper;
  x_.setConstant(std::numeric_limits<double>::quiet_NaN());  // the program changed: evaluate again
}

void IpoptProgram::evaluate_at(const Ipopt::Number* x) {
  const Eigen::Map<const Eigen::VectorXd> xv(x, n_);
  if (x_.cwiseEqual(xv).all()) return;
  x_ = xv;
  f_ = problem_.evaluate_all(x_, grad_, c_, c_jac_, h_, h_jac_);
  ++evaluations_;
  g_.head(m_) = c_;
  g_.segment(m_, p_) = h_;
  if (r_ > 0) g_.tail(r_).noalias() = *problem_.linear_rows().matrix * x_;
  g_jac_.topRows(m_) = c_jac_;
  g_jac_.middleRows(m_, p_) = h_jac_;
}

bool IpoptProgram::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                                IndexStyleEnum& index_style) {
  n = n_;
  m = m_ + p_ + r_;
  nnz_jac_g = m * n;  // dense
  nnz_h_lag = 0;      // limited-memory Hessian
  index_style = C_STYLE;
  return true;
}

bool IpoptProgram::get_bounds_info(Ipopt::Index, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index,
                                   Ipopt::Number* g_l, Ipopt::Number* g_u) {
  for (int i = 0; i < n_; ++i) {
    x_l[i] = finite_or_ipopt_infinity(lower_[i]);
    x_u[i] = finite_or_ipopt_infinity(upper_[i]);
  }
  for (int i = 0; i < m_; ++i) g_l[i] = g_u[i] = 0.0;
  for (int i = 0; i < p_; ++i) g_l[m_ + i] = 0.0, g_u[m_ + i] = 1e20;
  const solvers::LinearRows rows = problem_.linear_rows();
  for (int i = 0; i < r_; ++i) {
    g_l[m_ + p_ + i] = finite_or_ipopt_infinity((*rows.lower)[i]);
    g_u[m_ + p_ + i] = finite_or_ipopt_infinity((*rows.upper)[i]);
  }
  return true;
}

bool IpoptProgram::get_starting_point(Ipopt::Index, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                                      Ipopt::Number* z_U, Ipopt::Index, bool init_lambda, Ipopt::Number* lambda) {
  if (init_x) Eigen::Map<Eigen::VectorXd>(x, n_) = x_start_;
  // Without a previous solve's multipliers every one starts at 0 (setZero on the maps: no temporaries).
  if (init_z) {
    Eigen::Map<Eigen::VectorXd> lower(z_L, n_), upper(z_U, n_);
    if (have_multipliers_)
      lower = z_lower_, upper = z_upper_;
    else
      lower.setZero(), upper.setZero();
  }
  if (init_lambda) {
    Eigen::Map<Eigen::VectorXd> out(lambda, lambda_.size());
    if (have_multipliers_)
      out = lambda_;
    else
      out.setZero();
  }
  return true;
}

bool IpoptProgram::eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) {
  evaluate_at(x);
  obj_value = f_;
  return std::isfinite(f_);
}

bool IpoptProgram::eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) {
  evaluate_at(x);
  Eigen::Map<Eigen::VectorXd>(grad_f, n_) = grad_;
  return true;
}

bool IpoptProgram::eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) {
  evaluate_at(x);
  Eigen::Map<Eigen::VectorXd>(g, g_.size()) = g_;
  return true;
}

bool IpoptProgram::eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Index,
                              Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) {
  if (values == nullptr) {  // the structure: dense, row by row
    for (int i = 0, e = 0; i < m; ++i)
      for (int j = 0; j < n_; ++j, ++e) iRow[e] = i, jCol[e] = j;
    return true;
  }
  evaluate_at(x);
  for (int i = 0, e = 0; i < m; ++i)
    for (int j = 0; j < n_; ++j, ++e) values[e] = g_jac_(i, j);
  return true;
}

void IpoptProgram::finalize_solution(Ipopt::SolverReturn status, Ipopt::Index, const Ipopt::Number* x,
                                     const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index,
                                     const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number,
                                     const Ipopt::IpoptData* ip_data, Ipopt::IpoptCalculatedQuantities*) {
  status_ = status;
  iterations_ = ip_data ? ip_data->iter_count() : 0;
  x_result_ = Eigen::Map<const Eigen::VectorXd>(x, n_);
  z_lower_ = Eigen::Map<const Eigen::VectorXd>(z_L, n_);
  z_upper_ = Eigen::Map<const Eigen::VectorXd>(z_U, n_);
  lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda, lambda_.size());
  have_multipliers_ = true;
  evaluate_at(x);
  f_result_ = f_;
  double violation = c_.size() ? c_.lpNorm<Eigen::Infinity>() : 0.0;
  if (p_ > 0) violation = std::max(violation, -h_.minCoeff());
  const solvers::LinearRows rows = problem_.linear_rows();
  for (int i = 0; i < r_; ++i) {
    const double v = g_[m_ + p_ + i];
    violation = std::max({violation, (*rows.lower)[i] - v, v - (*rows.upper)[i]});
  }
  violation_result_ = std::max(violation, 0.0);
}

}  // namespace holotrack::bench
