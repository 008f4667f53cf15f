#pragma once
// A SmoothProblem (solvers/smooth_problem.hpp) as Ipopt's TNLP, for the benchmark peer of the SQP
// (ipopt_horizon_bench.cpp): the same exact first derivatives, Ipopt's limited-memory Hessian. Constraints in
// Ipopt's g(x): the equalities c(x) = 0, then the inequalities h(x) >= 0, then the constant linear rows R x
// within their bounds. One evaluate_all per new x serves f, grad f, g and its (dense) Jacobian.
#include <coin/IpTNLP.hpp>

#include <Eigen/Core>

#include "holotrack/solvers/smooth_problem.hpp"

namespace holotrack::bench {

class IpoptProgram final : public Ipopt::TNLP {
 public:
  explicit IpoptProgram(solvers::SmoothProblem& problem);
  // The next solve's bounds, start and (when warm) the multipliers of the last solve.
  void set_bounds(const Eigen::Ref<const Eigen::VectorXd>& lower, const Eigen::Ref<const Eigen::VectorXd>& upper);
  Eigen::VectorXd& start() { return x_start_; }
  const Eigen::VectorXd& solution() const { return x_result_; }
  double objective() const { return f_result_; }
  double constraint_violation() const { return violation_result_; }  // max |c|, max(0, -h), row violation
  Ipopt::SolverReturn status() const { return status_; }
  int evaluations() const { return evaluations_; }
  int iterations() const { return iterations_; }  // of the last solve

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Index nele_jac,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number* z_L,
                         const Ipopt::Number* z_U, Ipopt::Index m, const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  void evaluate_at(const Ipopt::Number* x);  // fills f_, grad_, g_, jac_ at x

  solvers::SmoothProblem& problem_;
  int n_, m_, p_, r_;
  Eigen::VectorXd lower_, upper_, x_, grad_, c_, h_, g_;
  Eigen::MatrixXd c_jac_, h_jac_, g_jac_;  // g_jac_: (m + p + r) x n, the rows' part constant
  double f_ = 0.0;
  Eigen::VectorXd x_start_, x_result_, z_lower_, z_upper_, lambda_;
  bool have_multipliers_ = false;
  double f_result_ = 0.0, violation_result_ = 0.0;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
  int evaluations_ = 0;
  int iterations_ = 0;
};

}  // namespace holotrack::bench
