"""The humanoid's damped-least-squares IK, compiled with its kinematic chain: the trial
solves IK some ten thousand times a room, where numpy's per-call overhead cost twenty times
the kinematics themselves. The chain's forward kinematics and local Jacobian are those of
SAPIEN's Pinocchio model (equal to 1e-6, the float32 precision of SAPIEN's joint poses;
``tests/sim/test_ik.py``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from haisor_bench.exact import arctan2_scalar, sin_cos_scalar
from haisor_bench.spatial import quat_to_matrix

DAMPING = 1e-3  # λ² of (J Jᵀ + λ² I)
ROTATION_WEIGHT = 0.5  # the orientation error's weight against the position's (m per rad)
MAX_STEP = 0.2  # rad or m a joint moves in one iteration at most
FIXED, SLIDE, TURN = 0, 1, 2  # joint kinds of a chain


@dataclass(frozen=True)
class Chain:
    """The joints from an articulation's root to one link, root first: each joint's pose in
    its parent link and the inverse of its pose in its child link (4 × 4), its kind (PhysX
    joints slide along or turn about their frame's x axis) and the index of its
    coordinate in q (−1 for fixed joints)."""

    in_parent: np.ndarray
    child_inverse: np.ndarray
    kind: np.ndarray
    coordinate: np.ndarray

    @classmethod
    def of(cls, articulation, link) -> Chain:
        by_child = {id(j.child_link): j for j in articulation.get_joints()}
        active = [id(j) for j in articulation.active_joints]
        joints = []
        while link is not None:
            joints.append(by_child[id(link)])
            link = joints[-1].parent_link
        joints.reverse()
        kinds = [FIXED if j.type == "fixed" else SLIDE if j.type == "prismatic" else TURN for j in joints]
        return cls(np.array([_matrix(j.pose_in_parent) for j in joints]),
                   np.array([np.linalg.inv(_matrix(j.pose_in_child)) for j in joints]),
                   np.array(kinds, dtype=np.int64),
                   np.array([active.index(id(j)) if k != FIXED else -1 for j, k in zip(joints, kinds)],
                            dtype=np.int64))

    def pose(self, q: np.ndarray) -> np.ndarray:
        """The link's pose (4 × 4) in the root's frame."""
        return _kinematics(np.asarray(q, dtype=float), self.in_parent, self.child_inverse, self.kind,
                           self.coordinate)[0]

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        """The link's local Jacobian (6 × len(q): linear, then angular velocity, in the
        link's frame), as Pinocchio's ``compute_single_link_local_jacobian``."""
        return _kinematics(np.asarray(q, dtype=float), self.in_parent, self.child_inverse, self.kind,
                           self.coordinate)[1]

    def solve(self, q: np.ndarray, dofs: np.ndarray, lo: np.ndarray, hi: np.ndarray, target_p: np.ndarray,
              target_rot: np.ndarray, free_axis: np.ndarray, q_rest: np.ndarray, rest_gain: float,
              tolerance: tuple[float, float], iterations: int) -> tuple[np.ndarray, float, float]:
        """Up to ``iterations`` steps (``_step``) from a copy of ``q``; returns it with the
        errors of the last pose measured."""
        return _solve(np.array(q, dtype=float), dofs, lo, hi, target_p, target_rot, free_axis, q_rest,
                      rest_gain, tolerance[0], tolerance[1], iterations, self.in_parent, self.child_inverse,
                      self.kind, self.coordinate)


def _matrix(pose) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3], out[:3, 3] = quat_to_matrix(pose.q), pose.p
    return out


@njit(cache=True)
def _mm(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a @ b by loops: for these 3–6-wide matrices a BLAS call costs more than the product."""
    out = np.zeros((a.shape[0], b.shape[1]))
    for i in range(a.shape[0]):
        for k in range(a.shape[1]):
            if a[i, k] != 0.0:
                for j in range(b.shape[1]):
                    out[i, j] += a[i, k] * b[k, j]
    return out


@njit(cache=True)
def _mv(a: np.ndarray, v: np.ndarray) -> np.ndarray:
    out = np.zeros(a.shape[0])
    for i in range(a.shape[0]):
        for k in range(a.shape[1]):
            out[i] += a[i, k] * v[k]
    return out


@njit(cache=True)
def _dot(a: np.ndarray, b: np.ndarray) -> float:
    """a · b in one order: numba's np.dot calls BLAS, whose kernels follow the processor."""
    out = 0.0
    for i in range(a.shape[0]):
        out += a[i] * b[i]
    return out


@njit(cache=True)
def _solve_small(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """x with a x = b for a small square ``a`` by Gaussian elimination with partial pivoting
    (the same bits on every processor, where LAPACK's kernels differ)."""
    a, x = a.copy(), b.copy()
    n = a.shape[0]
    for col in range(n):
        pivot = col
        for row in range(col + 1, n):
            if abs(a[row, col]) > abs(a[pivot, col]):
                pivot = row
        for j in range(n):
            a[col, j], a[pivot, j] = a[pivot, j], a[col, j]
        x[col], x[pivot] = x[pivot], x[col]
        for row in range(col + 1, n):
            factor = a[row, col] / a[col, col]
            for j in range(col, n):
                a[row, j] -= factor * a[col, j]
            x[row] -= factor * x[col]
    for row in range(n - 1, -1, -1):
        total = x[row]
        for j in range(row + 1, n):
            total -= a[row, j] * x[j]
        x[row] = total / a[row, row]
    return x


@njit(cache=True)
def _kinematics(q, in_parent, child_inverse, kind, coordinate):
    """The chain's last link's pose (4 × 4, root frame) and local Jacobian (6 × len(q))."""
    pose = np.eye(4)
    n = len(kind)
    axes, origins = np.zeros((n, 3)), np.zeros((n, 3))
    motion = np.eye(4)
    for j in range(n):
        pose = _mm(pose, in_parent[j])
        if kind[j] != FIXED:
            axes[j], origins[j] = pose[:3, 0], pose[:3, 3]
            x = q[coordinate[j]]
            motion[:] = 0.0
            motion[0, 0] = motion[1, 1] = motion[2, 2] = motion[3, 3] = 1.0
            if kind[j] == SLIDE:
                motion[0, 3] = x
            else:
                s, c = sin_cos_scalar(x)
                motion[1, 1], motion[1, 2], motion[2, 1], motion[2, 2] = c, -s, s, c
            pose = _mm(pose, motion)
        pose = _mm(pose, child_inverse[j])
    rot_t, tip = pose[:3, :3].T.copy(), pose[:3, 3].copy()
    jacobian = np.zeros((6, len(q)))
    for j in range(n):
        if kind[j] == SLIDE:
            jacobian[:3, coordinate[j]] = _mv(rot_t, axes[j])
        elif kind[j] == TURN:
            jacobian[:3, coordinate[j]] = _mv(rot_t, np.cross(axes[j], tip - origins[j]))
            jacobian[3:, coordinate[j]] = _mv(rot_t, axes[j])
    return pose, jacobian


@njit(cache=True)
def _solve(q, dofs, lo, hi, target_p, target_rot, free_axis, q_rest, rest_gain, tol_pos, tol_ang, iterations,
           in_parent, child_inverse, kind, coordinate):
    pos_err = ang_err = np.inf
    for _ in range(iterations):
        pose, jacobian = _kinematics(q, in_parent, child_inverse, kind, coordinate)
        pos_err, ang_err, done = _step(q, dofs, lo, hi, pose[:3, 3].copy(), pose[:3, :3].copy(), target_p,
                                       target_rot, free_axis, jacobian, q_rest, rest_gain, tol_pos, tol_ang)
        if done:
            break
    return q, pos_err, ang_err


@njit(cache=True)
def rotation_vector(rot: np.ndarray) -> np.ndarray:
    """Axis × angle of a rotation matrix."""
    c = min(max((rot[0, 0] + rot[1, 1] + rot[2, 2] - 1) / 2, -1.0), 1.0)
    angle = arctan2_scalar(np.sqrt((1.0 - c) * (1.0 + c)), c)
    if angle < 1e-9:
        return np.zeros(3)
    if np.pi - angle < 1e-6:  # half a turn: R + I = 2 a aᵀ, whose largest column is along the axis a
        k = 0
        for i in range(1, 3):
            if rot[i, i] > rot[k, k]:
                k = i
        column = rot[:, k].copy()
        column[k] += 1.0
        return column / np.sqrt(_dot(column, column)) * angle
    axis = np.array([rot[2, 1] - rot[1, 2], rot[0, 2] - rot[2, 0], rot[1, 0] - rot[0, 1]])
    return axis / (2 * sin_cos_scalar(angle)[0]) * angle


@njit(cache=True)
def _step(q: np.ndarray, dofs: np.ndarray, lo: np.ndarray, hi: np.ndarray, hand_p: np.ndarray,
          rot: np.ndarray, target_p: np.ndarray, target_rot: np.ndarray, free_axis: np.ndarray,
          jacobian: np.ndarray, q_rest: np.ndarray, rest_gain: float, tol_pos: float,
          tol_ang: float) -> tuple[float, float, bool]:
    """Errors of the hand at ``hand_p`` turned by ``rot`` against the target, in the
    hand's frame, and — unless both are within a fifth of their tolerance (returns True)
    — one step of ``q[dofs]`` in place:

    .. math::
        \\Delta q = J^\\top (J J^\\top + \\lambda^2 I)^{-1} e
            + (I - J^\\top (J J^\\top + \\lambda^2 I)^{-1} J)\\, k (q_{rest} - q)

    with ``J`` the local Jacobian (rotation rows weighted, and with the ``free_axis``
    turn projected out of error and Jacobian when that axis is not zero), clipped to
    ``MAX_STEP`` and the joint limits. Returns (position error m, angle error rad, done)."""
    rot_t = rot.T.copy()
    e_pos = _mv(rot_t, target_p - hand_p)
    e_rot = rotation_vector(_mm(rot_t, target_rot))
    free = free_axis[0] != 0.0 or free_axis[1] != 0.0 or free_axis[2] != 0.0
    a = _mv(rot_t, free_axis)
    if free:
        e_rot = e_rot - a * _dot(a, e_rot)
    pos_err, ang_err = np.sqrt(_dot(e_pos, e_pos)), np.sqrt(_dot(e_rot, e_rot))
    if pos_err < tol_pos * 0.2 and ang_err < tol_ang * 0.2:
        return pos_err, ang_err, True
    k = len(dofs)
    jac = np.empty((6, k))
    for c in range(k):
        jac[:, c] = jacobian[:, dofs[c]]
    if free:
        projector = np.eye(3) - np.outer(a, a)
        jac[3:] = _mm(projector, jac[3:].copy())
    e = np.empty(6)
    e[:3], e[3:] = e_pos, ROTATION_WEIGHT * e_rot
    jac[3:] *= ROTATION_WEIGHT
    jac_t = jac.T.copy()
    jjt = _mm(jac, jac_t) + DAMPING * np.eye(6)
    rest = np.empty(k)
    for c in range(k):
        rest[c] = rest_gain * (q_rest[dofs[c]] - q[dofs[c]])
    step = _mv(jac_t, _solve_small(jjt, e))
    step += rest - _mv(jac_t, _solve_small(jjt, _mv(jac, rest)))
    for c in range(k):
        d = dofs[c]
        q[d] = min(max(q[d] + min(max(step[c], -MAX_STEP), MAX_STEP), lo[c]), hi[c])
    return pos_err, ang_err, False
