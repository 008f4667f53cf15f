"""The model through Python against numpy: finite differences of FK for the Jacobian, rotations for omega."""
import numpy as np
import pytest

import holotrack


def random_q(robot, rng):
    return rng.uniform(robot.position_lower, robot.position_upper)


@pytest.fixture(scope="module")
def robot(source_dir):
    return holotrack.load_urdf(str(source_dir / "models/baxter/baxter_right_arm_thesis.urdf"), "base",
                               "thesis_end_effector")


def test_chain_and_limits(robot):
    assert robot.dof == 7
    assert robot.joint_names == ["right_s0", "right_s1", "right_e0", "right_e1", "right_w0", "right_w1", "right_w2"]
    assert robot.tip_link == "thesis_end_effector"
    # Table 4.1 as the thesis variant of the URDF carries it.
    np.testing.assert_allclose(robot.velocity_max, [2, 2, 2, 4, 4, 4, 4])
    np.testing.assert_allclose(robot.position_lower[0], -2.46)


def test_table_4_2_start_tip(robot):
    # The start tip of Table 4.2/4.3 the README quotes: (1072.25, -106.23, 328.28) mm.
    q = np.array([np.pi / 6, -np.pi / 6, np.pi / 3, np.pi / 4, -np.pi / 3, np.pi / 4, 0.0])
    np.testing.assert_allclose(robot.position(q) * 1000, [1072.25, -106.23, 328.28], atol=0.005)
    pose = robot.pose(q)
    np.testing.assert_allclose(pose[:3, 3], robot.position(q), atol=1e-15)
    np.testing.assert_allclose(pose[:3, :3] @ pose[:3, :3].T, np.eye(3), atol=1e-12)


@pytest.mark.parametrize("link,offset", [("", [0, 0, 0]), ("right_lower_elbow", [0.05, 0, 0]),
                                         ("right_wrist", [0.01, -0.02, 0.03])])
def test_jacobian_is_the_derivative_of_fk(robot, link, offset):
    # Central differences: error ~ h^2 |d3 p| ~ 1e-12 plus rounding ~ eps / h ~ 1e-10; the bound 1e-8 is 100x that.
    rng = np.random.default_rng(3)
    h = 1e-6
    for _ in range(20):
        q = random_q(robot, rng)
        J = robot.jacobian(q, link, offset)
        assert J.shape == (6, 7)
        for j in range(7):
            e = np.zeros(7)
            e[j] = h
            dp = (robot.position(q + e, link, offset) - robot.position(q - e, link, offset)) / (2 * h)
            np.testing.assert_allclose(J[:3, j], dp, atol=1e-8)
            # omega: R(q + h e_j) R(q - h e_j)^T = I + 2 h [omega]_x + O(h^2).
            Rp = robot.pose(q + e, link, offset)[:3, :3]
            Rm = robot.pose(q - e, link, offset)[:3, :3]
            S = (Rp @ Rm.T - Rm @ Rp.T) / (4 * h)  # skew part of R_+ R_-^T = I + 2 h [omega]_x + O(h^2)
            np.testing.assert_allclose(J[3:, j], [S[2, 1], S[0, 2], S[1, 0]], atol=1e-8)


def test_bad_input_raises(robot, source_dir):
    with pytest.raises(ValueError):
        robot.position(np.zeros(3))
    with pytest.raises(holotrack.Error, match="no_such_link"):
        holotrack.load_urdf(str(source_dir / "models/baxter/baxter_right_arm_thesis.urdf"), "base", "no_such_link")
