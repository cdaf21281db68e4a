"""The one place that patches SAPIEN: with no Vulkan device, creating a
``RenderMaterial`` raises, and ManiSkill creates them for every visual it loads. Installed
before ``mani_skill`` is imported, a stand-in that accepts and ignores everything lets
ManiSkill envs run headless (``render_backend="none"``); with a render device nothing is
changed."""

from __future__ import annotations

import sapien
import sapien.pysapien
import sapien.render
import sapien.wrapper.urdf_loader


class NoRenderMaterial:
    """Accepts any construction and attribute; renders nothing."""

    def __init__(self, *args, **kwargs):
        pass

    def __getattr__(self, name):
        return lambda *args, **kwargs: None

    def __setattr__(self, name, value):
        pass


def has_render_device() -> bool:
    try:
        sapien.render.RenderMaterial()
    except RuntimeError:
        return False
    return True


def install() -> bool:
    """Install the stand-in where SAPIEN looks the class up. Returns whether it did."""
    if sapien.render.RenderMaterial is NoRenderMaterial or has_render_device():
        return False
    for module in (sapien.render, sapien.pysapien.render, sapien.wrapper.urdf_loader):
        module.RenderMaterial = NoRenderMaterial
    return True
