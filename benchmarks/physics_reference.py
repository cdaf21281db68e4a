"""The physical trial as it was before it was made fast, for ``bench_manipulation`` to time
the trial against and compare outcomes with, part by part: the same trial code
(``haisor_bench.sim.trial``) on a humanoid whose URDF is written and parsed for every room,
whose IK runs in numpy on SAPIEN's Pinocchio model and whose drives are all set on every
step, in a world whose furniture is read from its files for every room and all woken
whenever the parts are closed."""

from __future__ import annotations

import tempfile

import numpy as np
import sapien

from haisor_bench.assets import AssetLibrary
from haisor_bench.assets.library import ModelGeometry
from haisor_bench.assets.partnet import link_visual_meshes, mesh_frames
from haisor_bench.assets.urdf import parse_urdf
from haisor_bench.scene.model import Scene
from haisor_bench.sim.config import PhysicsConfig
from haisor_bench.sim.humanoid import Humanoid, write_humanoid_urdf
from haisor_bench.sim.world import SimWorld, populate
from haisor_bench.spatial import quat_to_matrix


class ReferenceWorld(SimWorld):
    def keep_awake(self, articulation) -> None:
        pass

    def close_all(self) -> None:
        for art in self.articulations.values():
            art.set_qpos(np.zeros(art.dof))
            art.set_qvel(np.zeros(art.dof))


class _FilesEveryTime:
    """A library whose models' URDF and meshes are read whenever a world asks."""

    def __init__(self, library: AssetLibrary):
        self.library = library

    def model(self, model_id: str):
        return self.library.model(model_id)

    def geometry(self, model_id: str) -> ModelGeometry:
        path = self.library.model(model_id).path / "mobility.urdf"
        urdf = parse_urdf(path)
        return ModelGeometry(urdf, mesh_frames(urdf), link_visual_meshes(urdf, path))


def reference_world(scene: Scene, library: AssetLibrary, config: PhysicsConfig = PhysicsConfig()) -> ReferenceWorld:
    sim = sapien.Scene([sapien.physx.PhysxCpuSystem()])
    sim.set_timestep(config.timestep)
    world = populate(sim, scene, _FilesEveryTime(library), config)
    return ReferenceWorld(world.scene, world.articulations, world.parts, world.static_bodies)


class ReferenceHumanoid(Humanoid):
    def __init__(self, scene: sapien.Scene):
        with tempfile.TemporaryDirectory() as folder:
            loader = scene.create_urdf_loader()
            loader.fix_root_link = True
            (builder,), _, _ = loader.parse(write_humanoid_urdf(folder))
            for lb in builder.link_builders:
                lb.visual_records = []
            articulation = builder.build()
        super().__init__(None, articulation=articulation)  # drives set on every joint every step
        self.model = articulation.create_pinocchio_model()

    def tcp_pose(self, q: np.ndarray) -> sapien.Pose:
        self.model.compute_forward_kinematics(q)
        return self.model.get_link_pose(self.tcp)

    def solve_ik(self, q, target, q_rest, free_axis=None, iterations=30, rest_gain=0.1, tolerance=(0.005, 0.05),
                 base_fixed=False):
        q = q.astype(float).copy()
        dofs = self.ik_dofs[3:] if base_fixed else self.ik_dofs
        lo, hi = self.limits[dofs, 0], self.limits[dofs, 1]
        pos_err = ang_err = np.inf
        for _ in range(iterations):
            pose = self.tcp_pose(q)
            rot = quat_to_matrix(pose.q)
            target_rot = quat_to_matrix(target.q)
            e_pos = rot.T @ (np.asarray(target.p) - np.asarray(pose.p))
            e_rot = _rotation_vector(rot.T @ target_rot)
            if free_axis is not None:
                a = rot.T @ free_axis
                e_rot = e_rot - a * np.dot(a, e_rot)
            pos_err, ang_err = float(np.linalg.norm(e_pos)), float(np.linalg.norm(e_rot))
            if pos_err < tolerance[0] * 0.2 and ang_err < tolerance[1] * 0.2:
                break
            jac = self.model.compute_single_link_local_jacobian(q, self.tcp)[:, dofs]
            if free_axis is not None:
                projector = np.eye(3) - np.outer(a, a)
                jac = np.vstack([jac[:3], projector @ jac[3:]])
            e = np.concatenate([e_pos, 0.5 * e_rot])
            jac_w = np.vstack([jac[:3], 0.5 * jac[3:]])
            jjt = jac_w @ jac_w.T + 1e-3 * np.eye(6)
            step = jac_w.T @ np.linalg.solve(jjt, e)
            null = np.eye(len(dofs)) - jac_w.T @ np.linalg.solve(jjt, jac_w)
            step += null @ (rest_gain * (q_rest[dofs] - q[dofs]))
            q[dofs] = np.clip(q[dofs] + np.clip(step, -0.2, 0.2), lo, hi)
        return q, pos_err, ang_err


def _rotation_vector(rot: np.ndarray) -> np.ndarray:
    angle = np.arccos(np.clip((np.trace(rot) - 1) / 2, -1.0, 1.0))
    if angle < 1e-9:
        return np.zeros(3)
    axis = np.array([rot[2, 1] - rot[1, 2], rot[0, 2] - rot[2, 0], rot[1, 0] - rot[0, 1]])
    if np.pi - angle < 1e-6:
        w, v = np.linalg.eigh((rot + np.eye(3)) / 2)
        return v[:, np.argmax(w)] * angle
    return axis / (2 * np.sin(angle)) * angle
