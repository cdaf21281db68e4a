"""The ManiSkill task HaisorOpenPart-v0, the render shim it runs behind, and the trial
picture."""

import math
import subprocess
import sys

import numpy as np
import pytest

from haisor_bench.errors import InputError
from tests.conftest import make_scene, cli

BIG = [(0, 0), (6, 0), (6, 6), (0, 6)]
DRESSER = ("dresser", "dresser-01", (2.0, 2.0), 0.0, (0.8, 0.85, 0.506))
WARDROBE = ("wardrobe", "wardrobe-04", (4.0, 2.0), 0.0, (0.6, 1.9, 0.606))


def test_the_shim_lets_maniskill_import_without_a_render_device():
    code = (
        "import sapien.render\n"
        "from haisor_bench.sim import render_shim\n"
        "device = render_shim.has_render_device()\n"
        "installed = render_shim.install()\n"
        "assert installed != device\n"
        "assert not render_shim.install()  # once is enough\n"
        "material = sapien.render.RenderMaterial(base_color=[1, 0, 0, 1])\n"
        "material.set_base_color([0, 1, 0, 1])\n"
        "import mani_skill.envs  # creates render materials as it registers its assets\n"
        "print('ok', device)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("ok")


@pytest.fixture(scope="module")
def make_env(library):
    import gymnasium as gym

    from haisor_bench.sim import maniskill_task  # noqa: F401  (registers the task)

    envs = []

    def make(scene, object_id, link, **kwargs):
        env = gym.make("HaisorOpenPart-v0", scene=scene, object_id=object_id, link=link, library=library,
                       obs_mode="state", sim_backend="cpu", render_backend="none", **kwargs)
        envs.append(env)
        return env

    yield make
    for env in envs:
        env.close()


def run_scripted(env, steps=200):
    from haisor_bench.sim.maniskill_task import ScriptedOpener

    env.reset(seed=0)
    opener = ScriptedOpener(env.unwrapped)
    opener.reset()
    info = {}
    for _ in range(steps):
        _, reward, _, _, info = env.step(opener.act())
        if bool(info["success"]):
            break
    return opener, info, float(reward)


@pytest.mark.parametrize("spec, link", [(DRESSER, "link_0"), (WARDROBE, "link_0")], ids=["drawer", "door"])
def test_the_scripted_controller_opens_a_free_part(make_env, spec, link):
    env = make_env(make_scene(BIG, [spec]), f"{spec[0]}_0", link)
    opener, info, reward = run_scripted(env)
    assert opener.grasp is not None
    assert bool(info["grasped"]) and bool(info["success"]), info
    assert float(info["open_fraction"]) >= 0.95
    assert reward > 4.0  # reach + 2 × fraction + 2 on success
    # A reset closes the part and lets go.
    env.reset(seed=0)
    assert env.unwrapped.open_fraction() < 1e-3 and env.unwrapped.attachment is None


def test_observations_and_actions(make_env):
    env = make_env(make_scene(BIG, [DRESSER]), "dresser_0", "link_1")
    obs, info = env.reset(seed=0)
    assert obs.shape == (1, 29 * 2 + 7 + 3 + 1)  # qpos, qvel, hand pose, handle, open fraction
    assert env.action_space.shape == (29,)
    assert float(info["open_fraction"]) == 0.0 and not bool(info["success"])


def test_a_blocked_drawer_stays_short(make_env):
    # A post 0.15 m in front of the drawer fronts: the part runs into it part way.
    fronts = 2.0 + 0.253 - 0.036
    scene = make_scene(BIG, [DRESSER, ("shelf", None, (1.7, fronts + 0.15 + 0.05), 0.0, (0.1, 1.5, 0.1))])
    env = make_env(scene, "dresser_0", "link_0")
    _, info, _ = run_scripted(env)
    assert not bool(info["success"]) and float(info["open_fraction"]) < 0.45


def test_physical_grasp_mode_never_locks_the_hand(make_env):
    env = make_env(make_scene(BIG, [DRESSER]), "dresser_0", "link_0", grasp="physical")
    _, info, _ = run_scripted(env, steps=60)
    assert not bool(info["grasped"])


def test_bad_parts_are_refused(make_env):
    with pytest.raises(InputError, match="no movable part"):
        make_env(make_scene(BIG, [DRESSER]), "dresser_0", "link_99")
    with pytest.raises(InputError, match="grasp must be"):
        make_env(make_scene(BIG, [DRESSER]), "dresser_0", "link_0", grasp="magnetic")


def test_manip_trace_draws_a_trial(tmp_path, library):
    from haisor_bench.scene import save_scene

    scene = make_scene(BIG, [("wardrobe", "wardrobe-04", (2.0, 1.0), 0.0, (0.6, 1.9, 0.606)),
                             ("cabinet", None, (2.6, 1.7), 0.0, (0.4, 1.0, 0.4))])
    path = tmp_path / "room.json"
    save_scene(scene, path)
    out = tmp_path / "trace.png"
    done = cli("manip-trace", path, "--part", "wardrobe_0/link_0", "--out", out)
    assert done.returncode == 0, done.stderr
    assert "wardrobe_0/link_0: p = " in done.stdout and out.stat().st_size > 20_000
    import cv2

    image = cv2.imread(str(out))
    assert image is not None and min(image.shape[:2]) > 400
    bad = cli("manip-trace", path, "--part", "wardrobe_0/link_7", "--out", out)
    assert bad.returncode == 2 and "movable parts: wardrobe_0/link_0" in bad.stderr
    bad = cli("manip-trace", path, "--part", "wardrobe_0", "--out", out)
    assert bad.returncode == 2 and "OBJECT/LINK" in bad.stderr


def test_the_trial_trace_follows_the_body(library):
    from haisor_bench.sim import trial_of

    scene = make_scene(BIG, [DRESSER])
    result, _ = trial_of(scene, library, "dresser_0", "link_0")
    trace = result.trace
    assert result.p >= 0.95 and {"stand", "stance", "base", "hand", "q"} <= set(trace)
    base, q = np.asarray(trace["base"]), np.asarray(trace["q"])
    assert base.shape[1] == 3 and len(base) == len(trace["hand"]) == len(q)
    assert np.all(np.diff(q) > -1e-3)  # the drawer only comes out
    # The person steps back (toward +z, away from the dresser) by about the drawer's travel.
    assert 0.2 < base[-1, 1] - base[0, 1] < 0.45
    assert math.isclose(trace["stand"][2], -math.pi / 2, abs_tol=1e-6)  # facing −z, square on
