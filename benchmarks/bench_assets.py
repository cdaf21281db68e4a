"""Time to load the whole bundled furniture library.

Prints the time of ``AssetLibrary`` loading every model (URDF, annotations, meshes, part
boxes), of SAPIEN building every model as an articulation, and, as the reference measured
in the same run, of reading the same meshes with trimesh.

    python -m benchmarks.bench_assets
"""

from __future__ import annotations

import time

import sapien
import trimesh

from haisor_bench.assets import AssetLibrary


def main() -> None:
    t0 = time.perf_counter()
    library = AssetLibrary()
    models = [library.model(i) for i in sorted(library.ids)]
    ours = time.perf_counter() - t0

    objs = sorted(library.directory.glob("*/textured_objs/*.obj"))
    t0 = time.perf_counter()
    for path in objs:
        trimesh.load(path, process=False)
    reference = time.perf_counter() - t0

    t0 = time.perf_counter()
    for model in models:
        scene = sapien.Scene([sapien.physx.PhysxCpuSystem()])
        loader = scene.create_urdf_loader()
        loader.fix_root_link = True
        builders, _, _ = loader.parse(str(model.path / "mobility.urdf"))
        for link in builders[0].link_builders:
            link.visual_records = []
        builders[0].build()
    physics = time.perf_counter() - t0

    parts = sum(len(m.parts) for m in models)
    print(f"models: {len(models)}  parts: {parts}  mesh files: {len(objs)}")
    print(f"AssetLibrary, every model:        {ours * 1e3:8.1f} ms")
    print(f"trimesh, the same meshes only:    {reference * 1e3:8.1f} ms  (reference)")
    print(f"ratio reference / ours:           {reference / ours:8.2f}")
    print(f"SAPIEN articulations, every model: {physics * 1e3:7.1f} ms")


if __name__ == "__main__":
    main()
