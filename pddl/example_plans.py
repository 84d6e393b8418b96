"""The plan files shipped in examples/ (``*.plan``), made by the native planner.

Each is the native A* plan for an example scene's own ``goal:``, written as the IPC plan
file ``secplan pddl export`` 's problem takes (``goal-<id>`` for the target step, pieces as
extra arguments, ``pass-stage`` where a sequence's relation stage holds) - the format
``secplan validate`` reads and Fast Downward writes. Regenerate them after an ontology
change with ``python -m secplan.pddl.example_plans`` (``--check`` compares instead of
writing); tests/pddl/test_example_plans.py runs the check and validates every file.
"""

from __future__ import annotations

import sys
from pathlib import Path

#: plan file -> (scene file, with the shipped knowledge rules)
EXAMPLE_PLANS = {
    "push_apple_to_pedestal.plan": ("push_apple_to_pedestal.yaml", False),
    "board_onto_plate.plan": ("board_onto_plate.yaml", False),
    "pour_into_bowl.plan": ("pour_into_bowl.yaml", False),
    "cut_cucumber.plan": ("cut_cucumber.yaml", False),
    "cut_cucumber_knowledge.plan": ("cut_cucumber.yaml", True),
    "kitchen_tray.plan": ("kitchen_tray.yaml", False),
}


def plan_text(scene_path: Path, knowledge: bool, plan_name: str) -> str:
    """The plan file for ``scene_path``'s goal: a comment header, then one step a line."""
    from secplan.pddl.compile import compile_problem
    from secplan.pddl.crosscheck import _plan_to_pddl
    from secplan.sec.knowledge import load_knowledge
    from secplan.sec.ontology import load_ontology
    from secplan.sec.planner import plan
    from secplan.sec.scene import load_scene

    onto = load_ontology()
    kn = load_knowledge(ontology=onto) if knowledge else None
    scene = load_scene(scene_path)
    result = plan(scene, scene.goal, onto, knowledge=kn)
    if not result.solved:
        raise RuntimeError(f"{scene_path.name}: no plan ({result.status})")
    steps = _plan_to_pddl(result, compile_problem(scene, scene.goal, onto, kn), scene.state)
    flag = " --knowledge" if knowledge else ""
    head = [f"; the native plan for {scene_path.name}'s goal {scene.goal}{' with the shipped knowledge rules' if knowledge else ''}:",
            f"; {len(result.plan)} action(s); made by 'python -m secplan.pddl.example_plans'",
            f"; check it: secplan validate examples/{scene_path.name} examples/{plan_name}{flag}"]
    return "\n".join(head + [f"({' '.join(s)})" for s in steps]) + "\n"


def main(argv: list[str] | None = None) -> int:
    """Write (or with ``--check`` compare) every plan file of :data:`EXAMPLE_PLANS`."""
    args = sys.argv[1:] if argv is None else argv
    folder = Path(__file__).resolve().parents[1] / "examples"
    stale = []
    for name, (scene, knowledge) in EXAMPLE_PLANS.items():
        text = plan_text(folder / scene, knowledge, name)
        target = folder / name
        if "--check" in args:
            if not target.is_file() or target.read_text(encoding="utf-8") != text:
                stale.append(name)
        else:
            from secplan.atomic import write_text

            write_text(target, text)
            print(f"wrote {target}")
    for name in stale:
        print(f"{name}: differs from the native plan", file=sys.stderr)
    return 1 if stale else 0


if __name__ == "__main__":
    raise SystemExit(main())
