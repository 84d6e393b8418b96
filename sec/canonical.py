"""The canonical scene of an action: the smallest scene its template should apply in.

Built from the action's roles alone - a table, every argument object on it (``<role>_object``),
touching where the first keyframe says so, a ``neighbour`` beside main when main must be in
structure 2 or the action separates main from what touches it (a ``touching`` role), and a
hidden ``<role>_inside`` object where a role takes contents. ``secplan ontology lint`` applies
each action here to check its post structure; the recognition benchmark executes it here.
One builder for both, so the two cannot drift apart.
"""

from __future__ import annotations

from secplan.sec.ontology import Action
from secplan.sec.scene import Scene, scene_from_dict


def canonical_scene(action: Action) -> Scene:
    """A small scene in which ``action`` should apply (objects named ``<role>_object``)."""
    objects = ["table"]
    index = {}
    for role in action.args:
        index[role] = f"{role}_object"
        objects.append(index[role])
    touching = set()
    for row in action.rows:
        if row.first == "T" and row.a in index and row.b in index:
            touching.add(tuple(sorted((index[row.a], index[row.b]))))
    main_pre = action.structure_pre.get("main", frozenset({1, 2, 3}))
    separates = any(b.kind == "touching" and b.of == "main" for b in action.roles.values())
    if ((1 not in main_pre or separates) and 2 in main_pre
            and not any(index["main"] in p for p in touching)):
        objects.append("neighbour")
        touching.add(tuple(sorted((index["main"], "neighbour"))))
    rel = [f"{o} on table" for o in objects[1:]] + [f"{a} beside {b}" for a, b in sorted(touching)]
    contains: dict[str, list[str]] = {}
    for role, b in action.roles.items():
        if b.kind == "contents" and b.of in index:
            contains.setdefault(index[b.of], []).append(f"{role}_inside")
    data: dict = {"objects": objects, "supports": ["table"], "relations": rel}
    if contains:
        data["contains"] = contains
    return scene_from_dict(data, source=f"<canonical {action.id}>")
