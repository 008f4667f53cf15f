#include "holotrack/analysis/feasibility.hpp"

#include <algorithm>
#include <cmath>

namespace holotrack::analysis {

const char* to_string(FeasibilityKind kind) { return kind == FeasibilityKind::Thesis ? "thesis" : "strict"; }

const char* to_string(Rejection rejection) {
  switch (rejection) {
    case Rejection::None: return "";
    case Rejection::Steps: return "steps";
    case Rejection::Error: return "error";
    case Rejection::Constraint: return "constraint";
  }
  return "";
}

WindowMaxima window_maxima(const sim::Log& log, double start_s, double end_s) {
  WindowMaxima w;
  const int rows = log.rows();
  if (rows == 0) return w;
  const double from = log.t_s[0] + start_s, to = log.t_s[rows - 1] - end_s;
  for (int k = 0; k < rows; ++k) {
    if (log.t_s[k] < from || log.t_s[k] > to) continue;
    ++w.rows;
    // A NaN error is kept as NaN (std::max would drop it), so that the rule rejects the run.
    const double e = (log.e_m.col(k) + log.d_m.col(k)).cwiseAbs().maxCoeff();
    w.error_without_offset_m = std::isnan(e) ? e : std::max(w.error_without_offset_m, e);
    if (log.vc_plant.rows() > 0) {
      const double v = (log.vc_plant.col(k) - log.vd.col(k)).cwiseAbs().maxCoeff();
      w.vc_plant_error = std::isnan(v) ? v : std::max(w.vc_plant_error, v);
    }
  }
  return w;
}

const ConstraintError& enforced_constraint_error(const Metrics& metrics, control::MethodKind kind) {
  return kind == control::MethodKind::Sqp ? metrics.vc_end : metrics.vc;
}

Rejection judge(const Metrics& metrics, const WindowMaxima& window, control::MethodKind kind,
                const FeasibilityRule& rule) {
  if (rule.kind == FeasibilityKind::Thesis) {
    if (!(window.error_without_offset_m <= rule.max_abs_error_m)) return Rejection::Error;  // NaN too
    if (!(window.vc_plant_error <= rule.max_abs_vc_error)) return Rejection::Constraint;
    return Rejection::None;
  }
  if (metrics.count(control::StepStatus::Infeasible) > 0 || metrics.count(control::StepStatus::Fallback) > 0)
    return Rejection::Steps;
  if (!(metrics.max_abs_error_without_offset_m <= rule.max_abs_error_m)) return Rejection::Error;
  if (!(enforced_constraint_error(metrics, kind).max_abs <= rule.max_abs_vc_error)) return Rejection::Constraint;
  return Rejection::None;
}

}  // namespace holotrack::analysis
