from dataclasses import replace

import numpy as np
from PIL import Image

from haisor_bench.raster import render_scenes
from haisor_bench.scene import Opening, save_scene
from tests.conftest import RECT, cli, make_scene

SCENE = make_scene(RECT, [("wardrobe", "wardrobe-02", (2.0, 0.4), 0.0, (1.5, 2.1, 0.66)),
                          ("dresser", "dresser-01", (3.5, 1.5), -1.5707963, (0.8, 0.85, 0.5)),
                          ("cabinet", None, (2.0, 1.2), 0.0, (0.6, 1.0, 0.4))])


def test_render_a_before_and_after_pair(tmp_path, library):
    out = render_scenes([SCENE, SCENE], library.parts, tmp_path / "pair.png", titles=["before", "after"])
    image = np.asarray(Image.open(out))
    assert image.shape[1] > image.shape[0] * 1.5  # two panels side by side
    assert image.std() > 10  # not blank


def test_render_cli(tmp_path):
    path = tmp_path / "s.json"
    save_scene(SCENE, path)
    result = cli("render", path, "--out", tmp_path / "one.png")
    assert result.returncode == 0, result.stderr
    assert Image.open(tmp_path / "one.png").size[0] > 400
    sheet = cli("render", path, "--channels", "--out", tmp_path / "channels.png")
    assert sheet.returncode == 0, sheet.stderr
    assert np.asarray(Image.open(tmp_path / "channels.png")).max() == 255
    bad = cli("render", path, "--out", tmp_path / "x.jpg")
    assert bad.returncode == 2


def _red_pixels(scene, library, tmp_path, name):
    image = np.asarray(Image.open(render_scenes([scene], library.parts, tmp_path / name, show_paths=False)))
    r, g, b = (image[..., k].astype(int) for k in range(3))
    return int(((r > 190) & (g < 70) & (b < 70)).sum())


def test_a_blocked_door_is_drawn_in_red(tmp_path, library):
    clear = replace(SCENE, objects=SCENE.objects[1:], openings=(Opening("door_0", "door", 0, 1.6, 0.9, 2.1, "in"),))
    blocked = replace(clear, objects=SCENE.objects)  # the wardrobe stands in front of the door
    assert _red_pixels(blocked, library, tmp_path, "blocked.png") > _red_pixels(clear, library, tmp_path, "clear.png") + 200
