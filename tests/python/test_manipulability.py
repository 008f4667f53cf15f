"""Manipulability indexes and their exact gradients against numpy: det, and finite differences."""
import numpy as np
import pytest

import holotrack


def test_yoshikawa_is_sqrt_det(experiment):
    rng = np.random.default_rng(1)
    for _ in range(20):
        J = rng.normal(size=(3, 7))
        assert holotrack.yoshikawa(J) == pytest.approx(np.sqrt(np.linalg.det(J @ J.T)), rel=1e-12)
    q = experiment.start_q
    J = experiment.robot.jacobian(q)
    w, _ = experiment.robot.manipulability(q)
    assert w == pytest.approx(np.sqrt(np.linalg.det(J[:3] @ J[:3].T)), rel=1e-12)
    # README: w (position) 0.32517 at the Table 4.2 start.
    assert w == pytest.approx(0.32517, abs=5e-6)


def central_difference(f, q, h=1e-6):
    g = np.zeros_like(q)
    for j in range(q.size):
        e = np.zeros_like(q)
        e[j] = h
        g[j] = (f(q + e) - f(q - e)) / (2 * h)
    return g


def test_gradient_of_w_matches_finite_differences(experiment):
    robot = experiment.robot
    rng = np.random.default_rng(2)
    for position_only in (True, False):
        for _ in range(10):
            q = rng.uniform(robot.position_lower, robot.position_upper)
            w, grad = robot.manipulability(q, position_only=position_only)
            fd = central_difference(lambda x: robot.manipulability(x, position_only=position_only)[0], q)
            # h^2 |d3 w| + eps / h: ~1e-10 on values of order 0.1
            np.testing.assert_allclose(grad, fd, atol=1e-8)


def test_constrained_indexes_and_gradients(experiment):
    # w_b and w_r of the elbow constraint (eqs 2.68-2.69), README values at the start, gradients against
    # central differences of the values themselves.
    q = experiment.start_q
    ix = experiment.indexes(q)
    assert ix["w_b"] == pytest.approx(0.000142249, rel=1e-5)
    assert ix["w_r"] == pytest.approx(0.137134, rel=1e-5)
    rng = np.random.default_rng(4)
    for _ in range(5):
        x = q + rng.uniform(-0.2, 0.2, size=q.size)
        ix = experiment.indexes(x)
        for key in ("w_b", "w_r"):
            fd = central_difference(lambda y: experiment.indexes(y)[key], x)
            scale = max(1.0, np.abs(fd).max())
            np.testing.assert_allclose(ix["grad_" + key], fd, atol=1e-7 * scale)
