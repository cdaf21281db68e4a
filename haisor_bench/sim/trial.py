"""The physical manipulation trial of one movable part, the three steps of paper §5.1.

The stand, grasp and pull rules are those of ``haisor_bench.geometry.manipulation``, shared
with the kinematic proxy; here physics decides what happens.

(a) **Stand.** The humanoid is placed at the standing point, square on or turned
    sideways; where its footprint penetrates furniture or a wall either way (PhysX
    contacts), the part scores 0.
(b) **Reach.** At the grasp stances, in order, with the base held still (footprint clear),
    IK (damped least squares on the humanoid's kinematic chain, ``sim.ik``) looks for
    the hand on the handle from several hand tilts; the move there from the standing point must be free of
    collisions, checked in PhysX along the way.
(c) **Pull.** The part is attached to the hand by a drive locked in every direction but a
    turn about the handle's axis (parallel to a hinge's axis, across a slider's), the
    hand's collisions with the part are filtered, and the hand rides the part's path: an
    arc for hinges, a segment for sliders. The command never runs more than 3 cm (0.08 rad)
    ahead of where the part measurably is, so a blocked part holds the body back too.
    Whole-body IK takes the base plan (``body_plan``) as its null-space target; joints
    are PD-driven with velocity feed-forward and gravity compensation.

``p`` is the part's achieved joint travel over its full travel, as physics lets it happen.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import sapien

from haisor_bench import exact
from haisor_bench.errors import HaisorError
from haisor_bench.geometry import Layout, body_plan, footprint_clear, grasp_stances, standing_pose
from haisor_bench.geometry.manipulation import part_motion_world, part_world_frame, stand_facing
from haisor_bench.sim.config import TrialConfig
from haisor_bench.sim.frames import Y_UP_TO_Z_UP, points_from_sapien, points_to_sapien
from haisor_bench.sim.humanoid import Humanoid
from haisor_bench.sim.world import MovablePart, SimWorld
from haisor_bench.spatial import matrix_to_quat, quat_to_matrix

GRASP_TILTS = (0.0, 30.0, -30.0, 55.0, 80.0, -55.0)  # degrees the fingers point down into the face
# Right-arm poses IK starts from: forearm forward, raised forward, reaching out sideways.
ARM_SEEDS = ({"right_shoulder_pitch_joint": -0.3, "right_shoulder_roll_joint": -0.2,
              "right_elbow_pitch_joint": 0.6},
             {"right_shoulder_pitch_joint": -1.2, "right_elbow_pitch_joint": 0.3},
             {"right_shoulder_pitch_joint": -0.6, "right_shoulder_roll_joint": -0.8,
              "right_elbow_pitch_joint": 0.8})
MAX_STANCES = 12  # clear grasp stances tried before a handle counts as out of reach
CROUCH_BELOW = (0.9, 0.2)  # m: handles lower than the first are taken crouching, fully at the second
GRASP_STANDOFF = 0.03  # m: the hand closes around the handle's bar, in front of the face
PRE_GRASP = 0.12  # m further out: the hand comes there first, then straight in
IGNORE_GRASPED = 2  # PhysX ignore-group bit shared by the hand and the part it holds


@dataclass
class TrialResult:
    p: float
    stand_ok: bool
    reason: str
    trace: dict = field(default_factory=dict)
    """Scene-frame record for pictures: "stand" and "stance" (x, z, facing) where it stood
    and grasped; every 50 ms of the pull, "base" (x, z, facing), "hand" (x, z) and "q"
    (the part's joint travel so far)."""


def run_trial(world: SimWorld, humanoid: Humanoid, layout: Layout, part_index: int,
              config: TrialConfig = TrialConfig()) -> TrialResult:
    """One part's trial in a world whose parts are closed; leaves them closed again. A
    simulation that fails or diverges fails the part, with the reason recorded."""
    try:
        result = _trial(world, humanoid, layout, part_index, config)
    except HaisorError:
        raise  # bad input is the caller's to report
    except Exception as exc:  # noqa: BLE001 - whatever breaks in one part's simulation fails that part alone
        return TrialResult(0.0, False, f"simulation failed: {type(exc).__name__}: {exc}")
    finally:
        world.keep_awake(None)
        world.close_all()
    if not math.isfinite(result.p):
        return TrialResult(0.0, False, "simulation failed: the part's travel is not finite", result.trace)
    return result


def _trial(world: SimWorld, humanoid: Humanoid, layout: Layout, k: int, cfg: TrialConfig) -> TrialResult:
    part = layout.parts[k]
    sim_part = world.parts[(int(layout.part_owner[k]), part.link)]
    world.keep_awake(sim_part.articulation)  # the rest of the room sleeps until touched
    # (a) Stand at the standing point, square on or turned sideways.
    root, facing = standing_pose(*part_world_frame(layout, k)[2:])
    trace = {"stand": [float(root[0]), float(root[1]), facing]}
    facing = stand_angle(world, humanoid, layout, k, cfg)
    if facing is None:
        return TrialResult(0.0, False, "cannot stand in front of the part", trace)
    trace["stand"][2] = facing
    # (b) Reach the handle from a grasp stance.
    grasp = plan_grasp(world, humanoid, layout, k, cfg)
    if grasp is None:
        return TrialResult(0.0, True, "cannot reach the handle", trace)
    trace["stance"] = [float(grasp.stance[0][0]), float(grasp.stance[0][1]), float(grasp.stance[1])]
    # (c) Attach and pull along the part's path.
    humanoid.set_state(grasp.q)
    attachment = attach(world, humanoid, sim_part, part, part_world_frame(layout, k)[0], grasp.hand_pose)
    try:
        result = _pull(world, humanoid, sim_part, PullController(humanoid, layout, k, grasp, attachment, cfg),
                       attachment, cfg)
    finally:
        attachment.release()
    result.trace = {**trace, **result.trace}
    return result


def stand_angle(world: SimWorld, humanoid: Humanoid, layout: Layout, k: int,
                cfg: TrialConfig = TrialConfig()) -> float | None:
    """The facing (scene frame) at which the humanoid fits at part ``k``'s standing point,
    square on or else turned sideways, or None: the shared stand rule, and no PhysX
    contact deeper than ``cfg.penetration``."""
    _, _, handle_w, normal_w = part_world_frame(layout, k)
    root, facing = standing_pose(handle_w, normal_w)
    for angle in (facing, facing + math.pi / 2):
        if (stand_facing(layout, root, angle, k) == angle
                and not _touching(world, humanoid, humanoid.home(root[0], -root[1], -angle), cfg)):
            return angle
    return None


@dataclass
class Grasp:
    """A planned grasp: the configurations the humanoid passes through (the step to the
    stance with its arms at its sides, the hand just in front of the handle, the hand on
    it), the hand's pose at the end, and the stance (root x, z and facing, scene frame)."""

    ready: np.ndarray
    pre: np.ndarray
    q: np.ndarray
    hand_pose: sapien.Pose
    stance: tuple


def plan_grasp(world: SimWorld, humanoid: Humanoid, layout: Layout, k: int,
               cfg: TrialConfig = TrialConfig()) -> Grasp | None:
    """The first grasp stance, tilt and arm seed that put the hand on part ``k``'s handle
    with a collision-free reach, or None. Checks move the humanoid; restore it after."""
    sim_part = world.parts[(int(layout.part_owner[k]), layout.parts[k].link)]
    _, _, handle_w, normal_w = part_world_frame(layout, k)
    handle_s, normal_s = points_to_sapien(handle_w), points_to_sapien(normal_w)
    ignore = {id(sim_part.component)}
    stances = [s for s in grasp_stances(handle_w, normal_w) if footprint_clear(layout, *s, k)]
    top, bottom = CROUCH_BELOW
    crouch = -humanoid.config.crouch * float(np.clip((top - handle_s[2]) / (top - bottom), 0, 1))
    for stance in stances[:MAX_STANCES]:
        root, facing = stance
        # A step to the stance, arms at the sides (its footprint is clear); then the hand to
        # just in front of the handle, and straight in: neither move may touch anything
        # but the handle's part.
        ready = humanoid.home(root[0], -root[1], -facing)
        ready[humanoid.index["base_lift_joint"]] = crouch
        for tilt in GRASP_TILTS:
            target = _hand_target(handle_s, normal_s, math.radians(tilt))
            approach = sapien.Pose(np.asarray(target.p) + np.asarray(normal_s) * PRE_GRASP, target.q)
            free = quat_to_matrix(target.q)[:, 0]
            for seed in ARM_SEEDS:
                q0 = ready.copy()
                for name, value in seed.items():
                    q0[humanoid.index[name]] = value
                q_pre, pos_err, ang_err = humanoid.solve_ik(q0, approach, q0, free_axis=free,
                                                            iterations=cfg.ik_iterations, base_fixed=True)
                if pos_err > 0.01 or ang_err > 0.1:
                    continue
                q, pos_err, ang_err = humanoid.solve_ik(q_pre, target, q_pre, free_axis=free,
                                                        iterations=cfg.ik_iterations, base_fixed=True)
                if pos_err > 0.01 or ang_err > 0.1:
                    continue
                path = [ready + (q_pre - ready) * t for t in (0.33, 0.67, 1.0)]
                path += [q_pre + (q - q_pre) * t for t in (0.5, 1.0)]
                if all(not _touching(world, humanoid, waypoint, cfg, ignore) for waypoint in path):
                    return Grasp(ready, q_pre, q, humanoid.tcp_pose(q), stance)
    return None


def _touching(world: SimWorld, humanoid: Humanoid, q: np.ndarray, cfg: TrialConfig,
              ignore: set | None = None) -> bool:
    """Whether the humanoid in configuration ``q`` penetrates furniture or a wall: one
    physics step with everything held still, then the state is restored."""
    humanoid.set_state(q)
    world.scene.step()
    mine = {id(link) for link in humanoid.articulation.links}
    hit = False
    for contact in world.scene.get_contacts():
        a, b = contact.bodies
        if (id(a) in mine) == (id(b) in mine):
            continue
        other = b if id(a) in mine else a
        if ignore and id(other) in ignore:
            continue
        if any(point.separation < -cfg.penetration for point in contact.points):
            hit = True
            break
    humanoid.set_state(q)
    world.close_all()
    return hit


def _hand_target(handle_s: np.ndarray, normal_s: np.ndarray, tilt: float) -> sapien.Pose:
    """The fingers (tcp x) into the pulled face, tilted down by ``tilt``, thumb side up;
    the hand just in front of the face."""
    n = np.array([normal_s[0], normal_s[1], 0.0])
    n = n / exact.norm(n) if exact.norm(n) > 0.5 else np.array([0.0, 0.0, 1.0])
    x = -n * math.cos(tilt) + np.array([0.0, 0.0, -1.0]) * math.sin(tilt)
    x /= exact.norm(x)
    # Thumb up; with the fingers pointing down into a lid, the thumb toward the person's
    # facing (the scene's −z, a lid being approached from the front: SAPIEN's +y).
    up = np.array([0.0, 0.0, 1.0]) if abs(x[2]) < 0.95 else (-n if abs(n[2]) < 0.5 else np.array([0.0, 1.0, 0.0]))
    z = up - x * exact.dot(up, x)
    z /= exact.norm(z)
    position = np.asarray(handle_s) + np.asarray(normal_s) * GRASP_STANDOFF
    return sapien.Pose(position, matrix_to_quat(np.column_stack([x, np.cross(z, x), z])))


@dataclass
class Attachment:
    """The hand locked to a part (free to turn about the handle's axis), the hand's
    collisions with the part filtered; ``release`` undoes both."""

    drive: sapien.physx.PhysxDriveComponent | None
    saved_groups: list
    hand_pose: sapien.Pose  # the hand's pose when it took the handle
    handle_axis: np.ndarray  # SAPIEN frame

    def let_go(self) -> None:
        """Open the hand: the lock goes, the filtered collisions stay until ``release``."""
        if self.drive is not None:
            self.drive.entity.remove_component(self.drive)  # the drive lives on the part's entity
            self.drive = None

    def release(self) -> None:
        self.let_go()
        for shape, groups in self.saved_groups:
            shape.set_collision_groups(groups)


def attach(world: SimWorld, humanoid: Humanoid, sim_part: MovablePart, part, obj_rot: np.ndarray,
           hand_pose: sapien.Pose) -> Attachment:
    """Lock the hand, now at ``hand_pose``, to the part: every direction held but a turn
    about the handle's axis, parallel to a hinge's axis or across a slider's (§5.1)."""
    axis = exact.matmul(obj_rot, np.asarray(part.joint.direction))
    if part.joint.type == "hinge":
        handle_axis = axis
    elif abs(axis[1]) < 0.9:
        handle_axis = np.cross(axis, [0.0, 1.0, 0.0])  # a drawer's bar runs across its slide
    else:
        handle_axis = exact.matmul(obj_rot, np.array([1.0, 0.0, 0.0]))
    handle_axis = points_to_sapien(handle_axis / exact.norm(handle_axis))
    frame = _frame_with_x(handle_axis, hand_pose.p)
    drive = world.scene.create_drive(humanoid.links["right_tcp_link"], hand_pose.inv() * frame,
                                     sim_part.component, sim_part.component.entity_pose.inv() * frame)
    for set_limit in (drive.set_limit_x, drive.set_limit_y, drive.set_limit_z):
        set_limit(0.0, 0.0)
    drive.set_limit_cone(0.0, 0.0)
    return Attachment(drive, _ignore_grasped(humanoid, sim_part), hand_pose, handle_axis)


def _frame_with_x(x_axis: np.ndarray, position) -> sapien.Pose:
    x = x_axis / exact.norm(x_axis)
    helper = np.array([0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    y = np.cross(helper, x)
    y /= exact.norm(y)
    return sapien.Pose(np.asarray(position, dtype=np.float32), matrix_to_quat(np.column_stack([x, y, np.cross(x, y)])))


def _ignore_grasped(humanoid: Humanoid, sim_part: MovablePart):
    """Filter the hand's collisions with the part it holds (PhysX ignore groups: same id,
    a shared bit). Returns what to restore."""
    saved = []
    identity = humanoid.hand_shapes[0].collision_groups[3]
    for shape in humanoid.hand_shapes:
        g = list(shape.collision_groups)
        saved.append((shape, g))
        shape.set_collision_groups([g[0], g[1], g[2] | IGNORE_GRASPED, g[3]])
    for shape in sim_part.component.collision_shapes:
        g = list(shape.collision_groups)
        saved.append((shape, g))
        shape.set_collision_groups([g[0], g[1], IGNORE_GRASPED, identity])
    return saved


class PullController:
    """Step (c)'s command: the hand rides on the part, the part's motion applied to its
    grasp, never more than the lead ahead of where the part measurably is; whole-body IK
    with the base plan (``body_plan``) as the null-space target."""

    def __init__(self, humanoid: Humanoid, layout: Layout, k: int, grasp: Grasp, attachment: Attachment,
                 cfg: TrialConfig = TrialConfig(), ik_iterations: int = 3):
        self.humanoid = humanoid
        self.ik_iterations = ik_iterations
        self.part = layout.parts[k]
        self.obj_rot, self.obj_pos, _, _ = part_world_frame(layout, k)
        self.grasp = grasp
        self.hand0 = attachment.hand_pose
        self.handle_axis = attachment.handle_axis
        joint = self.part.joint
        self.lead = cfg.lead_hinge if joint.type == "hinge" else cfg.lead_slider
        self.sign = 1.0 if joint.opened >= joint.closed else -1.0
        self.q_target = grasp.q.copy()

    def done(self, joint_value: float) -> float:
        """The joint travel made so far."""
        return self.sign * (joint_value - self.part.joint.closed)

    def command(self, joint_value: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Joint targets and velocities for the next ``dt`` seconds, given the part's
        measured joint value."""
        joint = self.part.joint
        q_cmd = joint.closed + self.sign * min(self.done(joint_value) + self.lead, joint.travel)
        rot_w, t_w = part_motion_world(joint, q_cmd, self.obj_rot, self.obj_pos)
        rot_s = exact.matmul(exact.matmul(Y_UP_TO_Z_UP, rot_w), Y_UP_TO_Z_UP.T)
        hand_p = exact.matmul(rot_s, np.asarray(self.hand0.p)) + points_to_sapien(t_w)
        target = sapien.Pose(hand_p.astype(np.float32),
                             matrix_to_quat(exact.matmul(rot_s, quat_to_matrix(self.hand0.q))).astype(np.float32))
        # The base goes with the part, from where it grasped (x, y, yaw; SAPIEN y is −z).
        plan, facing = body_plan(self.part, self.obj_rot, self.obj_pos, *self.grasp.stance, q_cmd)
        q_rest = self.q_target.copy()
        q_rest[:3] = plan[0], -plan[1], -facing
        q_new, _, _ = self.humanoid.solve_ik(self.q_target, target, q_rest, free_axis=self.handle_axis,
                                             iterations=self.ik_iterations, rest_gain=0.5)
        velocity = (q_new - self.q_target) / dt
        self.q_target = q_new
        return q_new, velocity


def _pull(world: SimWorld, humanoid: Humanoid, sim_part: MovablePart, controller: PullController,
          attachment: Attachment, cfg: TrialConfig) -> TrialResult:
    dt = world.scene.timestep
    travel = controller.part.joint.travel
    art = humanoid.articulation
    part_art = sim_part.articulation
    best, still = 0.0, 0.0
    trace = {"base": [], "hand": [], "q": []}

    def step(count: int, holding: bool = True) -> None:
        value = float(part_art.qpos[sim_part.dof_index])
        humanoid.drive(*(controller.command(value, dt) if holding else
                         (controller.q_target, np.zeros_like(controller.q_target))))
        art.set_qf(art.compute_passive_force(gravity=True, coriolis_and_centrifugal=False))
        world.scene.step()
        if not np.isfinite(art.qpos).all():
            raise RuntimeError("the simulation diverged (NaN)")
        if count % 5 == 0:
            trace["base"].append([float(art.qpos[0]), -float(art.qpos[1]), -float(art.qpos[2])])
            hand = points_from_sapien(np.asarray(humanoid.links["right_tcp_link"].entity_pose.p))
            trace["hand"].append(hand[[0, 2]].tolist())
            trace["q"].append(controller.done(value))

    steps = int(cfg.max_time / dt)
    for n in range(steps):
        fraction = controller.done(float(part_art.qpos[sim_part.dof_index])) / travel
        if fraction >= 0.999:
            break
        if fraction > best + cfg.stall_progress:
            best, still = fraction, 0.0
        else:
            still += dt
            if still > cfg.stall_time:
                break
        step(n)
    if controller.done(float(part_art.qpos[sim_part.dof_index])) / travel < 0.999:
        attachment.let_go()  # the person stands still and lets go: the travel the part keeps
        for n in range(steps, steps + int(round(cfg.settle_time / dt))):
            step(n, holding=False)
    final = controller.done(float(part_art.qpos[sim_part.dof_index])) / travel
    p = float(np.clip(final, 0.0, 1.0))
    return TrialResult(p, True, "opened" if p >= 0.999 else "stopped", trace)
