"""The humanoid's compiled kinematics and IK against SAPIEN's Pinocchio model, its drives,
and the world's sleeping furniture."""

import numpy as np
import pytest
import sapien

from haisor_bench.sim.humanoid import Humanoid
from haisor_bench.spatial import quat_to_matrix


@pytest.fixture(scope="module")
def humanoid():
    return Humanoid(sapien.Scene([sapien.physx.PhysxCpuSystem()]))


def test_the_chain_is_pinocchios_kinematics(humanoid):
    model = humanoid.articulation.create_pinocchio_model()
    rng = np.random.default_rng(0)
    lo, hi = humanoid.limits[:, 0], humanoid.limits[:, 1]
    for _ in range(20):
        q = rng.uniform(np.maximum(lo, -2), np.minimum(hi, 2))
        model.compute_forward_kinematics(q)
        pose = model.get_link_pose(humanoid.tcp)
        mine = humanoid.chain.pose(q)
        assert np.abs(mine[:3, 3] - pose.p).max() < 1e-6
        assert np.abs(mine[:3, :3] - quat_to_matrix(pose.q)).max() < 2e-6
        expected = model.compute_single_link_local_jacobian(q, humanoid.tcp)
        assert np.abs(humanoid.chain.jacobian(q) - expected).max() < 2e-6


def test_ik_reaches_a_pose_the_hand_had(humanoid):
    rng = np.random.default_rng(1)
    home = humanoid.home(0.0, 0.0, 0.0)
    for _ in range(5):
        q = home.copy()
        q[humanoid.ik_dofs[4:]] += rng.uniform(-0.4, 0.4, len(humanoid.ik_dofs) - 4)
        target = humanoid.tcp_pose(q)
        solved, pos_err, ang_err = humanoid.solve_ik(home, target, home, iterations=200, base_fixed=True)
        reached = humanoid.tcp_pose(solved)
        assert pos_err < 0.005 and ang_err < 0.05
        assert np.linalg.norm(np.asarray(reached.p) - target.p) < 0.005
        assert np.all(solved[:3] == home[:3])  # base_fixed: the planar base stays


def test_drives_set_only_what_changed_end_where_every_target_was_set(humanoid):
    q = humanoid.home(0.3, -0.2, 0.5)
    humanoid.drive(q, np.zeros_like(q))
    q2 = q.copy()
    q2[humanoid.ik_dofs[5:]] += 0.1
    humanoid.drive(q2, np.full_like(q2, 0.5))
    targets = np.array([float(np.ravel(j.drive_target)[0]) for j in humanoid.articulation.active_joints])
    speeds = np.array([float(np.ravel(j.drive_velocity_target)[0]) for j in humanoid.articulation.active_joints])
    assert np.allclose(targets, q2, atol=1e-6) and np.allclose(speeds, 0.5)
