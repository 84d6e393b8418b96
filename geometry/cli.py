"""``secplan geometry ...`` and ``secplan perceive``: the plugin's command line.

``register`` only builds parsers; open3d, scipy and the reasoning load inside the handlers.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from secplan import readers
from secplan.errors import InputError

DIRECTIONS_EXAMPLES = """\
examples:
  secplan geometry directions cup.ply box.ply            # cones and free direction, readable
  secplan geometry directions cup.ply box.ply --json     # {"blocked": [...], "free": [x, y, z]}
  secplan geometry directions a.pcd b.pcd --radius 0.15 --k 8 --method normals
"""

SYNTH_EXAMPLES = """\
examples:
  secplan geometry synth scene1 --seed 1                 # one PLY per object + truth.yaml
  secplan geometry synth scene2 --groups tower,holder --views 2 --noise 1.5
  secplan geometry synth scene3 --npz                    # one labelled cloud scene.npz instead
"""

PERCEIVE_EXAMPLES = """\
examples:
  secplan geometry synth demo --seed 3 && secplan perceive demo -o demo/scene.yaml
  secplan perceive clouds/                 # NAME.ply / NAME.pcd per object, optional supports.txt
  secplan perceive scene.npz --radius 0.12 # one labelled cloud (points, labels[, names])
  secplan perceive scenes/ -o perceived/ --jobs 2 --results perceive.jsonl  # perceived/NAME.yaml
  secplan perceive clouds/ -o scene.yaml --force   # replace a scene.yaml written before
  secplan perceive demo --render overlay.png --truth demo/truth.yaml   # picture + P/R/F1
  secplan perceive demo --truth demo/truth.yaml --json -o demo/scene.yaml
"""


def _number(cast: type, ok, need: str):
    """An argparse ``type``: ``cast(text)`` that ``ok`` accepts, else a message saying ``need``."""
    def parse(text: str):
        try:
            v = cast(text)
        except ValueError:
            noun = "an integer" if cast is int else "a number"
            raise argparse.ArgumentTypeError(f"not {noun}: {text!r}") from None
        if not ok(v):
            raise argparse.ArgumentTypeError(f"must be {need}, got {text!r}")
        return v
    return parse


_positive = _number(float, lambda v: 0 < v < float("inf"), "a positive number")
_non_negative = _number(float, lambda v: 0 <= v < float("inf"), "a non-negative number")
_positive_int = _number(int, lambda v: v >= 1, "at least 1")


def _cloud_files(folder: Path) -> list[Path]:
    """The files of a ``perceive`` source folder (or folder of scene folders) it reads."""
    keep = (".ply", ".pcd", ".npy", ".npz")
    out = []
    for f in sorted(folder.iterdir()):
        if f.is_dir():
            out += [g for g in sorted(f.iterdir()) if g.suffix.lower() in keep
                    or g.name == "supports.txt"]
        elif f.suffix.lower() in keep or f.name == "supports.txt":
            out.append(f)
    return out


def register(subparsers, common) -> None:
    """Add ``geometry directions``, ``geometry synth`` and ``perceive``."""
    g = subparsers.add_parser(
        "geometry", help="3D geometric reasoning on point clouds (blocked/free directions)",
        description="Geometric reasoning of the thesis (Sec. 3.2.3) on point clouds.",
        epilog=DIRECTIONS_EXAMPLES + "\n" + SYNTH_EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    g.set_defaults(func=lambda args: (g.print_help(), 2)[1])
    gsub = g.add_subparsers(dest="geometry_command", metavar="SUBCOMMAND")

    d = gsub.add_parser(
        "directions", help="blocked cones and free approach direction of A w.r.t. B",
        description="Directions in which object A cannot move without touching object B, and a "
        "recommended free approach direction for the hand. Clouds are in metres, z up.",
        epilog=DIRECTIONS_EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    d.add_argument("a", metavar="A", help="the object to move (.ply, .pcd or .npy)")
    d.add_argument("b", metavar="B", help="its neighbour (.ply, .pcd or .npy)")
    d.add_argument("--json", action="store_true", help="print JSON instead of text")
    d.add_argument("--radius", type=_positive, default=0.10, metavar="M",
                   help="only points of B within this distance of A count (default 0.10 m)")
    d.add_argument("--k", type=_positive_int, default=8, help="clusters of directions (default 8)")
    d.add_argument("--method", choices=("hybrid", "displacement", "normals"), default="hybrid",
                   help="direction source; 'normals' is the thesis's (default hybrid)")
    d.add_argument("--margin", type=_non_negative, default=0.0, metavar="DEG",
                   help="widen every half sphere by this many degrees (default 0)")
    d.add_argument("--voxel", type=_non_negative, default=0.0, metavar="M",
                   help="voxel-downsample both clouds first (default 0: keep all points)")
    d.set_defaults(func=_cmd_directions)

    s = gsub.add_parser(
        "synth", help="write a synthetic scene seen by a depth camera, with ground truth",
        description="Generate a table-top scene of primitives, ray cast it from depth cameras with "
        "Xtion-like noise, and write one cloud per object plus truth.yaml (exact relations).",
        epilog=SYNTH_EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    from secplan.outputs import add_output, reads

    add_output(s, "out", kind="dir", metavar="DIR",
               help="folder to write (created if missing; a folder that holds files only "
               "with --force)")
    s.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    s.add_argument("--groups", default=None,
                   help="comma-separated templates (single, plate, knife_on_board, holder, tower, "
                   "beside, near); default: 4 random ones")
    s.add_argument("--views", type=_positive_int, default=1, help="number of cameras (default 1)")
    s.add_argument("--noise", type=_non_negative, default=1.0, help="noise scale, 1 = Xtion-like")
    s.add_argument("--npz", action="store_true", help="write one labelled scene.npz instead of PLY files")
    s.set_defaults(func=_cmd_synth)

    p = subparsers.add_parser(
        "perceive", help="point clouds of objects -> scene file with ESEC poses",
        description="Decide touching, on/beside and the support from per-object point clouds, "
        "and write a scene file the planner reads (YAML, with Enriched-SEC pose vectors).",
        epilog=PERCEIVE_EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    reads(p.add_argument("source", metavar="DIR", help="folder of NAME.ply/.pcd/.npy clouds, or a "
                         "labelled .npz; or a folder of such scene folders (then -o is an "
                         "output folder)"), _cloud_files)
    add_output(p, "-o", "--output", kind="claimed", metavar="FILE",
               help="write the scene here (default: stdout); "
               "for a folder of scenes, the folder for NAME.yaml files")
    p.add_argument("--radius", type=_positive, default=0.10, metavar="M",
                   help="neighbourhood radius for pose vectors (default 0.10 m)")
    p.add_argument("--voxel", type=_non_negative, default=0.003, metavar="M",
                   help="voxel size for downsampling (default 0.003 m; 0 keeps all points)")
    p.add_argument("--method", choices=("hybrid", "displacement", "normals"), default="hybrid",
                   help="direction source for the pose vectors, as in 'geometry directions' "
                   "(default hybrid)")
    add_output(p, "--render", metavar="PNG",
               help="also draw the segments (palette colours, names beside them), the decided "
               "on/beside relations and the supports, seen from above and from the front; with "
               "--truth the false and missed relations are marked")
    p.add_argument("--truth", metavar="SCENE.yaml", default=None,
                   help="a known scene (a scene file, or the truth.yaml of 'geometry synth'): "
                   "print precision/recall/F1 of the perceived relations per kind and overall, "
                   "with every false positive and negative (the scene then goes only to -o)")
    p.add_argument("--json", action="store_true", help="with --truth: print the score as JSON")
    from secplan.scaleout import add_options

    add_options(p)  # a folder of scene folders: one task per scene (docs/scale-out.md)
    p.set_defaults(func=_cmd_perceive)


# --- handlers -----------------------------------------------------------------------------


def _cmd_directions(args) -> int:
    import numpy as np

    from .pointcloud_io import read_cloud, voxel_downsample
    from .reasoning import blocked_directions

    a = voxel_downsample(read_cloud(args.a), args.voxel)
    b = voxel_downsample(read_cloud(args.b), args.voxel)
    if a.shape == b.shape and np.array_equal(a, b):
        raise InputError(f"the same cloud as {args.a}; give two different objects", where=args.b)
    r = blocked_directions(a, b, radius=args.radius, k=args.k, method=args.method, margin_deg=args.margin)
    if args.json:
        print(json.dumps(r.as_dict()))
        return 0
    if not r.within_radius:
        print(f"{args.b} is farther than {args.radius} m from {args.a}: nothing is blocked")
    else:
        print(f"gap {r.gap * 1000:.1f} mm, {r.n_close} contact points, {len(r.blocked)} blocked cones:")
        for c in r.blocked:
            x, y, z = c.direction
            print(f"  blocked  ({x:+.3f}, {y:+.3f}, {z:+.3f})  half-angle {c.half_angle_deg:.1f} deg  "
                  f"share {c.weight:.2f}")
    x, y, z = r.free
    print(f"free       ({x:+.3f}, {y:+.3f}, {z:+.3f})  clearance {r.free_clearance_deg:.1f} deg")
    return 0


def _cmd_synth(args) -> int:
    import numpy as np
    import yaml

    from secplan.atomic import prepare_dir, write_bytes, write_text

    from .ground_truth import relation_strings, scene_truth
    from .pointcloud_io import write_ply
    from .synthetic import camera_ring, make_scene, observe

    groups = [g.strip() for g in args.groups.split(",") if g.strip()] if args.groups else None
    scene = make_scene(args.seed, groups=groups)
    clouds = observe(scene, camera_ring(args.views, seed=args.seed), noise=args.noise, seed=args.seed)
    out = Path(args.out)
    prepare_dir(out)
    if args.npz:
        import io

        names = sorted(clouds)
        pts = np.vstack([clouds[n] for n in names])
        labels = np.concatenate([np.full(len(clouds[n]), i) for i, n in enumerate(names)])
        buf = io.BytesIO()
        np.savez_compressed(buf, points=pts, labels=labels, names=np.array(names))
        write_bytes(out / "scene.npz", buf.getvalue())
    else:
        for name, pts in clouds.items():
            write_ply(out / f"{name}.ply", pts)
    truth = scene_truth(scene)
    doc = {
        "seed": args.seed, "views": args.views, "noise": args.noise,
        "objects": scene.names(), "visible": sorted(clouds),
        "supports": [o.name for o in scene.objects if o.support],
        "relations": sorted(relation_strings(truth)),
        "templates": {str(k): str(v) for k, v in dict(scene.groups).items()},
    }
    write_text(out / "truth.yaml", yaml.safe_dump(doc, sort_keys=False))
    print(f"wrote {len(clouds)} object clouds and truth.yaml to {out}")
    return 0


def perceive_directory(source: str | Path, *, radius: float = 0.10, voxel: float = 0.003,
                       method: str = "hybrid", progress=None):
    """Read a folder of object clouds (or a labelled .npz) and run :func:`perceive` on it."""
    from .relations import perceive

    groups, supports, background = read_scene_clouds(source)
    return perceive(groups, supports=supports, background=background, radius=radius, voxel=voxel,
                    method=method, progress=progress)


def read_scene_clouds(source: str | Path):
    """The clouds of one ``perceive`` source: ``(name -> points, supports or None,
    background points or None)`` from a folder of object clouds or a labelled .npz."""
    from .pointcloud_io import CLOUD_SUFFIXES, read_cloud, read_labelled

    src = Path(source)
    supports = None
    background = None
    if src.is_file():
        groups = read_labelled(src)
        background = groups.pop("", None)
    elif src.is_dir():
        files = sorted(f for f in src.iterdir() if f.is_file())
        clouds = [f for f in files if f.suffix.lower() in CLOUD_SUFFIXES]
        npz = [f for f in files if f.suffix.lower() == ".npz"]
        if clouds and npz:
            raise InputError("holds both object clouds and a labelled .npz; give one kind", where=str(src))
        if len(npz) > 1:
            raise InputError(f"holds {len(npz)} .npz files; give one labelled cloud", where=str(src))
        if npz:
            groups = read_labelled(npz[0])
            background = groups.pop("", None)
        elif clouds:
            groups = {}
            for f in clouds:
                if f.stem in groups:
                    raise InputError(f"two clouds for object {f.stem!r}", where=str(f))
                groups[f.stem] = read_cloud(f)
        else:
            seen = ", ".join(f.name for f in files[:5]) or "nothing"
            raise InputError(
                f"no point clouds (.ply, .pcd, .npy or one .npz) found; it holds {seen}", where=str(src)
            )
        sup = src / "supports.txt"
        if sup.exists():
            text = readers.read_text(sup, "text", what="a list of supports, one name a line")
            supports = [ln.split("#")[0].strip() for ln in text.splitlines()]
            supports = [s for s in supports if s]
    else:
        raise readers.why_not(src, "a point cloud file (.ply, .pcd, .npy, .npz) or a folder of "
                              "them", missing="no such file or folder")
    if not groups:
        raise InputError("no labelled objects (only background points)", where=str(src))
    return groups, supports, background


def _scene_folders(src: Path) -> list[Path]:
    """The sub-folders of ``src`` when it is a folder of scenes (no clouds of its own)."""
    from .pointcloud_io import CLOUD_SUFFIXES

    if not src.is_dir():
        return []
    entries = [f for f in src.iterdir() if not f.name.startswith(".")]
    if any(f.is_file() and f.suffix.lower() in (*CLOUD_SUFFIXES, ".npz") for f in entries):
        return []
    return sorted(f for f in entries if f.is_dir())


def perceive_task(src: str, dst: str, radius: float, voxel: float, method: str) -> dict:
    """One scene folder of a batch, on a worker: perceive it and write ``dst``."""
    from secplan.atomic import write_text

    try:
        result = perceive_directory(src, radius=radius, voxel=voxel, method=method)
        write_text(dst, result.to_yaml())
    except InputError as exc:
        return {"status": "error", "error": str(exc)}
    s = result.scene
    return {"output": dst, "objects": len(s["objects"]), "relations": len(s["relations"]),
            "warnings": [str(w) for w in result.warnings]}


def _perceive_folders(args, folders: list[Path]) -> int:
    from secplan.atomic import prepare_dir
    from secplan.scaleout import Counts, WorkItem, batch_results, run_cli_batch

    if not args.output:
        raise InputError("-o: a folder of scene folders needs an output folder (-o OUT)")
    results = batch_results(args)
    from secplan.outputs import claim

    claim("-o", [Path(args.output) / f"{f.name}.yaml" for f in folders])
    prepare_dir(args.output)
    tasks = [WorkItem(f.name, perceive_task, (str(f), str(Path(args.output) / f"{f.name}.yaml"),
                                          args.radius, args.voxel, args.method)) for f in folders]
    counts = Counts()
    for _ in run_cli_batch(tasks, args, results, label="perceive", counts=counts):
        pass
    print(f"perceived {counts.done + counts.skipped} of {len(tasks)} scenes into {args.output}")
    return 2 if counts.failed else 0


def _cmd_perceive(args) -> int:
    from secplan.atomic import check_writable, write_text

    from .relations import perceive

    folders = _scene_folders(Path(args.source))
    if folders:
        for opt in ("render", "truth"):
            if getattr(args, opt):
                raise InputError(f"--{opt}: one scene at a time; {args.source} is a folder of "
                                 "scene folders")
        return _perceive_folders(args, folders)
    if args.json and not args.truth:
        raise InputError("--json: prints the score against --truth; give --truth SCENE.yaml")
    if args.output:
        from secplan.outputs import claim

        claim("-o", [args.output])  # never onto an input cloud, never over a file without --force
        check_writable(args.output)  # a bad -o FILE fails before the clouds are read
    if args.render:
        check_writable(args.render)
    known = None
    if args.truth:
        from .score import load_known

        known = load_known(args.truth)  # a bad known scene fails before the clouds are read
    groups, supports, background = read_scene_clouds(args.source)
    result = _with_progress(lambda cb: perceive(
        groups, supports=supports, background=background, radius=args.radius, voxel=args.voxel,
        method=args.method, progress=cb))
    for w in result.warnings:
        print(f"secplan: warning: {w}", file=sys.stderr)
    score = None
    if known is not None:
        from .score import score_relations

        score = score_relations(result.scene, known)
    if args.render:
        from .overlay import render_overlay

        clouds = dict(groups)
        for s in result.scene["supports"]:  # a table found in the unlabelled points
            if s not in clouds and background is not None:
                clouds[s] = background
        render_overlay(clouds, result, args.render, score=score, title=Path(args.source).name)
        print(f"wrote {args.render}", file=sys.stderr)
    text = result.to_yaml()
    if args.output:
        write_text(args.output, text)
        s = result.scene
        print(f"wrote {args.output}: {len(s['objects'])} objects, {len(s['relations'])} relations, "
              f"{len(s['esec'])} pose entries", file=sys.stderr)
    elif score is None:
        sys.stdout.write(text)
    if score is not None:
        print(json.dumps(score.as_dict(), indent=1) if args.json else "\n".join(score.lines()))
    return 0


def _with_progress(run):
    """Run ``run(callback)`` with a rich progress bar on stderr when it is a terminal."""
    if not sys.stderr.isatty():
        return run(None)
    from secplan.progress import counter

    with counter("object pairs", None) as advance:
        shown = 0

        def cb(done, total):
            nonlocal shown
            advance(done - shown, total=total)
            shown = done

        return run(cb)
