"""Successor generation rate of the native planner (issue target: >= 250,000 generated states
per second at 16 objects on one core).

Breadth-first search (``--search bfs``, no heuristic) on ``board_tower`` scenes with goal
``put_on_top(board, plate)``, stopped at ``--max-nodes`` expanded states; the rate is
``generated / seconds`` of the search (``PlanResult.seconds``). Each scene is run ``--repeats``
times and the best run is reported (least disturbed by other load).

Usage: ``python benchmarks/successor_rate.py [--quick] [--max-nodes N] [--repeats K]``.
"""

from __future__ import annotations

import argparse
import sys

from secplan.sec.generate import board_tower
from secplan.sec.ontology import load_ontology
from secplan.sec.planner import plan
from secplan.sec.scene import scene_from_dict

SCENES = [(3, 3), (5, 4), (6, 7), (8, 12), (10, 17)]  # (height, clutter): 9 .. 30 objects
QUICK = [(3, 3), (6, 7)]


def run(height: int, clutter: int, max_nodes: int, repeats: int) -> tuple[int, int, int, float]:
    """(objects, expanded, generated, best seconds) of one board_tower scene."""
    onto = load_ontology()
    data = board_tower(height, clutter)
    scene = scene_from_dict(data)
    best = None
    for _ in range(repeats):
        r = plan(scene, "put_on_top(board, plate)", onto, search="bfs", max_nodes=max_nodes,
                 timeout=120)
        if best is None or r.seconds < best.seconds:
            best = r
    assert best is not None
    return len(data["objects"]), best.expanded, best.generated, best.seconds


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="two scenes, 1000 nodes, one run")
    ap.add_argument("--max-nodes", type=int, default=None, help="expanded states (default 3000)")
    ap.add_argument("--repeats", type=int, default=None, help="runs per scene (default 3)")
    a = ap.parse_args(argv)
    scenes = QUICK if a.quick else SCENES
    max_nodes = a.max_nodes or (1000 if a.quick else 3000)
    repeats = a.repeats or (1 if a.quick else 3)
    print(f"{'scene':<18} {'objects':>7} {'expanded':>9} {'generated':>10} {'seconds':>8} "
          f"{'generated/s':>12}")
    for h, c in scenes:
        n, expanded, generated, secs = run(h, c, max_nodes, repeats)
        print(f"{f'board_tower({h},{c})':<18} {n:>7} {expanded:>9} {generated:>10} {secs:>8.3f} "
              f"{generated / secs:>12,.0f}")
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
