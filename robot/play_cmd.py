"""``secplan play --episodes N --seed S -o traces/``: random play in a cell, recorded as traces.

The traces (``DIR/episodes.jsonl``, one episode a line, :mod:`secplan.robot.play`) are what
``secplan learn`` reads. The file is rewritten atomically every ``CHUNK`` episodes (a
crash leaves the last complete file, never half a line); ``--resume`` keeps the episodes
already there (they must come from the same ``--seed``) and plays the rest.

``--scheduler local|tcp://HOST:PORT`` plays the episodes as Dask tasks (one task an episode,
:mod:`secplan.scaleout`; default ``none``: in this process - 300 episodes take seconds, less
than a local cluster takes to start). Episodes finish in any order; the file still holds them
in episode order (a finished episode waits for the ones before it), so ``--resume`` and the
traces are the same whatever the scheduler.
"""

from __future__ import annotations

import argparse
import json
import os

from secplan.errors import InputError

TRACE_FILE = "episodes.jsonl"
CHUNK = 10

EXAMPLES = """\
examples:
  secplan play --episodes 200 --seed 7 -o traces/
  secplan play --episodes 400 --seed 7 -o traces/ --resume      # 200 more, same seed
  secplan play --episodes 2000 --seed 7 -o traces/ --scheduler local --jobs 2   # Dask
  secplan learn traces/episodes.jsonl -o learned.yaml --compare
"""


def register(subparsers, common) -> None:
    """Add ``secplan play`` (robot plugin: it needs a cell)."""
    from secplan.outputs import add_output

    p = subparsers.add_parser(
        "play", parents=[common],
        help="random play in a cell, recorded as traces for 'secplan learn'",
        description="Random scenes, random movement programs aimed at random objects (the "
        "ones that fail or change nothing included); the SEM after every primitive, the "
        "primitive and the objects' kinds, one episode a line (docs/learning.md).",
        epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--episodes", type=int, default=100, metavar="N", help="episodes (default 100)")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="play seed (default 0)")
    p.add_argument("--steps", type=int, default=6, metavar="K",
                   help="successful actions an episode aims at (default 6)")
    p.add_argument("--tries", type=int, default=6, metavar="K",
                   help="attempts per step before giving up on it (default 6)")
    p.add_argument("--backend", default="kinematic", choices=("kinematic",),
                   help="the cell (kinematic; the pybullet cell is not wired to play yet)")
    add_output(p, "-o", "--output", kind="claimed", metavar="DIR", required=True,
               help=f"folder for {TRACE_FILE}")
    p.add_argument("--resume", action="store_true",
                   help=f"keep the episodes already in DIR/{TRACE_FILE} and play the rest")
    from secplan.scaleout import add_options

    add_options(p, default="none", results=False)
    p.set_defaults(func=play_command)


def read_done(path: str, seeds: list[int]) -> list[str]:
    """The complete lines of an earlier run, checked against this run's seeds."""
    lines = []
    with open(path, encoding="utf-8") as fh:
        for k, line in enumerate(fh, 1):
            if not line.strip():
                continue
            try:
                seed = json.loads(line)["seed"]
            except (ValueError, KeyError, TypeError):
                raise InputError("not a play episode (JSON with a seed)", where=f"{path}:{k}") from None
            if len(lines) >= len(seeds) or seed != seeds[len(lines)]:
                raise InputError(f"episode seed {seed} is not episode {len(lines) + 1} of "
                                 "--seed/--episodes; resume with the seed of the first run",
                                 where=f"{path}:{k}")
            lines.append(line.rstrip("\n"))
    return lines


def play_command(args: argparse.Namespace) -> int:
    from secplan.atomic import write_text
    from secplan.outputs import claim
    from secplan.progress import counter
    from secplan.robot.play import episode_seeds
    from secplan.scaleout import check_scheduler
    from secplan.sec.ontology import load_ontology

    for flag in ("episodes", "steps", "tries"):
        if getattr(args, flag) < 0 or (flag != "episodes" and getattr(args, flag) == 0):
            raise InputError(f"--{flag}: must be a positive whole number, got {getattr(args, flag)}")
    if os.path.exists(args.output) and not os.path.isdir(args.output):
        raise InputError("is a file; -o/--output takes a folder", where=args.output)
    check_scheduler(args.scheduler, args.jobs)
    path = os.path.join(args.output, TRACE_FILE)
    claim("--output", [path], append=args.resume)
    overlays = tuple(getattr(args, "ontology", None) or [])
    base = getattr(args, "ontology_base", None)
    load_ontology(list(overlays), base=base)  # a bad ontology stops here, not in a worker
    seeds = episode_seeds(args.seed, args.episodes)
    done = read_done(path, seeds) if args.resume and os.path.exists(path) else []
    lines = list(done)
    todo = seeds[len(done):]
    with counter("play", len(todo), enabled=None) as advance:
        for k, line in enumerate(_episodes(todo, overlays, base, args), 1):
            lines.append(line)
            advance()
            if k % CHUNK == 0 or k == len(todo):
                write_text(path, "\n".join(lines) + "\n")
    if not todo and not done:
        write_text(path, "")
    n_att = sum(len(json.loads(s)["attempts"]) for s in lines)
    print(f"{len(lines)} episode(s), {n_att} attempt(s) in {path}"
          + (f" ({len(done)} kept from the earlier run)" if done else ""))
    return 0


def _episodes(seeds: list[int], overlays: tuple[str, ...], base: str | None,
              args: argparse.Namespace):
    """The episodes' JSON lines in ``seeds`` order, played where ``--scheduler`` says; an
    episode that fails ends the run with its seed (the lines before it are kept)."""
    from secplan.robot.play import episode_task
    from secplan.scaleout import WorkItem, executor

    tasks = [WorkItem(f"episode-{k}", episode_task, (s, overlays, base, args.steps, args.tries),
                      {"index": k, "seed": s}) for k, s in enumerate(seeds)]
    waiting: dict[int, str] = {}
    nxt = 0
    with executor(args.scheduler, args.jobs, dashboard=False) as ex:
        for rec in ex.run(tasks):
            if rec.get("status") != "ok":
                raise InputError(f"play episode seed {rec['seed']}: {rec.get('error', 'failed')}")
            waiting[rec["index"]] = rec["line"]
            while nxt in waiting:  # in episode order, whatever order they finished in
                yield waiting.pop(nxt)
                nxt += 1
