#pragma once
// Dense strictly convex QP by the Goldfarb-Idnani dual active-set method:
//
//   minimise    0.5 x'Hx + g'x
//   subject to  Ae x  = be          (m_eq rows, always active)
//               cl <= Ai x <= cu    (m_in two-sided rows; a side may be -inf / +inf)
//               xl <=  x   <= xu    (bounds; may be -inf / +inf; may be omitted)
//
// D. Goldfarb, A. Idnani, "A numerically stable dual method for solving strictly
// convex quadratic programs", Math. Programming 27 (1983) 1-33. H = L L' (Cholesky),
// J = L^-T Q and R are kept from the QR factorisation of L^-1 N (N: active normals)
// and updated by Givens rotations when a constraint is added or dropped.
//
// Multiplier sign convention (one multiplier per row or bound, whatever side):
//   H x + g = Ae' lambda_eq + Ai' lambda_in + lambda_b,
// i.e. the Lagrangian is  L = f - lambda_eq'(Ae x - be) - lambda_in'(Ai x - c) - lambda_b'(x - b)
// with c, b the active side's value. lambda_in(i) >= 0 when row i is at its lower side cl(i),
// <= 0 when at its upper side cu(i), and 0 when inactive; likewise lambda_b for xl, xu.
//
// Real-time use: the constructor allocates every buffer; solve() allocates nothing,
// throws nothing and prints nothing (pass column-major Eigen matrices or blocks of them,
// or Eigen::Ref will make a temporary copy).
#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

namespace holotrack::solvers {

enum class QpStatus { Solved, Infeasible, MaxIterations, NonConvex, InvalidInput };
const char* to_string(QpStatus status) noexcept;

// Which side of a two-sided row or bound is active at the solution.
enum class ActiveSide : std::int8_t { Inactive, Lower, Upper };

struct DenseQpSettings {
  // One iteration is one constraint added to or dropped from the active set.
  int max_iterations = 1000;
  // A constraint counts as violated when its residual exceeds this times max(1, ||row||).
  double feasibility_tolerance = 1e-9;
  // A new constraint counts as linearly dependent on the active ones when the part of
  // L^-1 n orthogonal to the active normals is below this fraction of ||L^-1 n||.
  double dependence_tolerance = 1e-10;
  // Start by re-adding the previous solve's active set (used when the sizes are unchanged).
  // On drifting control-loop sequences (bench/dense_qp_bench.cpp) it cuts the iterations per
  // solve from 1.4-35 to 0.02-0.6 but the time only by 5-25 %: the factorisation of H and the
  // Givens sweep per re-added constraint are paid either way.
  bool warm_start = true;
  // Check H, g, Ae, be, Ai (and solve_with_inverse_factor's F) for NaN/inf before solving: O(n^2) per solve,
  // a noticeable share of a small QP. A caller that guarantees finite data (solvers::SqpSolver checks what its
  // problem returns) may turn it off; sizes, settings and the limits (NaN, lower > upper) are always checked.
  bool check_finite = true;
  // Fill QpInfo's objective, primal_residual and dual_residual (three products with the problem's matrices).
  // Off: they are left 0; the solution, status, iterations, active set and multipliers are unaffected.
  bool compute_residuals = true;

  // nullptr when valid, otherwise a static description of the first problem found.
  const char* validate() const noexcept;
};

struct QpInfo {
  QpStatus status = QpStatus::InvalidInput;
  int iterations = 0;
  double primal_residual = 0.0;  // max violation of equalities, rows and bounds (own units)
  double dual_residual = 0.0;    // inf-norm of H x + g - Ae' lambda_eq - Ai' lambda_in - lambda_b
  double objective = 0.0;        // 0.5 x'Hx + g'x
  int active_count = 0;          // equalities kept (independent ones) + active sides
};

class DenseQp {
 public:
  // Allocates for up to n_max variables, m_eq_max equalities and m_in_max rows.
  DenseQp(int n_max, int m_eq_max, int m_in_max, const DenseQpSettings& settings = {});

  // Sizes are taken from the arguments: n = H.rows(). Ae is m_eq x n and Ai is m_in x n
  // (zero rows allowed); xl, xu have size n, or both size 0 for no bounds. H must be
  // symmetric: the factorisation reads its lower triangle, the residuals all of it.
  // x (size n) receives the solution; it holds the last iterate on Infeasible or
  // MaxIterations and is left untouched on NonConvex or InvalidInput.
  // NonConvex: Cholesky of H failed or a pivot^2 <= 16 n eps max(H_ii) (numerically singular).
  // InvalidInput: wrong or too large sizes, NaN/inf in H, g, Ae, be, Ai, NaN in the limits,
  // cl > cu, xl > xu, a lower side of +inf or an upper side of -inf, or invalid settings.
  QpInfo solve(const Eigen::Ref<const Eigen::MatrixXd>& H, const Eigen::Ref<const Eigen::VectorXd>& g,
               const Eigen::Ref<const Eigen::MatrixXd>& Ae, const Eigen::Ref<const Eigen::VectorXd>& be,
               const Eigen::Ref<const Eigen::MatrixXd>& Ai, const Eigen::Ref<const Eigen::VectorXd>& cl,
               const Eigen::Ref<const Eigen::VectorXd>& cu, const Eigen::Ref<const Eigen::VectorXd>& xl,
               const Eigen::Ref<const Eigen::VectorXd>& xu, Eigen::Ref<Eigen::VectorXd> x) noexcept;

  // As solve(), with the caller's factor instead of a Cholesky factorisation of H: inverse_factor (n x n) is
  // any F with F' H F = I (e.g. L^-T for H = L L'; G-I starts from J = F). For callers that keep such a factor
  // up to date more cheaply than O(n^3), e.g. under quasi-Newton updates of H. H is read for the residuals only.
  // InvalidInput also when F is not n x n or not finite; NonConvex is never reported.
  // The products J'n skip a row's trailing zeros and the columns of J that are zero in the rows left (their
  // leading zeros are tracked through the rotations), and adding a constraint rotates only where J'n is nonzero:
  // with a lower-triangular F (solvers::LowerInverseFactor) and staircase rows (row i reaching the first
  // variables only, as in a condensed multi-stage program) the rows cost a fraction of the dense case.
  QpInfo solve_with_inverse_factor(
      const Eigen::Ref<const Eigen::MatrixXd>& inverse_factor, const Eigen::Ref<const Eigen::MatrixXd>& H,
      const Eigen::Ref<const Eigen::VectorXd>& g, const Eigen::Ref<const Eigen::MatrixXd>& Ae,
      const Eigen::Ref<const Eigen::VectorXd>& be, const Eigen::Ref<const Eigen::MatrixXd>& Ai,
      const Eigen::Ref<const Eigen::VectorXd>& cl, const Eigen::Ref<const Eigen::VectorXd>& cu,
      const Eigen::Ref<const Eigen::VectorXd>& xl, const Eigen::Ref<const Eigen::VectorXd>& xu,
      Eigen::Ref<Eigen::VectorXd> x) noexcept;

  DenseQpSettings& settings() noexcept { return settings_; }
  const DenseQpSettings& settings() const noexcept { return settings_; }
  // The next solve starts without the previous active set, as a new object's would.
  void forget_active_set() noexcept { previous_valid_ = false; }

  // Results of the last solve that reached the algorithm (sign convention above).
  // A linearly dependent (redundant) equality gets multiplier 0.
  Eigen::Ref<const Eigen::VectorXd> equality_multipliers() const { return lambda_eq_.head(m_eq_); }
  Eigen::Ref<const Eigen::VectorXd> row_multipliers() const { return lambda_in_.head(m_in_); }
  Eigen::Ref<const Eigen::VectorXd> bound_multipliers() const { return lambda_b_.head(n_); }
  std::span<const ActiveSide> row_active_set() const { return {row_side_.data(), std::size_t(m_in_)}; }
  std::span<const ActiveSide> bound_active_set() const { return {bound_side_.data(), std::size_t(n_)}; }

 private:
  struct Problem;  // views of solve()'s arguments
  struct Constraint {
    enum Kind { Equality, Row, Bound } kind;
    int index;
    bool upper;  // normal is -a (row) or -e_i (bound), rhs -cu / -xu
  };

  bool input_is_valid(const Problem& p, Eigen::Index x_size) const;
  bool factorise(const Eigen::Ref<const Eigen::MatrixXd>& H);
  Constraint decode(int id) const;
  double rhs(const Problem& p, int id) const;    // b of the constraint n'x >= b
  double slack(const Problem& p, int id) const;  // n'x - b at x_, >= 0 when satisfied
  void compute_d(const Problem& p, int id);      // d = J' n
  bool d_is_dependent() const;
  void add_active(int id);
  void drop_active(int position);
  void solve_on_active_set(const Problem& p);
  int most_violated(const Problem& p);
  QpStatus initialise(const Problem& p, int& iterations);
  QpStatus dual_iterations(const Problem& p, int& iterations);
  QpInfo finish(const Problem& p, QpStatus status, int iterations, Eigen::Ref<Eigen::VectorXd> x);
  QpInfo solve_factored(const Problem& p, Eigen::Ref<Eigen::VectorXd> x);  // J_ holds the start factor

  DenseQpSettings settings_;
  int n_max_, m_eq_max_, m_in_max_;
  int n_ = 0, m_eq_ = 0, m_in_ = 0;  // sizes of the last solve
  bool has_bounds_ = false;
  int q_ = 0;                    // number of active constraints
  int guess_count_ = 0;          // warm-start guess taken from the previous active set
  bool previous_valid_ = false;  // active_ holds a usable guess for the same sizes

  Eigen::MatrixXd L_, J_, R_;          // Cholesky factor, J = L^-T Q, upper-triangular R (q x q)
  Eigen::VectorXd x_, u_, d_, z_, r_;  // iterate, multipliers of the active set (+1 pending), steps
  Eigen::VectorXd work_, eq_work_, row_ax_, row_scale_;
  Eigen::VectorXd lambda_eq_, lambda_in_, lambda_b_;
  std::vector<int> active_, guess_;  // constraint ids (see decode) of the active set, in R's order
  std::vector<int> top_;             // top_[c]: rows above it are exactly zero in J's column c
  bool leading_zeros_ = false;       // the start factor had some (else compute_d takes the plain product)
  std::vector<ActiveSide> row_side_, bound_side_;
};

}  // namespace holotrack::solvers
