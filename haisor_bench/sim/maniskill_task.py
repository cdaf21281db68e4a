"""``HaisorOpenPart-v0``: a ManiSkill task for learning to open the drawers and doors of
benchmark rooms with the benchmark's humanoid.

Importing this module registers the task (and the ``haisor_g1`` agent) with ManiSkill.
It runs headless: the render shim is installed before ``mani_skill`` is imported.

    import gymnasium as gym
    from haisor_bench.sim import maniskill_task  # registers the task
    env = gym.make("HaisorOpenPart-v0", scene=scene, object_id="dresser_0", link="link_1",
                   obs_mode="state", sim_backend="cpu", render_backend="none")
"""

from __future__ import annotations

import math
import tempfile
from typing import Any

import numpy as np
import sapien
import torch

from haisor_bench import exact
from haisor_bench.sim import render_shim

render_shim.install()

from mani_skill.agents.base_agent import BaseAgent, Keyframe  # noqa: E402
from mani_skill.agents.controllers import PDJointPosControllerConfig  # noqa: E402
from mani_skill.agents.registration import register_agent  # noqa: E402
from mani_skill.envs.sapien_env import BaseEnv  # noqa: E402
from mani_skill.utils.registration import register_env  # noqa: E402
from mani_skill.utils.structs.types import SimConfig  # noqa: E402

from haisor_bench.assets import AssetLibrary  # noqa: E402
from haisor_bench.errors import InputError  # noqa: E402
from haisor_bench.geometry import Layout, standing_pose  # noqa: E402
from haisor_bench.geometry.manipulation import part_motion_world, part_world_frame  # noqa: E402
from haisor_bench.scene.model import Scene  # noqa: E402
from haisor_bench.sim.config import PhysicsConfig  # noqa: E402
from haisor_bench.sim.frames import points_to_sapien  # noqa: E402
from haisor_bench.sim.humanoid import BASE_JOINTS, Humanoid, HumanoidConfig, write_humanoid_urdf  # noqa: E402
from haisor_bench.sim.trial import GRASP_STANDOFF, PullController, attach, plan_grasp  # noqa: E402
from haisor_bench.sim.world import populate  # noqa: E402

_URDF_FOLDER = tempfile.TemporaryDirectory(prefix="haisor_bench-humanoid-")  # lives with the process
ATTACH_DISTANCE = 0.05  # m: in "attach" mode the hand takes the handle when this close (its fingers
# touch the face before the grasp point, 3 cm in front of it, is reached exactly)


@register_agent()
class HaisorG1(BaseAgent):
    """The benchmark's humanoid: the G1 upper body on a driven, crouching base with the
    human footprint (``haisor_bench.sim.humanoid``), joint-position controlled."""

    uid = "haisor_g1"
    urdf_path = write_humanoid_urdf(_URDF_FOLDER.name)
    fix_root_link = True
    load_multiple_collisions = False
    keyframes = dict(rest=Keyframe(pose=sapien.Pose(), qpos=np.zeros(29)))

    @property
    def _controller_configs(self):
        cfg = HumanoidConfig()
        names = [j.name for j in self.robot.get_active_joints()]
        base = [n in BASE_JOINTS for n in names]
        body = PDJointPosControllerConfig(
            names, lower=None, upper=None, normalize_action=False,
            stiffness=[cfg.base_stiffness if b else cfg.arm_stiffness for b in base],
            damping=[cfg.base_damping if b else cfg.arm_damping for b in base],
            force_limit=[1e10 if b else cfg.arm_force_limit for b in base])
        return dict(pd_joint_pos=dict(body=body, balance_passive_force=True))


@register_env("HaisorOpenPart-v0", max_episode_steps=200)
class HaisorOpenPartEnv(BaseEnv):
    """**Task description.** Open one drawer or door of a benchmark room with the
    humanoid, which starts at the part's standing point (0.5 m in front of its handle)
    with its arms at its sides. Actions are joint-position targets of the base (x, y,
    yaw, crouch), torso, arms and fingers.

    **Randomizations.** None: the room, the part and the start are given.

    **Success conditions.** The part opened to 95% of its travel.

    Args:
        scene: a ``haisor-scene/1`` scene.
        object_id, link: the part to open.
        grasp: "attach" (the hand takes the handle, locked as in the benchmark's trial,
            once it is within 5 cm of it) or "physical" (the fingers must hold it).
    """

    SUPPORTED_ROBOTS = ["haisor_g1"]
    SUPPORTED_REWARD_MODES = ("dense", "normalized_dense", "sparse", "none")

    def __init__(self, *args, scene: Scene, object_id: str, link: str, library: AssetLibrary | None = None,
                 grasp: str = "attach", robot_uids: str = "haisor_g1", **kwargs):
        if grasp not in ("attach", "physical"):
            raise InputError(f"grasp must be attach or physical, not {grasp!r}")
        self.room = scene
        self.library = library or AssetLibrary.bundled()
        self.layout = Layout(scene, self.library.parts)
        ids = self.layout.object_ids
        matches = [k for k, part in enumerate(self.layout.parts)
                   if part.link == link and ids[int(self.layout.part_owner[k])] == object_id]
        if not matches or self.layout.parts[matches[0]].joint is None:
            raise InputError(f"{scene.id}: no movable part {link!r} of object {object_id!r}")
        self.part_index = matches[0]
        self.grasp_mode = grasp
        self.attachment = None
        super().__init__(*args, robot_uids=robot_uids, **kwargs)

    @property
    def _default_sim_config(self):
        return SimConfig(sim_freq=round(1 / PhysicsConfig().timestep), control_freq=20)

    @property
    def _default_sensor_configs(self):
        return []

    @property
    def _default_human_render_camera_configs(self):
        return []

    def _load_agent(self, options: dict):
        super()._load_agent(options, sapien.Pose())

    def _load_scene(self, options: dict):
        self.world = populate(self.scene.sub_scenes[0], self.room, self.library)
        i = int(self.layout.part_owner[self.part_index])
        self.part = self.world.parts[(i, self.layout.parts[self.part_index].link)]
        self.world.keep_awake(self.part.articulation)
        self.humanoid = Humanoid(None, articulation=self.agent.robot._objs[0])

    def _initialize_episode(self, env_idx: torch.Tensor, options: dict):
        self._release()
        self.world.close_all()
        _, _, handle, normal = part_world_frame(self.layout, self.part_index)
        root, facing = standing_pose(handle, normal)
        q = self.humanoid.home(root[0], -root[1], -facing)
        self.agent.robot.set_qpos(torch.as_tensor(q[None], dtype=torch.float32))
        self.agent.robot.set_qvel(torch.zeros((1, len(q))))
        self.agent.controller.reset()

    # -- the part ---------------------------------------------------------------------
    def handle_pose(self) -> np.ndarray:
        """Where the hand takes the handle now (SAPIEN frame): just in front of it, moved
        with the part."""
        joint = self.layout.parts[self.part_index].joint
        obj_rot, obj_pos, handle, normal = part_world_frame(self.layout, self.part_index)
        rot_w, t_w = part_motion_world(joint, self.joint_value(), obj_rot, obj_pos)
        return points_to_sapien(exact.matmul(rot_w, handle + normal * GRASP_STANDOFF) + t_w)

    def qpos(self) -> np.ndarray:
        """The humanoid's joint positions."""
        return np.asarray(self.agent.robot.get_qpos()[0], dtype=float)

    def joint_value(self) -> float:
        return float(self.part.articulation.qpos[self.part.dof_index])

    def open_fraction(self) -> float:
        joint = self.layout.parts[self.part_index].joint
        sign = 1.0 if joint.opened >= joint.closed else -1.0
        return float(np.clip(sign * (self.joint_value() - joint.closed) / joint.travel, 0.0, 1.0))

    def _after_control_step(self):
        if self.grasp_mode == "attach" and self.attachment is None:
            tcp = self.humanoid.links["right_tcp_link"].entity_pose
            if exact.norm(np.asarray(tcp.p) - self.handle_pose()) < ATTACH_DISTANCE:
                obj_rot, *_ = part_world_frame(self.layout, self.part_index)
                self.attachment = attach(self.world, self.humanoid, self.part,
                                     self.layout.parts[self.part_index], obj_rot, tcp)

    def _release(self):
        if self.attachment is not None:
            self.attachment.release()
            self.attachment = None

    # -- ManiSkill's hooks ------------------------------------------------------------
    def evaluate(self):
        fraction = self.open_fraction()
        return {"open_fraction": torch.tensor([fraction]), "success": torch.tensor([fraction >= 0.95]),
                "grasped": torch.tensor([self.attachment is not None])}

    def _get_obs_extra(self, info: dict):
        tcp = self.humanoid.links["right_tcp_link"].entity_pose
        return {"tcp_pose": torch.as_tensor(np.concatenate([tcp.p, tcp.q])[None], dtype=torch.float32),
                "handle_pos": torch.as_tensor(self.handle_pose()[None], dtype=torch.float32),
                "open_fraction": torch.tensor([[self.open_fraction()]])}

    def compute_dense_reward(self, obs: Any, action: torch.Tensor, info: dict):
        tcp = np.asarray(self.humanoid.links["right_tcp_link"].entity_pose.p)
        reach = 1.0 - math.tanh(5.0 * float(exact.norm(tcp - self.handle_pose())))
        return torch.tensor([reach + 2.0 * self.open_fraction() + 2.0 * (self.open_fraction() >= 0.95)])

    def compute_normalized_dense_reward(self, obs: Any, action: torch.Tensor, info: dict):
        return self.compute_dense_reward(obs, action, info) / 5.0


class ScriptedOpener:
    """A scripted policy for ``HaisorOpenPart-v0`` in attach mode, the benchmark trial's
    controller through ManiSkill's actions: the grasp planned as the trial plans it
    (``plan_grasp``), the humanoid stepped there in joint space, then the trial's pull
    (``PullController``) once the hand holds the handle.

    Call ``reset`` after every ``env.reset``; ``act`` gives the next action. ``grasp`` is
    None where the trial could not reach the handle either.
    """

    def __init__(self, env: HaisorOpenPartEnv, max_joint_step: float = 0.08):
        self.env = env
        self.max_joint_step = max_joint_step  # rad (m for the base) per control step
        self.grasp = None
        self.controller = None
        self.waypoints: list[np.ndarray] = []

    def reset(self) -> None:
        env = self.env
        start = env.qpos()
        self.grasp = plan_grasp(env.world, env.humanoid, env.layout, env.part_index)
        env.humanoid.set_state(start)  # the planner's collision checks moved it
        env.world.close_all()
        self.controller = None
        self.waypoints = []
        if self.grasp is not None:
            for a, b in zip([start, self.grasp.ready, self.grasp.pre], [self.grasp.ready, self.grasp.pre, self.grasp.q]):
                steps = max(1, int(np.ceil(np.abs(b - a).max() / self.max_joint_step)))
                self.waypoints += [a + (b - a) * (t / steps) for t in range(1, steps + 1)]

    def act(self) -> np.ndarray:
        env = self.env
        if env.attachment is not None:
            if self.controller is None:
                self.controller = PullController(env.humanoid, env.layout, env.part_index, self.grasp,
                                                 env.attachment, ik_iterations=10)
            q, _ = self.controller.command(env.joint_value(), 1.0 / env.control_freq)
        elif self.waypoints:
            q = self.waypoints.pop(0)
        else:
            q = self.grasp.q if self.grasp is not None else env.qpos()
        return q.astype(np.float32)
