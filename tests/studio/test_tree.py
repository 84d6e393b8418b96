"""The search-tree explorer: the found plan is a path of 'on the plan' children to the goal,
and every verdict agrees with the task's own heuristic."""

from __future__ import annotations

import re
import time

from secplan.sec.ontology import load_ontology
from secplan.sec.scene import load_scene
from secplan.studio.tree import Explorer


def _search(client, path: str) -> str:
    rid = client.post("/api/search", json={"path": path, "search": "astar"}).json()["id"]
    for _ in range(300):
        r = client.get(f"/view/search/{rid}")
        if r.status_code == 200:
            return rid
        time.sleep(0.05)
    raise AssertionError("the search did not finish")


def test_following_the_plan_reaches_the_goal_over_http(client):
    rid = _search(client, "board_onto_plate.yaml")
    node = ""
    for _ in range(10):
        html = client.get(f"/view/tree/{rid}", params={"node": node}).text
        if "goal reached" in html:
            break
        m = re.search(r"data-node='([\d.]+)'[^>]*>[^<]*</a></td><td>\d+</td><td>[^<]*</td>"
                      r"<td class='verdict'>on the plan</td>", html)
        assert m, html[:2000]
        node = m.group(1)
    assert "goal reached" in html
    plan_html = client.get(f"/view/search/{rid}").text
    assert plan_html.count("<li data-step=") == node.count(".") + 1
    bad = client.get(f"/view/tree/{rid}", params={"node": "0.999"})
    assert bad.status_code == 200 and "does not exist" in bad.text


def test_verdicts_agree_with_the_heuristic(studio_root):
    from secplan.sec.planner import plan

    onto = load_ontology()
    scene = load_scene(studio_root / "blocks5.yaml")
    result = plan(scene, scene.goal, onto)
    ex = Explorer(scene, scene.goal, onto, [s.label() for s in result.plan])
    trail, state = ex.node("")
    kids = ex.children(trail, state)
    assert sum(c.verdict == "on the plan" for c in kids) == 1
    for c in kids:
        h = ex.task.heuristic(c.state)
        if c.verdict.startswith("dead end"):
            assert h is None
        elif c.verdict.startswith("f ="):
            assert 1 + h[0] > len(result.plan)
        elif c.verdict.startswith("open"):
            assert 1 + h[0] <= len(result.plan)


def test_the_cross_check_view_shows_both_plans_and_highlights_their_actions(client,
                                                                          studio_root):
    from secplan.sec.planner import plan

    onto = load_ontology()
    scene = load_scene(studio_root / "board_onto_plate.yaml")
    native = [s.label() for s in plan(scene, scene.goal, onto).plan]
    html = client.get("/view/crosscheck", params={"path": "board_onto_plate.yaml"}).text
    assert "verdict: <b>agree</b>" in html, html[:500]
    for step in native:
        assert f"<code>{step}</code>" in html
    assert "in PDDL semantics: a plan of the PDDL problem" in html
    # Fast Downward's plan, each step checked in the native simulator
    fd = re.findall(r"<code>(put_on_top [^<]+|goal-put_on_top [^<]+)</code>", html)
    assert len(fd) == len(native)
    assert f"in native semantics: valid plan of {len(native)} action(s)" in html
    assert "<span class='hl'>  (:action put_on_top</span>" in html
    assert "<span class='hl'>  (:action push_apart</span>" not in html
