#include "holotrack/control/settings_fields.hpp"

#include "holotrack/error.hpp"

namespace holotrack::control {

using io::FieldProblem;
using io::FieldTable;

const FieldTable<KcSettings>& kc_fields() {
  using S = KcSettings;
  static const FieldTable<S> table{
      io::gains_field<S>("kp_per_s", &S::kp_per_s, false, io::positive("gains > 0"), "1/s",
                         "diag K_p (eq 2.33): one gain per task row (3, or 6 when not `position_only`), or one number "
                         "for all"),
      io::number_field("k_b", &S::k_b, io::any_finite("a finite gain"), "", "gain on grad w_b (eq 3.15)"),
      io::number_field("k_r", &S::k_r, io::any_finite("a finite gain"), "", "gain on grad w_r (eq 3.16)"),
      io::word_field<S, WbPushMode>(
          "wb_push", &S::wb_push,
          {{"joint_space", WbPushMode::JointSpace}, {"task_null_space", WbPushMode::TaskNullSpace}},
          "eq 3.13 as printed, or through the task's null space"),
      io::word_field<S, KcGradients>("gradients", &S::gradients,
                                     {{"exact", KcGradients::Exact}, {"thesis_fit", KcGradients::ThesisFit}},
                                     "the gradients of w_b and w_r eqs 3.15-3.16 climb: exact, or of the thesis' "
                                     "curve fits (eqs 4.11-4.12, Table 4.5; Baxter with the thesis' constraint, b = 4, "
                                     "only)"),
      io::number_field("k_joint_limits", &S::k_joint_limits, io::non_negative("a gain >= 0"), "",
                       "K_0 on grad beta(theta) (Table 3.4)"),
      io::word_field<S, VelocityLimitMode>("velocity_limits", &S::velocity_limits,
                                           {{"clamp", VelocityLimitMode::Clamp}, {"scale", VelocityLimitMode::Scale}},
                                           "clip each joint (thesis), or scale u uniformly"),
      io::number_field("pinv_tolerance", &S::pinv_tolerance, io::open(0.0, 1.0, "a value in (0, 1)"), "",
                       "singular values below tol * sigma_max are dropped"),
  };
  return table;
}

const FieldTable<QpSettings>& qp_fields() {
  using S = QpSettings;
  static const FieldTable<S> table{
      io::number_field("k1_per_s", &S::k1_per_s, io::non_negative("a gain >= 0"), "1/s", "k_1 of eq 3.28a"),
      io::number_field("alpha_b", &S::alpha_b, io::non_negative("a weight >= 0"), "", "weight of w_b in eq 3.27"),
      io::number_field("alpha_r", &S::alpha_r, io::non_negative("a weight >= 0"), "", "weight of w_r in eq 3.27"),
      io::word_field<S, QpDerivatives>(
          "derivatives", &S::derivatives,
          {{"finite_difference", QpDerivatives::FiniteDifference}, {"exact", QpDerivatives::Exact}},
          "eqs 3.25-3.26 with delta, or analytic"),
      io::number_field("fd_delta_rad", &S::fd_delta_rad, io::positive("delta > 0"), "rad", "delta of eqs 3.25-3.26"),
      io::number_field("regularization", &S::regularization, io::positive("a value > 0"), "",
                       "minimum eigenvalue of the convexified QP Hessian"),
      io::number_field("velocity_weight", &S::velocity_weight, io::non_negative("a weight >= 0"), "",
                       "w_v |u|^2 added to eq 3.27 (not in the thesis), per (rad/s)^2"),
  };
  return table;
}

namespace {

// null_space_manipulability's joints: at least one, indices >= 0, distinct (eq 2.67).
std::optional<FieldProblem> failed_joints_rule(const SqpObjectiveWeights& w, const io::FieldContext&) {
  if (!(w.null_space_manipulability > 0.0)) return std::nullopt;
  if (w.failed_joints.empty())
    return FieldProblem{"expected at least one failed joint for null_space_manipulability, got none"};
  for (std::size_t i = 0; i < w.failed_joints.size(); ++i) {
    const int j = w.failed_joints[i];
    if (j < 0) return FieldProblem{"expected joint indices >= 0, got " + std::to_string(j), static_cast<int>(i)};
    for (std::size_t l = 0; l < i; ++l)
      if (w.failed_joints[l] == j)
        return FieldProblem{"expected distinct failed joints, got joint index " + std::to_string(j) + " twice",
                            static_cast<int>(i)};
  }
  return std::nullopt;
}

std::optional<FieldProblem> avoidance_point_rule(const SqpObjectiveWeights& w, const io::FieldContext&) {
  if (!(w.avoidance > 0.0)) return std::nullopt;
  if (w.avoidance_link.empty()) return FieldProblem{"expected the link of the avoidance point, got none"};
  if (!w.avoidance_offset_m.allFinite()) return FieldProblem{"expected a finite offset of the avoidance point"};
  return std::nullopt;
}

}  // namespace

const FieldTable<SqpObjectiveWeights>& sqp_objective_fields() {
  using S = SqpObjectiveWeights;
  const auto weight = [](const char* key, double S::*member, const char* meaning) {
    return io::number_field(key, member, io::non_negative("a weight >= 0"), "", meaning);
  };
  static const FieldTable<S> table = [&] {
    FieldTable<S> t{
        weight("thesis", &S::thesis,
               "eq 3.83: (1 - alpha)(-w_b) + alpha (-w_r) of the first constraint; without constraints -w of the tip"),
        weight("tip_manipulability", &S::tip_manipulability,
               "-w(S J_e), the tip's Yoshikawa index (eq 2.49), position rows"),
        weight("joint_limit_distance", &S::joint_limit_distance,
               "-beta(theta), the joint-limit potential of Table 3.4 (0 at mid-range)"),
        weight("velocity_norm", &S::velocity_norm, "abs(u)^2 in (rad/s)^2: the minimum joint-velocity norm"),
        weight("relative_manipulability", &S::relative_manipulability,
               "-w_n = -det(S J_e J_e' S')^(1/3) / l_w^2, the tip's relative index (eq 2.51)"),
        weight("min_semi_axis", &S::min_semi_axis,
               "-sigma_min(S J_e) (m/rad), the smallest semi-axis of the tip's velocity ellipsoid"),
        weight("inverse_condition", &S::inverse_condition, "-sigma_min / sigma_max of S J_e, in [0, 1] (1: isotropic)"),
        weight("polytope_volume", &S::polytope_volume,
               "-vol of the tip's velocity polytope (eqs 2.52-2.54) for the velocity limits, (m/s)^3"),
        weight("extended_manipulability", &S::extended_manipulability,
               "-w_em (eq 2.66): the joint-limit penalties of eqs 2.62-2.64 on the side of the nearer limit"),
        weight("null_space_manipulability", &S::null_space_manipulability,
               "-w_rm = -w(J_wrm) / w(J) (eq 2.67) if the joints `failed_joints` failed; needs `failed_joints`"),
        weight("avoidance", &S::avoidance,
               "-abs(J_A (I - J_e^+ J_e))_F^2 (eq 2.60, m^2/rad^2) of the point `avoidance_point`; needs "
               "`avoidance_point`"),
        io::custom_field<S>("failed_joints", "list of joint names of the chain, distinct, at most n - 3", "none",
                            "the failed joints of `null_space_manipulability` (only with it)", failed_joints_rule),
        io::custom_field<S>("avoidance_point", "`{link: NAME, offset_m: [x, y, z]}` (or `offset_mm`; default 0)",
                            "none", "the point J_A of `avoidance`, on a link of the chain (only with it)",
                            avoidance_point_rule),
    };
    t.front().default_text = "1 (0 once `objective` is given)";
    return t;
  }();
  return table;
}

const FieldTable<SqpSettings>& sqp_fields() {
  using S = SqpSettings;
  static const FieldTable<S> table{
      io::number_field("alpha", &S::alpha, io::closed(0.0, 1.0, "alpha in [0, 1]"), "",
                       "eq 3.83: (1 - alpha)(-w_b) + alpha (-w_r)"),
      io::number_field("epsilon_radps", &S::epsilon_radps, io::positive("epsilon > 0"), "rad/s",
                       "trust box abs(u - u_prev) <= epsilon (the thesis gives no value)"),
      io::number_field("tolerance", &S::tolerance, io::open(0.0, 1.0, "a tolerance in (0, 1)"), "",
                       "KKT / equality tolerance"),
      io::integer_field("max_iterations", &S::max_iterations, 1, 1000000, "an integer in [1, 1000000]",
                        "SQP iterations per step"),
      io::number_field("time_budget_us", &S::time_budget_us, io::non_negative("a budget >= 0 us"), "us",
                       "wall-clock budget per step (0 = none)"),
      io::number_field("smoothing_weight", &S::smoothing_weight, io::non_negative("a weight >= 0"), "",
                       "optional w_s abs(u - u_prev)^2 (0 = eq 3.83 as printed)"),
      io::word_field<S, SqpBackend>(
          "backend", &S::backend,
          {{"own", SqpBackend::Own}, {"nlopt_slsqp", SqpBackend::NloptSlsqp}, {"pyopt_slsqp", SqpBackend::PyoptSlsqp}},
          "`pyopt_slsqp`: NLopt's SLSQP stopped as the thesis' pyOpt ran it (ACC 1e-6, MAXIT "
          "50, no second solve; `tolerance` and `max_iterations` do not apply; "
          "docs/methods.md)"),
      io::integer_field("horizon", &S::horizon, 1, 50, "a horizon of 1 to 50 periods",
                        "N periods planned ahead, the first command applied (receding-horizon SQP, docs/methods.md); "
                        "1 = eq 3.83"),
      io::number_field("horizon_metric", &S::horizon_metric, io::positive("a metric > 0"), "",
                       "mu of the SQP's starting Hessian mu I (+ the exact Hessian of the quadratic terms), every N "
                       "(docs/methods.md, \"The SQP\")"),
      io::number_field("latency_s", &S::latency_s, io::closed(0.0, 1.0, "a latency in [0, 1] s"), "s",
                       "the delay between reading the angles and the arm acting on the command: the SQP plans from "
                       "theta + latency_s u_prev at t + latency_s (0 = the thesis' law)"),
      io::number_field("velocity_lag_s", &S::velocity_lag_s, io::closed(0.0, 1.0, "a lag in [0, 1] s"), "s",
                       "how long the arm's joint velocity lags the command beyond what the plan models: planned "
                       "stage k keeps k (1e-6 + epsilon velocity_lag_s) rad inside the joint limits (N > 1; "
                       "docs/methods.md, \"Receding-horizon SQP\")"),
      io::number_field("tracking_gain_per_s", &S::tracking_gain_per_s, io::non_negative("a gain >= 0 1/s"), "1/s",
                       "k_e: the plan decays the tip's measured error by r = 1 - k_e T a period (stage k asks "
                       "e r^(k+1)) instead of cancelling it in one period (0 = the thesis' law; 1 / T and above: "
                       "the same)"),
      io::custom_field<S>("objective", "mapping of weights >= 0", "`{thesis: 1}`",
                          "the objective as a weighted sum of the terms below; a term not named has weight 0"),
  };
  return table;
}

void KcSettings::validate(int task_rows, const std::string& source, const std::string& key) const {
  io::validate_fields(kc_fields(), *this, {task_rows, 0}, source, key);
}

void QpSettings::validate(const std::string& source, const std::string& key) const {
  io::validate_fields(qp_fields(), *this, {}, source, key);
}

void SqpSettings::validate(const std::string& source, const std::string& key) const {
  io::validate_fields(sqp_fields(), *this, {}, source, key);
  io::validate_fields(sqp_objective_fields(), objective, {}, source, key + ".objective");
}

}  // namespace holotrack::control
