"""Hypothesis strategies for random but physically consistent scenes."""

from __future__ import annotations

from hypothesis import strategies as st


@st.composite
def scenes(draw, min_objects: int = 2, max_objects: int = 6):
    """A table and objects stacked in towers, some touching side by side."""
    n = draw(st.integers(min_objects, max_objects))
    names = ["table"] + [f"o{i}" for i in range(1, n + 1)]
    parent = {}
    for i in range(1, n + 1):
        parent[i] = draw(st.integers(0, i - 1))
    relations = [f"{names[i]} on {names[p]}" for i, p in parent.items()]
    # side-by-side contacts between objects resting on the same parent
    for i in range(1, n + 1):
        for j in range(i + 1, n + 1):
            if parent[i] == parent[j] and draw(st.booleans()) and draw(st.booleans()):
                relations.append(f"{names[i]} touches {names[j]}")
    return {"objects": names, "supports": ["table"], "relations": relations}


@st.composite
def scenes_with_goal(draw, actions=("put_on_top", "push_together", "push_apart", "push_on_top")):
    data = draw(scenes())
    n = len(data["objects"]) - 1
    action = draw(st.sampled_from(actions))
    main = draw(st.integers(1, n))
    other = draw(st.integers(0 if action in ("put_on_top", "push_on_top") else 1, n).filter(lambda k: k != main))
    return data, f"{action}(o{main}, {data['objects'][other]})"


def relation_literals(draw, objects: list[str], low: int, high: int) -> str:
    """``low``..``high`` random relation literals over ``objects`` (the first is the table):
    on, beside or touching, a quarter of them negated, joined as a goal string."""
    lits = []
    for _ in range(draw(st.integers(low, high))):
        name = draw(st.sampled_from(["on", "beside", "touching"]))
        x = draw(st.sampled_from(objects[1:]))
        y = draw(st.sampled_from([o for o in objects if o != x]))
        if name == "beside" and y == "table":
            name = "on"
        neg = "not " if draw(st.integers(0, 3)) == 0 else ""
        lits.append(f"{neg}{name}({x}, {y})")
    return ", ".join(lits)
