"""``metrics SCENE.json|HOUSE.json``: the benchmark's metrics of one scene, or of a house."""

from __future__ import annotations

from pathlib import Path

from haisor_bench.assets import AssetLibrary
from haisor_bench.geometry import body_named, measured_manipulation
from haisor_bench.cli.common import add_assets_option, add_checkpoints_option, add_env_options, print_json
from haisor_bench.metrics import METRIC_SUITES, Rationality, compute_metrics, metric_suite
from haisor_bench.errors import InputError
from haisor_bench.metrics.others import SUITE_PARAMETERS
from haisor_bench.scene import load_scene
from haisor_bench.scene.house import is_house_file, load_house


def configure(parser) -> None:
    parser.add_argument("scene", type=Path, metavar="SCENE.json|HOUSE.json",
                        help="a haisor-scene/1 file, or a haisor-house/1 file (the house metrics)")
    parser.add_argument("--json", action="store_true", help="print JSON")
    add_env_options(parser, steps=False)
    parser.add_argument("--no-accuracy", action="store_true", help="leave out the rationality accuracy")
    parser.add_argument("--suite", choices=list(METRIC_SUITES), default="haisor",
                        help="whose metrics: this suite's, or PhyScene's or SceneEval's scene metrics, "
                             "re-implemented (default: %(default)s)")
    add_assets_option(parser)
    add_checkpoints_option(parser)


def run(args) -> int:
    library = AssetLibrary(args.assets)
    body = body_named(args.body)
    if is_house_file(args.scene):
        return _house(args, library, body)
    scene = load_scene(args.scene, asset_ids=library.ids)
    metrics = compute_metrics(scene, manip=args.manip, free_space_sampling=args.free_space_sampling,
                              library=library, accuracy=not args.no_accuracy,
                              rationality=Rationality("B", args.checkpoints), suite=args.suite, body=body)
    if args.json:
        print_json(metrics)
        return 0
    if args.suite != "haisor":
        print(f"{scene.id} ({scene.room_type}, {len(scene.objects)} objects): {args.suite} metrics")
        for m in metric_suite(args.suite).entries():
            value = metrics[m.name]
            print(f"  {m.heading:28s} {'n/a' if value is None else f'{value:.3f}'}")
        print(f"  ({SUITE_PARAMETERS[args.suite]})")
        return 0
    manip = metrics["movable_manipulation"]
    measured = measured_manipulation(body, args.manip)
    how = measured if measured == args.manip else \
        f"{measured}, the {body.name}'s reach: the physics humanoid is an adult"
    accuracy = metrics["accuracy"]
    print(f"{scene.id} ({scene.room_type}, {len(scene.objects)} objects)")
    print(f"  collision              {metrics['collision']:d}  (3 × {metrics['n_wall']} wall + {metrics['n_obj']} object)")
    print(f"  free space             {metrics['free_space']:.3f}  ({metrics['free_area']:.2f} m² reachable, "
          f"{args.body})")
    print(f"  movable manipulation   {'n/a' if manip is None else f'{manip:.3f}'}  "
          f"({metrics['n_movable']} movable parts, {how})")
    print(f"  accuracy               {'n/a' if accuracy is None else f'{accuracy:.1f}'}")
    for p in metrics["parts"]:
        print(f"    {p['object']:20s} {p['part']:8s} {p['joint']:6s} p = {p['p']:.2f}  ({p['reason']})")
    if metrics["openings"]:
        doors, windows = metrics["doors_blocked"], metrics["windows_blocked"]
        entrance, reach = metrics["entrance_free_space"], metrics["entrance_reach"]
        print(f"  doors blocked          {'n/a' if doors is None else doors}  "
              f"(swing blocked: {'n/a' if doors is None else metrics['door_swing_blocked']})")
        print(f"  windows blocked        {'n/a' if windows is None else windows}")
        print(f"  entrance free space    {'n/a' if entrance is None else f'{entrance:.3f}'}  "
              f"(objects with movable parts reached: {'n/a' if reach is None else f'{reach:.2f}'})")
        for o in metrics["openings"]:
            swing = "" if o["swing_blocked"] is None else f", swing {'blocked' if o['swing_blocked'] else 'clear'}"
            print(f"    {o['id']:20s} {o['kind']:8s} {'blocked' if o['blocked'] else 'clear':8s} "
                  f"occluded {o['occluded']:.2f}{swing}")
    return 0


def _house(args, library: AssetLibrary, body) -> int:
    from haisor_bench.metrics.house import HOUSE_METRICS, compute_house_metrics

    if args.suite != "haisor":
        raise InputError(f"--suite {args.suite} scores rooms: a house takes this suite's metrics")
    house = load_house(args.scene, asset_ids=library.ids)
    metrics = compute_house_metrics(house, args.manip, args.free_space_sampling, library, not args.no_accuracy,
                                    Rationality("B", args.checkpoints), body=body)
    if args.json:
        print_json(metrics)
        return 0
    print(f"{house.id} ({len(house.rooms)} rooms, {len(house.doors)} doors; {body.name}, manipulation by "
          f"{measured_manipulation(body, args.manip)})")
    for m in HOUSE_METRICS.entries():
        value = metrics[m.name]
        text = "n/a" if value is None else str(value) if isinstance(value, int) else f"{value:.{m.digits}f}"
        print(f"  {m.heading:28s} {text}")
    for room in metrics["rooms"]:
        manip = room["movable_manipulation"]
        print(f"    {room['room']:24s} {room['room_type']:10s} collision {room['collision']:d}  free space "
              f"{room['free_space']:.2f}  manipulation {'n/a' if manip is None else f'{manip:.2f}'}  "
              f"{'reached' if room['reached'] >= 0.5 else 'NOT REACHED'} from the entrance")
    missed = [f for f in metrics["fronts"] if f["reached"] < 0.5]
    for front in missed:
        print(f"    unreachable: {front['room']} / {front['object']}{' / ' + front['part'] if front['part'] else ''}")
    return 0
