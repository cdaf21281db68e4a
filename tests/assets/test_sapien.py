"""Every bundled model, and the format samples, load in SAPIEN as articulations with
the joints their mobility_v2.json declares."""

import json
import math

import numpy as np
import pytest

from haisor_bench.paths import bundled_library_dir, library_model_ids

sapien = pytest.importorskip("sapien")


def load_articulation(urdf):
    scene = sapien.Scene([sapien.physx.PhysxCpuSystem()])
    loader = scene.create_urdf_loader()
    loader.fix_root_link = True
    builders, _, _ = loader.parse(str(urdf))
    assert len(builders) == 1
    for link in builders[0].link_builders:
        link.visual_records = []  # no render device here
    return scene, builders[0].build()


def declared_joints(folder):
    entries = json.loads((folder / "mobility_v2.json").read_text())
    limits = []
    for e in entries:
        if e["joint"] not in ("hinge", "slider"):
            continue
        a, b = e["jointData"]["limit"]["a"], e["jointData"]["limit"]["b"]
        limits.append((math.radians(a), math.radians(b)) if e["joint"] == "hinge" else (a, b))
    return sorted(limits)


def model_folders():
    lib = bundled_library_dir()
    return [lib / m for m in sorted(library_model_ids(lib))]


def test_every_bundled_model_loads_with_its_declared_joints(fixtures):
    folders = model_folders() + [fixtures / "partnet_mobility" / m for m in ("92001", "8101")]
    assert len(folders) >= 62
    for folder in folders:
        scene, art = load_articulation(folder / "mobility.urdf")
        declared = declared_joints(folder)
        assert len(art.get_active_joints()) == len(declared), folder.name
        limits = sorted(map(tuple, art.get_qlimits().tolist()))
        assert np.allclose(limits, declared, atol=1e-6), folder.name
        art.set_root_pose(sapien.Pose([0, 0, 1]))
        for _ in range(20):
            scene.step()
        assert np.isfinite(art.qpos).all() and np.abs(art.qpos).max(initial=0) < 1e-3, folder.name


def test_free_parts_open_fully_under_a_drive():
    """No drawer or door of the library is blocked by its own furniture."""
    for folder in model_folders():
        scene, art = load_articulation(folder / "mobility.urdf")
        joints = art.get_active_joints()
        if not joints:
            continue
        scene.set_timestep(1 / 200)
        limits = art.get_qlimits()
        for joint, (_, hi) in zip(joints, limits):
            joint.set_drive_properties(stiffness=2000, damping=200)
            joint.set_drive_target(hi)
        for _ in range(600):
            scene.step()
        fraction = (art.qpos - limits[:, 0]) / (limits[:, 1] - limits[:, 0])
        assert fraction.min() > 0.97, (folder.name, fraction.round(3))
