// The Python module holotrack._core (pybind11): the model, the manipulability indexes with their gradients, the
// controllers' step, and closed-loop runs and sweeps of a scenario as numpy arrays. python/holotrack/__init__.py
// re-exports it; docstrings carry the units.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <map>
#include <memory>
#include <optional>
#include <string>

#include "holotrack/analysis/metrics.hpp"
#include "holotrack/analysis/sweep.hpp"
#include "holotrack/control/method.hpp"
#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"
#include "holotrack/io/study_file.hpp"
#include "holotrack/io/study_outputs.hpp"
#include "holotrack/analysis/study.hpp"
#include "holotrack/kinematics/forward.hpp"
#include "holotrack/kinematics/jacobian.hpp"
#include "holotrack/manipulability/constrained.hpp"
#include "holotrack/manipulability/indexes.hpp"
#include "holotrack/model/urdf.hpp"
#include "holotrack/sim/run.hpp"
#include "holotrack/version.hpp"

namespace py = pybind11;
using namespace holotrack;

namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void check_size(const Vector& q, int n, const char* what) {
  if (q.size() != n)
    throw py::value_error(std::string(what) + ": expected " + std::to_string(n) + " values, got " +
                          std::to_string(q.size()));
}

// A robot with the point helpers Python needs: a point is (link, offset in the link frame).
struct PyRobot {
  std::shared_ptr<const model::Robot> robot;

  model::PointOnLink point(const std::string& link, const Vector& offset) const {
    if (offset.size() != 3) throw py::value_error("offset_m: expected 3 values");
    return robot->point_on_link("p", link.empty() ? robot->tip_link() : link, offset);
  }
  kinematics::Workspace forward(const Vector& q) const {
    check_size(q, robot->dof(), "q");
    kinematics::Workspace ws(*robot);
    kinematics::compute_forward(*robot, q, ws);
    return ws;
  }
  RowMatrix pose(const Vector& q, const std::string& link, const Vector& offset) const {
    const kinematics::Workspace ws = forward(q);
    return kinematics::point_pose(ws, point(link, offset)).matrix();
  }
  Vector position(const Vector& q, const std::string& link, const Vector& offset) const {
    return kinematics::point_position_m(forward(q), point(link, offset));
  }
  RowMatrix jacobian(const Vector& q, const std::string& link, const Vector& offset) const {
    const kinematics::Workspace ws = forward(q);
    kinematics::Matrix6X J(6, robot->dof());
    kinematics::point_jacobian(*robot, ws, point(link, offset), J);
    return J;
  }
  py::tuple manipulability(const Vector& q, const std::string& link, const Vector& offset, bool position_only) const {
    kinematics::Workspace kin(*robot);
    check_size(q, robot->dof(), "q");
    const auto rows = position_only ? manipulability::JacobianRows::Position : manipulability::JacobianRows::Pose;
    manipulability::ManipulabilityWorkspace ws(manipulability::row_count(rows), robot->dof());
    Vector grad = Vector::Zero(robot->dof());
    const double w = manipulability::point_manipulability(*robot, q, kin, point(link, offset), rows, grad, ws);
    return py::make_tuple(w, grad);
  }
};

// A scenario with the pieces that must outlive controllers.
struct PyScenario {
  std::shared_ptr<io::Scenario> scenario;

  const control::MethodSpec& method(const std::string& name) const {
    const auto selected = sim::select_methods(*scenario, {name}, "method");
    return scenario->methods[selected.front()];
  }
};

struct PyController {
  std::shared_ptr<io::Scenario> scenario;  // keeps the robot and trajectory alive
  std::shared_ptr<task::TrackingProblem> problem;
  std::unique_ptr<control::Controller> controller;
  control::Command command;
  std::string label;
  double period_s;

  py::tuple step(const Vector& theta, double t_s, const Vector& u_prev) {
    check_size(theta, problem->dof(), "theta");
    check_size(u_prev, problem->dof(), "u_prev");
    controller->step(theta, t_s, u_prev, command);
    const control::StepInfo& i = command.info;
    py::dict info;
    info["status"] = control::to_string(i.status);
    info["iterations"] = i.iterations;
    info["tracking_residual_m"] = i.tracking_residual_m;
    info["constraint_residual"] = i.constraint_residual;
    info["solve_us"] = i.solve_us;
    info["guard_clipped"] = i.guard_clipped;
    return py::make_tuple(Vector(command.u), info);
  }
};

template <class M>
RowMatrix rows_of(const M& columns) {
  return columns.transpose();  // one row per sample
}

py::dict metrics_dict(const analysis::Metrics& m) {
  py::dict d;
  d["ise"] = Vector(m.ise);
  d["iae"] = Vector(m.iae);
  d["itae"] = Vector(m.itae);
  d["itse"] = Vector(m.itse);
  d["max_abs_error_axis_m"] = Vector(m.max_abs_error_axis_m);
  d["max_abs_error_m"] = m.max_abs_error_m;
  d["max_abs_error_without_offset_m"] = m.max_abs_error_without_offset_m;
  d["W_b"] = m.W_b;
  d["W_r"] = m.W_r;
  d["max_abs_vc_error"] = m.vc.max_abs;
  d["max_abs_vc_end_error"] = m.vc_end.max_abs;
  d["max_abs_vc_plant_error"] = m.vc_plant.max_abs;
  d["min_joint_margin_rad"] = m.min_joint_margin_rad;
  d["solve_us_median"] = m.solve_us.median_us;
  py::dict status;
  for (int s = 0; s < control::step_status_count; ++s)
    status[control::to_string(static_cast<control::StepStatus>(s))] = m.status_counts[static_cast<std::size_t>(s)];
  d["status_counts"] = status;
  return d;
}

py::dict log_dict(const sim::Log& log) {
  py::dict d;
  d["label"] = log.label;
  d["controller"] = log.controller;
  d["plant"] = log.plant;
  d["period_s"] = log.period_s;
  d["joint_names"] = log.joint_names;
  d["t_s"] = Vector(log.t_s);
  d["pd_m"] = rows_of(log.pd_m);
  d["pe_m"] = rows_of(log.pe_m);
  d["pm_m"] = rows_of(log.pm_m);
  d["e_m"] = rows_of(log.e_m);
  d["d_m"] = rows_of(log.d_m);
  d["vc"] = rows_of(log.vc);
  d["vc_end"] = rows_of(log.vc_end);
  d["vc_plant"] = rows_of(log.vc_plant);
  d["vd"] = rows_of(log.vd);
  d["w_b"] = Vector(log.w_b);
  d["w_r"] = Vector(log.w_r);
  d["theta_rad"] = rows_of(log.theta_rad);
  d["theta_meas_rad"] = rows_of(log.theta_meas_rad);
  d["u_radps"] = rows_of(log.u_radps);
  std::vector<std::string> status;
  for (const auto s : log.status) status.emplace_back(control::to_string(s));
  d["status"] = status;
  d["iterations"] = Eigen::VectorXi(log.iterations);
  d["solve_us"] = Vector(log.solve_us);
  d["metrics"] = metrics_dict(analysis::compute_metrics(log));
  return d;
}

PyScenario load(const std::string& path, const std::map<std::string, std::string>& overrides) {
  std::vector<std::pair<std::string, std::string>> pairs(overrides.begin(), overrides.end());
  return {std::make_shared<io::Scenario>(io::load_scenario(path, pairs))};
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "holotrack: trajectory tracking for redundant arms under holonomic constraints (KC, QP, SQP)";
  m.attr("__version__") = holotrack::version();  // the file VERSION
  py::register_exception<Error>(m, "Error", PyExc_ValueError);

  py::class_<PyRobot>(m, "Robot",
                      "A serial chain from URDF (immutable). Points are (link, offset_m in the link frame).")
      .def_property_readonly(
          "name", [](const PyRobot& r) { return r.robot->name(); }, "the robot's name in its URDF")
      .def_property_readonly(
          "dof", [](const PyRobot& r) { return r.robot->dof(); }, "n, the number of joints of the chain")
      .def_property_readonly(
          "joint_names",
          [](const PyRobot& r) {
            std::vector<std::string> names;
            for (const auto& j : r.robot->joints()) names.push_back(j.name);
            return names;
          },
          "the n joint names, base to tip (the order of q)")
      .def_property_readonly(
          "link_names",
          [](const PyRobot& r) {
            std::vector<std::string> names;
            for (const auto& l : r.robot->links()) names.push_back(l.link);
            return names;
          },
          "every link of the chain (fixed ones too), base to tip")
      .def_property_readonly(
          "base_link", [](const PyRobot& r) { return r.robot->base_link(); }, "the chain's first link (the base frame)")
      .def_property_readonly(
          "tip_link", [](const PyRobot& r) { return r.robot->tip_link(); }, "the chain's last link")
      .def_property_readonly(
          "position_lower", [](const PyRobot& r) { return Vector(r.robot->limits().position_lower); },
          "lower joint limits (rad, m for prismatic), n values")
      .def_property_readonly(
          "position_upper", [](const PyRobot& r) { return Vector(r.robot->limits().position_upper); },
          "upper joint limits (rad, m for prismatic), n values")
      .def_property_readonly(
          "velocity_max", [](const PyRobot& r) { return Vector(r.robot->limits().velocity_max); },
          "joint velocity limits (rad/s, m/s for prismatic), n values")
      .def("pose", &PyRobot::pose, "4x4 base-frame pose of the point at q (rad)", py::arg("q"), py::arg("link") = "",
           py::arg("offset_m") = Vector::Zero(3))
      .def("position", &PyRobot::position, "base-frame position (m) of the point at q", py::arg("q"),
           py::arg("link") = "", py::arg("offset_m") = Vector::Zero(3))
      .def("jacobian", &PyRobot::jacobian, "6 x n geometric Jacobian [v; omega] of the point, base frame", py::arg("q"),
           py::arg("link") = "", py::arg("offset_m") = Vector::Zero(3))
      .def("manipulability", &PyRobot::manipulability,
           "(w, dw/dq): Yoshikawa's w = sqrt(det J J^T) of the point (eq 2.49) with its exact gradient; position "
           "rows only by default",
           py::arg("q"), py::arg("link") = "", py::arg("offset_m") = Vector::Zero(3), py::arg("position_only") = true);

  m.def(
      "load_urdf",
      [](const std::string& path, const std::string& base, const std::string& tip) {
        return PyRobot{std::make_shared<const model::Robot>(model::load_urdf(path, {base, tip}))};
      },
      "the chain base_link -> tip_link of a URDF file", py::arg("path"), py::arg("base_link"), py::arg("tip_link"));
  m.def(
      "yoshikawa", [](const Matrix& J) { return manipulability::yoshikawa(J); },
      "w = sqrt(det(J J^T)) of any k x n matrix (eq 2.49)", py::arg("J"));

  py::class_<PyController>(m, "Controller", "One method of a scenario: step(theta, t, u_prev) -> (u, info)")
      .def_readonly("label", &PyController::label, "the method block's label")
      .def_readonly("period_s", &PyController::period_s, "T of the method (s): the block's own period_s or the task's")
      .def_property_readonly(
          "name", [](const PyController& c) { return c.controller->name(); },
          "the controller's kind and settings in one line")
      .def("step", &PyController::step,
           "u (rad/s) for the measured theta (rad) at t (s), u_prev the command of the last period; info has the "
           "status, iterations, residuals and the solve time",
           py::arg("theta"), py::arg("t_s"), py::arg("u_prev"))
      .def(
          "reset", [](PyController& c) { c.controller->reset(); }, "forget warm-start state");

  py::class_<PyScenario>(m, "Scenario", "A scenario file, loaded and validated (docs/scenario.md)")
      .def_property_readonly(
          "name", [](const PyScenario& s) { return s.scenario->name; }, "the scenario's name")
      .def_property_readonly(
          "source", [](const PyScenario& s) { return s.scenario->source; }, "the file it was loaded from")
      .def_property_readonly(
          "robot", [](const PyScenario& s) { return PyRobot{s.scenario->problem.robot}; },
          "the scenario's Robot (its model.urdf chain)")
      .def_property_readonly(
          "start_q", [](const PyScenario& s) { return Vector(s.scenario->start_q); },
          "theta(0), the start configuration (rad)")
      .def_property_readonly(
          "period_s", [](const PyScenario& s) { return s.scenario->problem.period_s; },
          "T, the control period of task.period_s (s)")
      .def_property_readonly(
          "duration_s", [](const PyScenario& s) { return s.scenario->duration_s; }, "the run's duration (s)")
      .def_property_readonly(
          "plant", [](const PyScenario& s) { return std::string(io::to_string(s.scenario->plant.kind)); },
          "plant.type: ideal, kinematic or mujoco")
      .def_property_readonly(
          "tip_link", [](const PyScenario& s) { return s.scenario->problem.robot->tip_link(); },
          "the link of the end-effector point")
      .def_property_readonly(
          "methods",
          [](const PyScenario& s) {
            std::vector<std::string> labels;
            for (const auto& mth : s.scenario->methods) labels.push_back(mth.label);
            return labels;
          },
          "the labels of the method blocks, in file order")
      .def(
          "desired",
          [](const PyScenario& s, double t) {
            Eigen::Vector3d p, v;
            s.scenario->problem.trajectory->evaluate(t, p, v);
            return py::make_tuple(Vector(p), Vector(v));
          },
          "(p_d, p_d') of the trajectory at t (m, m/s)", py::arg("t_s"))
      .def(
          "tip_position",
          [](const PyScenario& s, const Vector& q) {
            check_size(q, s.scenario->problem.dof(), "q");
            kinematics::Workspace ws(*s.scenario->problem.robot);
            kinematics::compute_forward(*s.scenario->problem.robot, q, ws);
            return Vector(kinematics::point_position_m(ws, s.scenario->problem.tip));
          },
          "the scenario's tip point at q (m, base frame)", py::arg("q"))
      .def(
          "indexes",
          [](const PyScenario& s, const Vector& q) {
            const task::TrackingProblem& p = s.scenario->problem;
            if (p.constraints.empty()) throw py::value_error("the scenario has no constraint: w_b and w_r need one");
            check_size(q, p.dof(), "q");
            kinematics::Workspace ws(*p.robot);
            kinematics::compute_forward(*p.robot, q, ws);
            manipulability::ConstrainedJacobian c(*p.robot, p.tip, p.constraints.front(), p.position_only);
            c.compute(ws, true);
            py::dict d;
            d["w_b"] = c.w_b();
            d["w_r"] = c.w_r();
            d["grad_w_b"] = Vector(c.grad_w_b());
            d["grad_w_r"] = Vector(c.grad_w_r());
            d["A"] = Matrix(c.constraint_rows());
            d["J_r"] = Matrix(c.constrained_jacobian());
            return d;
          },
          "w_b and w_r of the first constraint (eqs 2.68-2.69) with their exact gradients, A and J_r, at q",
          py::arg("q"))
      .def(
          "controller",
          [](const PyScenario& s, const std::string& method) {
            const control::MethodSpec& spec = s.method(method);
            auto problem = std::make_shared<task::TrackingProblem>(s.scenario->problem_for(spec));
            auto controller = control::make_controller(*problem, spec);
            const int n = problem->dof();
            const double T = problem->period_s;
            return PyController{s.scenario, problem, std::move(controller), control::Command(n), spec.label, T};
          },
          "the controller of a method block (a label or kc/qp/sqp)", py::arg("method"))
      .def(
          "run",
          [](const PyScenario& s, const std::vector<std::string>& methods) {
            py::dict out;
            for (const std::size_t i : sim::select_methods(*s.scenario, methods, "methods")) {
              std::optional<sim::Log> log;
              {
                py::gil_scoped_release release;
                log.emplace(sim::run(*s.scenario, s.scenario->methods[i], sim::default_controller_factory()));
              }
              out[py::str(log->label)] = log_dict(*log);
            }
            return out;
          },
          "closed-loop runs of the selected method blocks (all by default): {label: {t_s, e_m (N x 3), theta_rad "
          "(N x n), u_radps, w_b, w_r, ..., metrics}}",
          py::arg("methods") = std::vector<std::string>{})
      .def(
          "sweep",
          [](const PyScenario& s, const std::string& method, const std::vector<double>& a, const std::vector<double>& b,
             int jobs, double max_abs_error_m) {
            const control::MethodSpec& block = s.method(method);
            std::vector<control::MethodSpec> grid;
            switch (block.kind) {
              case control::MethodKind::Sqp: grid = analysis::alpha_grid(block, a); break;
              case control::MethodKind::Kc:
                grid = analysis::gain_grid(block, a, b.empty() ? std::vector<double>{block.kc.k_r} : b);
                break;
              case control::MethodKind::Qp:
                grid = analysis::qp_weight_grid(block, a, b.empty() ? std::vector<double>{block.qp.alpha_r} : b);
                break;
            }
            analysis::FeasibilityRule rule;
            rule.max_abs_error_m = max_abs_error_m;
            std::vector<analysis::SweepResult> results;
            {
              py::gil_scoped_release release;
              results = analysis::run_sweep(*s.scenario, grid, jobs, rule, sim::default_controller_factory());
            }
            const auto n = static_cast<Eigen::Index>(results.size());
            Vector first(n), second(n), W_b(n), W_r(n), error(n), error_no_offset(n);
            Eigen::Matrix<bool, Eigen::Dynamic, 1> feasible(n),
                pareto = Eigen::Matrix<bool, Eigen::Dynamic, 1>::Zero(n);
            for (Eigen::Index i = 0; i < n; ++i) {
              const auto& r = results[static_cast<std::size_t>(i)];
              switch (r.method.kind) {
                case control::MethodKind::Sqp:
                  first[i] = r.method.sqp.alpha;
                  second[i] = 0.0;
                  break;
                case control::MethodKind::Kc:
                  first[i] = r.method.kc.k_b;
                  second[i] = r.method.kc.k_r;
                  break;
                case control::MethodKind::Qp:
                  first[i] = r.method.qp.alpha_b;
                  second[i] = r.method.qp.alpha_r;
                  break;
              }
              W_b[i] = r.metrics.W_b;
              W_r[i] = r.metrics.W_r;
              error[i] = r.metrics.max_abs_error_m;
              error_no_offset[i] = r.metrics.max_abs_error_without_offset_m;
              feasible[i] = r.feasible();
            }
            for (const std::size_t i : analysis::pareto_by_label(results)) pareto[static_cast<Eigen::Index>(i)] = true;
            py::dict d;
            const bool sqp = block.kind == control::MethodKind::Sqp;
            d[sqp ? "alpha" : (block.kind == control::MethodKind::Kc ? "k_b" : "alpha_b")] = first;
            if (!sqp) d[block.kind == control::MethodKind::Kc ? "k_r" : "alpha_r"] = second;
            d["W_b"] = W_b;
            d["W_r"] = W_r;
            d["max_abs_error_m"] = error;
            d["max_abs_error_without_offset_m"] = error_no_offset;
            d["feasible"] = feasible;
            d["pareto"] = pareto;
            return d;
          },
          "one run per weight of a method block (sqp: alpha = a; kc: the grid k_b = a x k_r = b; qp: alpha_b = a x "
          "alpha_r = b) on `jobs` threads: arrays of the weights, W_b, W_r, max |e|, feasible and the Pareto set",
          py::arg("method"), py::arg("a"), py::arg("b") = std::vector<double>{}, py::arg("jobs") = 1,
          py::arg("max_abs_error_m") = 0.005);

  m.def("load_scenario", &load, "a scenario file with optional overrides {dotted.key: value} (holotrack run --set)",
        py::arg("path"), py::arg("overrides") = std::map<std::string, std::string>{});

  // Robustness studies (docs/study.md): a chunk is a pure function of (study file, k), so any executor runs it
  // (python/holotrack/study.py submits them to Dask); the outputs are assembled from the chunk files.
  m.def(
      "study_info",
      [](const std::string& path) {
        const analysis::Study study = io::load_study(path);
        py::dict d;
        d["chunks"] = study.chunks();
        d["runs"] = study.runs();
        d["points"] = study.points();
        d["seeds"] = study.seeds;
        d["chunk_runs"] = study.chunk_runs;
        d["header"] = io::study_json_header(study);
        return d;
      },
      "a study file's size: {chunks, runs, points, seeds, chunk_runs, header (the JSON line of runs.csv)}",
      py::arg("path"));
  m.def(
      "study_chunk",
      [](const std::string& path, std::size_t chunk) {
        py::gil_scoped_release release;
        return analysis::run_study_chunk(io::load_study(path), chunk);
      },
      "the text of chunk k's file (runs k*chunk_runs ...): the same bytes wherever it runs", py::arg("path"),
      py::arg("chunk"));
  m.def(
      "study_completed_chunks",
      [](const std::string& path, const std::string& dir) { return io::completed_chunks(io::load_study(path), dir); },
      "for each chunk, whether DIR/chunks holds it complete for this study", py::arg("path"), py::arg("dir"));
  m.def(
      "study_write_chunk",
      [](const std::string& dir, std::size_t chunk, const std::string& text) { io::write_chunk(dir, chunk, text); },
      "write chunk k's text to DIR/chunks/chunk_<k>.csv atomically", py::arg("dir"), py::arg("chunk"), py::arg("text"));
  m.def(
      "study_assemble",
      [](const std::string& path, const std::string& dir) {
        return io::summary_csv(io::assemble_study(io::load_study(path), dir));
      },
      "write DIR/runs.csv and DIR/summary.csv from the complete chunks and return summary.csv's text "
      "(holotrack.Error naming a missing chunk)",
      py::arg("path"), py::arg("dir"));
}
