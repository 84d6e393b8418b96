"""The studio in a real browser: Debian's chromium driven by pytest-playwright.

Never ``playwright install`` (a download from outside the package registries): the tests use
``/usr/bin/chromium`` (``make system-deps`` installs it) and fail, not skip, without it.
One server for the module; each test a few seconds.
"""

from __future__ import annotations

import re
import shutil
import time
from pathlib import Path

import pytest

CHROMIUM = "/usr/bin/chromium"


@pytest.fixture(scope="session")
def browser_type_launch_args(browser_type_launch_args):
    if not Path(CHROMIUM).exists() and shutil.which("chromium") is None:
        pytest.fail("Debian's chromium is missing: run `make setup` (its system-deps step "
                    "installs it with apt-get)")
    return {**browser_type_launch_args, "executable_path": CHROMIUM,
            "args": ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"]}


@pytest.fixture
def studio_page(page, server):
    page.set_default_timeout(15000)
    return page


def _open(page, server, name: str) -> None:
    page.goto(server.url + "&file=" + name)
    page.wait_for_function("window.studioEditor && window.studioEditor.getValue().length > 0")


def test_open_a_scene_and_see_its_plan_and_affordance(studio_page, server, ontology):
    from secplan.sec.affordance import affordance
    from secplan.sec.planner import plan
    from secplan.sec.scene import load_scene

    page = studio_page
    _open(page, server, "board_onto_plate.yaml")
    scene = load_scene(server.root / "board_onto_plate.yaml")
    want = plan(scene, scene.goal, ontology)
    steps = page.locator("#plan-steps li code")
    steps.first.wait_for()
    assert steps.all_inner_texts() == [s.label() for s in want.plan]
    assert page.locator("#plan-view svg.panel").count() == len(want.plan) + 1
    page.locator("#affordance td").first.wait_for()
    for v in affordance(scene, ontology, "red_apple"):
        cell = page.locator(f"#affordance td[data-main='red_apple'][data-action='{v.action.id}']")
        assert cell.inner_text() == {"allowed": "X", "denied": "-", "needs_knowledge": "n"}[v.verdict]
        if v.verdict == "denied":  # the failing layer and precondition row, as the core says
            assert cell.get_attribute("title") == f"[{v.layer}] " + "; ".join(v.reasons)
    assert page.locator("#sem-matrix tr").count() == len(scene.names) + 1


def test_a_typo_shows_its_lint_message_with_its_line_quickly(studio_page, server):
    page = studio_page
    _open(page, server, "my_actions.yaml")
    page.wait_for_function("document.getElementById('problems').textContent == 'no problems'")
    t0 = time.perf_counter()
    # type a misspelt field into push_apart's entry (line 4)
    page.evaluate("""() => { const cm = window.studioEditor;
        cm.replaceRange('    nmae: typo\\n', {line: 3, ch: 0}); }""")
    msg = page.locator("#problems li", has_text="nmae")
    msg.wait_for(timeout=3000)
    elapsed = time.perf_counter() - t0
    text = msg.inner_text()
    assert re.match(r"my_actions\.yaml:4:5: .*unknown field 'nmae' \(did you mean 'name'\?\)", text)
    assert page.locator(".CodeMirror-lint-marker").count() >= 1
    # the target is 0.5 s on a quiet machine (benchmarks/studio.py measures it); here only a
    # generous bound, as CI shares its cores
    assert elapsed < 3.0, elapsed


def test_fix_and_save_changes_the_file_atomically(studio_page, server):
    page = studio_page
    path = server.root / "pour_into_bowl.yaml"
    before = path.read_text()
    inode = path.stat().st_ino
    _open(page, server, "pour_into_bowl.yaml")
    page.evaluate("""() => { const cm = window.studioEditor;
        cm.setValue(cm.getValue().replace('sem:', 'sme:')); }""")
    page.locator("#problems li", has_text="unknown field 'sme'").wait_for()
    page.evaluate("""() => { const cm = window.studioEditor;
        cm.setValue(cm.getValue().replace('sme:', 'sem:') + '# edited in the studio\\n'); }""")
    page.locator("#problems", has_text="no problems").wait_for()
    page.click("#save")
    page.locator("#save-status", has_text="saved").wait_for()
    assert path.read_text() == before + "# edited in the studio\n"
    assert path.stat().st_ino != inode  # a new file moved into place, not rewritten
    assert (server.root / "pour_into_bowl.yaml.bak").read_text() == before
    # someone else changes it: the next save is refused with a diff
    path.write_text(path.read_text() + "# from elsewhere\n")
    page.evaluate("() => window.studioEditor.replaceRange('# again\\n', {line: 0, ch: 0})")
    page.click("#save")
    page.locator("#conflict pre", has_text="-# from elsewhere").wait_for()
    assert path.read_text().endswith("# from elsewhere\n")


_WATCH = """() => { window.progressLog = [];
    new MutationObserver(() => window.progressLog.push(
        document.getElementById('search-progress').textContent))
      .observe(document.getElementById('search-progress'),
               {childList: true, characterData: true, subtree: true}); }"""


def test_run_a_search_and_see_progress_arrive(studio_page, server):
    page = studio_page
    _open(page, server, "blocks5.yaml")
    page.evaluate(_WATCH)
    page.select_option("#search-kind", "bfs")
    page.click("#search-start")
    page.wait_for_function("document.getElementById('search-progress').textContent"
                           ".includes('done')", timeout=30000)
    log = page.evaluate("window.progressLog")
    # counts arrived while the search ran, before the final line
    running = [t for t in log if "done" not in t and re.search(r"expanded [1-9]\d*", t)]
    assert running, log
    assert re.search(r"expanded \d+, generated \d+", log[-1])
    page.locator("#search-result #plan-status", has_text="plan of").wait_for()
    # explore the tree: the root's children, one of them the plan's first step
    page.click("#tree-open")
    page.locator("#tree-node td.verdict", has_text="on the plan").first.wait_for()
    page.locator("#tree-node td.verdict", has_text="on the plan").first.locator(
        "xpath=..").locator("a").click()
    page.locator("#tree-node p", has_text="g = 1").wait_for()


def test_stop_a_search_from_the_page(studio_page, server):
    page = studio_page
    _open(page, server, "blocks7.yaml")
    page.select_option("#search-kind", "bfs")
    page.click("#search-start")
    page.wait_for_function("Number(document.getElementById('search-progress')"
                           ".dataset.expanded || 0) > 0", timeout=30000)
    page.click("#search-stop")
    page.wait_for_function("document.getElementById('search-progress').textContent"
                           ".includes('(stopped)')", timeout=15000)
    page.locator("#search-result", has_text="stopped after").wait_for()


def test_the_page_refuses_without_the_token(studio_page, server):
    r = studio_page.goto(server.base + "/")
    assert r.status == 403 and "token" in studio_page.content()
