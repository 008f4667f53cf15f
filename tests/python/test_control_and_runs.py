"""Controllers' step, run and sweep through Python against independent paths: a loop written here in numpy,
the CLI's summary.json, and single runs against the sweep."""
import json
import subprocess

import numpy as np
import pytest

import holotrack
from conftest import THESIS


def test_step_respects_limits_and_the_constraint(experiment):
    q = experiment.start_q
    for method in experiment.methods:
        c = experiment.controller(method)
        u, info = c.step(q, 0.0, np.zeros(7))
        assert info["status"] == "solved"
        assert np.all(np.abs(u) <= experiment.robot.velocity_max + 1e-12)
        if c.name == "kc":
            # KC meets D V_c = A u = v_d = 0 at the algorithm level (eq 3.28b reading, docs/methods.md).
            A = experiment.indexes(q)["A"]
            assert np.abs(A @ u[: A.shape[1]]).max() < 1e-12


def test_a_python_loop_on_an_ideal_arm_reproduces_run(source_dir):
    # theta_{k+1} = theta_k + T u_k written here; the library's run on the ideal plant must give the same angles.
    s = holotrack.load_scenario(str(THESIS / "scleronomic_simulation.yaml"), {"task.duration_s": "4"})
    assert s.plant == "ideal"
    label = s.methods[0]
    log = s.run([label])[label]
    c = s.controller(label)
    theta = s.start_q.copy()
    u_prev = np.zeros_like(theta)
    T = c.period_s
    for k in range(log["t_s"].size):
        np.testing.assert_allclose(theta, log["theta_rad"][k], atol=1e-12)
        u, _ = c.step(theta, k * T, u_prev)
        theta = theta + T * u
        u_prev = u
    pd, _ = s.desired(log["t_s"][-1])
    np.testing.assert_allclose(log["pd_m"][-1], pd, atol=1e-15)
    np.testing.assert_allclose(log["e_m"], log["pd_m"] - log["pe_m"], atol=1e-15)


def test_run_equals_the_cli_summary(cli, tmp_path):
    scenario = THESIS / "scleronomic_experiment.yaml"
    subprocess.run([cli, "run", str(scenario), "--out", str(tmp_path)], check=True, capture_output=True)
    summary = json.loads((tmp_path / "summary.json").read_text())
    logs = holotrack.run(scenario)
    assert sorted(logs) == sorted(m["label"] for m in summary["methods"])
    for m in summary["methods"]:
        log = logs[m["label"]]
        assert log["e_m"].shape == (m["rows"], 3)
        assert log["theta_rad"].shape == (m["rows"], 7)
        # Same scenario, same seed, deterministic loop: equal to the printing precision of the JSON (17 digits).
        np.testing.assert_allclose(log["metrics"]["ise"], m["ise"], rtol=1e-12)
        np.testing.assert_allclose(log["metrics"]["max_abs_error_axis_m"], m["max_abs_error_axis_m"], rtol=1e-12)
        assert log["metrics"]["W_b"] == pytest.approx(m["W_b"], rel=1e-12)
        assert log["metrics"]["W_r"] == pytest.approx(m["W_r"], rel=1e-12)
        assert log["metrics"]["status_counts"] == m["status_counts"]
        # ISE (eq 4.2) by the trapezoidal rule over the logged error, computed here.
        e = log["e_m"]
        dt = np.diff(log["t_s"])
        ise = ((e[1:] ** 2 + e[:-1] ** 2) / 2 * dt[:, None]).sum(axis=0)
        np.testing.assert_allclose(log["metrics"]["ise"], ise, rtol=1e-10)


def test_sweep_equals_single_runs():
    scenario = THESIS / "scleronomic_experiment.yaml"
    alphas = [0.2, 0.9]
    sw = holotrack.sweep(scenario, "sqp_a090", alphas, jobs=2, overrides={"task.duration_s": "5"})
    np.testing.assert_array_equal(sw["alpha"], alphas)
    for i, a in enumerate(alphas):
        one = holotrack.run(scenario, ["sqp_a090"],
                            overrides={"task.duration_s": "5", "methods.sqp_a090.alpha": str(a)})["sqp_a090"]
        assert sw["W_b"][i] == pytest.approx(one["metrics"]["W_b"], rel=1e-12)
        assert sw["max_abs_error_m"][i] == pytest.approx(one["metrics"]["max_abs_error_m"], rel=1e-12)
    assert sw["feasible"].dtype == bool


def test_mujoco_plant_from_python():
    logs = holotrack.run(THESIS / "scleronomic_experiment.yaml", ["kc_kb5_kr10"], plant="mujoco",
                         overrides={"task.duration_s": "5"})
    log = logs["kc_kb5_kr10"]
    assert log["plant"] == "mujoco"
    # KC on the MuJoCo arm (with its +-5 mm accuracy offset) stays within 5 mm + 1 mm of loop error.
    assert log["metrics"]["max_abs_error_m"] < 0.006


def test_errors_name_the_key():
    with pytest.raises(holotrack.Error, match="plant.type"):
        holotrack.run(THESIS / "scleronomic_experiment.yaml", plant="gazebo")
    path = str(THESIS / "scleronomic_experiment.yaml")
    with pytest.raises(holotrack.Error, match=r"plant.kv: expected 7 gains \(one per joint\), got 2"):
        holotrack.load_scenario(path, {"plant.type": "mujoco", "plant.kv": "[1, 2]"})
    with pytest.raises(holotrack.Error, match=r"plant.mjcf: no MuJoCo model"):
        holotrack.load_scenario(path, {"plant.type": "mujoco", "plant.mjcf": "nope.xml"})
    with pytest.raises(holotrack.Error, match=r"plant.timestep_s: expected a time step > 0"):
        holotrack.load_scenario(path, {"plant.type": "mujoco", "plant.timestep_s": "0"})
    with pytest.raises(holotrack.Error, match="no_such_method"):
        holotrack.run(THESIS / "scleronomic_experiment.yaml", ["no_such_method"])


def test_thesis_figure_script_writes_a_png(source_dir, tmp_path):
    import os
    import sys

    out = tmp_path / "figure.png"
    env = dict(os.environ)
    result = subprocess.run([sys.executable, str(source_dir / "examples/python/thesis_figure.py"), "--out", str(out)],
                            check=True, capture_output=True, text=True, env=env)
    assert "wrote" in result.stdout
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20000  # a drawn figure, not an empty canvas
    for label in ("kc_kb5_kr10", "kc_kb500_kr5", "sqp_a089", "sqp_a090"):
        assert label in result.stdout
