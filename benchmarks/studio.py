"""``secplan studio`` (issue 27) against its targets, over real HTTP to a server in-process.

1. **First page** < 1 s: a fresh server (root: ``examples/``), the page and every file it
   loads (htmx, CodeMirror, the script and styles), fetched one after the other as a first
   visit does; the first visit of each fresh server, ``--runs`` servers.
2. **Lint round trip** < 100 ms on the shipped ontology (root: ``ontology/``, file
   ``actions.yaml``): POST ``/api/lint`` of the whole buffer with one field of one action
   misspelt, a different action each time (so its entry is not cached), as typing does (the
   quick pass); the full pass (``quick: false``, what the page asks for when typing pauses)
   is reported beside it.
3. **A thesis scene's plan shown** < 0.5 s: GET ``/view/plan`` of the four thesis scenes
   (plan + storyboard HTML); the first request of a fresh server (the ontology not loaded
   yet) and the warm median.
4. **In the browser** (Debian's chromium through playwright): the first page until the
   editor holds the shipped ontology, a typo typed into an action until its message is
   listed (target 0.5 s, the issue's), and a click on "plan" until the storyboard is drawn.
5. **Search stream overhead** <= 10 %: the studio's progress callback
   (:class:`secplan.studio.runs.Run`) with a reader polling it as the stream does (5 Hz),
   against no callback: (a) a synthetic task whose states cost nothing, so the search runs as
   fast as :func:`secplan.sec.search.best_first` can; (b) a real breadth-first search
   (Blocksworld, 5 blocks) in a ``secplan studio`` process, with an SSE client reading its
   stream against nobody listening (the search's own seconds). Back-to-back pairs; the median of the pairs' ratios.

    .venv/bin/python benchmarks/studio.py            # writes the studio section + docs/results/studio.json
    .venv/bin/python benchmarks/studio.py --quick    # seconds, nothing written (make bench-smoke)
"""

from __future__ import annotations

import argparse
import json
import os
import random
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))

from _report import command_line, machine_line, write_results, write_section  # noqa: E402

THESIS = ["push_apple_to_pedestal", "board_onto_plate", "pour_into_bowl", "cut_cucumber"]
ASSETS = ["/static/codemirror/codemirror.css", "/static/codemirror/lint.css",
          "/static/studio.css", "/static/htmx/htmx.min.js", "/static/codemirror/codemirror.js",
          "/static/codemirror/yaml.js", "/static/codemirror/lint.js", "/static/studio.js"]
TARGETS = {"first_page_s": 1.0, "lint_s": 0.1, "plan_s": 0.5, "overhead": 0.10}


def _client(handle):
    import httpx

    return httpx.Client(base_url=handle.base, headers={"X-Studio-Token": handle.token},
                        timeout=60)


def first_page(runs: int) -> list[float]:
    """Seconds for page + assets on the first visit of each of ``runs`` fresh servers."""
    import httpx

    from secplan.studio.server import start_in_thread

    out = []
    for _ in range(runs):
        h = start_in_thread(str(ROOT / "examples"), port=0)
        try:
            with httpx.Client(base_url=h.base, timeout=60) as c:
                t0 = time.perf_counter()
                r = c.get("/?token=" + h.token)
                assert r.status_code == 200 and all(a in r.text for a in ASSETS)
                for a in ASSETS:
                    assert c.get(a).status_code == 200
                out.append(time.perf_counter() - t0)
        finally:
            h.stop()
    return out


def _misspelt(text: str, k: int) -> str:
    """``text`` with the ``name:`` field of the k-th action entry misspelt ``nmae:``."""
    starts = [i for i in range(len(text)) if text.startswith("\n  - id: ", i)]
    start = starts[k % len(starts)]
    j = text.index("\n    name:", start)
    return text[:j] + "\n    nmae:" + text[j + len("\n    name:"):]


def lint_round_trips(runs: int) -> tuple[list[float], list[float]]:
    """(quick pass seconds, full pass seconds) of POST /api/lint on the shipped ontology."""
    from secplan.studio.server import start_in_thread

    h = start_in_thread(str(ROOT / "ontology"), port=0)
    quick, full = [], []
    try:
        with _client(h) as c:
            text = c.get("/api/file", params={"path": "actions.yaml"}).json()["text"]
            body = {"path": "actions.yaml", "text": text, "kind": "ontology"}
            r = c.post("/api/lint", json={**body, "quick": True})  # fills the entry cache
            assert r.status_code == 200 and r.json()["problems"] == [], r.text
            for k in range(runs):
                bad = _misspelt(text, k)
                t0 = time.perf_counter()
                r = c.post("/api/lint", json={**body, "text": bad, "quick": True})
                quick.append(time.perf_counter() - t0)
                assert any("nmae" in p["message"] for p in r.json()["problems"]), r.text
            for k in range(max(1, runs // 5)):
                t0 = time.perf_counter()
                r = c.post("/api/lint", json={**body, "text": _misspelt(text, k), "quick": False})
                full.append(time.perf_counter() - t0)
                assert any("nmae" in p["message"] for p in r.json()["problems"]), r.text
    finally:
        h.stop()
    return quick, full


def plans_shown(runs: int, scenes: list[str]) -> dict[str, dict[str, float]]:
    """Per thesis scene: the first /view/plan of a fresh server and the warm median."""
    from secplan.studio.server import start_in_thread

    out = {}
    h = start_in_thread(str(ROOT / "examples"), port=0)
    try:
        with _client(h) as c:
            for s in scenes:
                times = []
                for _ in range(runs + 1):
                    t0 = time.perf_counter()
                    r = c.get("/view/plan", params={"path": f"{s}.yaml"})
                    times.append(time.perf_counter() - t0)
                    assert r.status_code == 200 and "plan of" in r.text, r.text[:300]
                out[s] = {"first_s": times[0], "warm_median_s": statistics.median(times[1:])}
    finally:
        h.stop()
    return out


class _Free:
    """A task whose states cost nothing: the search loop's own speed."""

    initial = 0

    def is_goal(self, s: int) -> bool:
        return False

    def successors(self, s: int):
        b = 2 * s
        return (((1,), 0, b + 1, None), ((2,), 0, b + 2, None))

    def heuristic(self, s: int) -> tuple[int, int]:
        return (1, 0)


def _poll(run, stop: threading.Event) -> None:
    """What the stream does with a run: read its snapshot every STREAM_EVERY seconds."""
    from secplan.studio.app import STREAM_EVERY

    while not stop.is_set():
        json.dumps(run.snapshot())
        stop.wait(STREAM_EVERY)


def paired_overhead(plain: list[float], streamed: list[float]) -> float:
    """The median of the per-pair ratios streamed / plain, less 1: each pair ran back to
    back, so a change of the machine's other load between pairs cancels out.

    >>> round(paired_overhead([1.0, 2.0, 1.0], [1.1, 2.2, 1.05]), 3)
    0.1
    """
    return statistics.median(s / p for p, s in zip(plain, streamed)) - 1.0


def synthetic_overhead(nodes: int, reps: int) -> dict[str, float]:
    """Seconds of best_first on :class:`_Free` without and with the studio's callback and a
    reader, in back-to-back pairs (which one goes first alternates)."""
    from secplan.sec.search import Limits, astar_priority, best_first
    from secplan.studio.runs import Run

    limits = Limits(max_nodes=nodes, timeout=None, max_mib=None)
    plain, streamed = [], []

    def one(stream: bool) -> float:
        run, stop = Run("bench"), threading.Event()
        reader = threading.Thread(target=_poll, args=(run, stop), daemon=True)
        if stream:
            reader.start()
        t0 = time.perf_counter()
        best_first(_Free(), limits, astar_priority, progress=run if stream else None,
                   rank="length")
        seconds = time.perf_counter() - t0
        stop.set()
        if stream:
            reader.join()
        return seconds

    for k in range(reps):
        if k % 2:
            streamed.append(one(True))
            plain.append(one(False))
        else:
            plain.append(one(False))
            streamed.append(one(True))
    p = statistics.median(plain)
    return {"nodes": nodes, "plain_s": p, "streamed_s": statistics.median(streamed),
            "rate_per_s": nodes / p, "overhead": paired_overhead(plain, streamed),
            "overhead_min": min(streamed) / min(plain) - 1.0,
            "plain_all_s": plain, "streamed_all_s": streamed}


def server_overhead(n_blocks: int, seed: int, reps: int) -> dict[str, float]:
    """The search's own seconds (BFS) in a ``secplan studio`` process, started from the API,
    with an SSE client reading its stream and with nobody listening (one poll of the result a
    second), in back-to-back pairs; the same search in this process without a server beside."""
    import subprocess

    import httpx

    from secplan.sec.blocksworld import random_problem, scene_yaml
    from secplan.sec.ontology import load_ontology
    from secplan.sec.planner import plan
    from secplan.sec.scene import scene_from_dict

    scene_data, goal = random_problem(random.Random(seed), n_blocks)
    onto = load_ontology()
    quiet, streamed, direct, events = [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "blocks.yaml").write_text(scene_yaml({**scene_data, "goal": goal}))
        scene = scene_from_dict(scene_data)
        proc = subprocess.Popen([sys.executable, "-m", "secplan", "studio", tmp, "--port", "0",
                                 "--no-browser"], stdout=subprocess.PIPE, text=True)
        try:
            proc.stdout.readline()
            url = proc.stdout.readline().split("open ", 1)[1].strip()
            base, token = url.split("/?token=")
            with httpx.Client(base_url=base, headers={"X-Studio-Token": token},
                              timeout=120) as c:
                def start() -> str:
                    return c.post("/api/search", json={"path": "blocks.yaml", "search": "bfs",
                                                       "timeout": 120}).json()["id"]

                def unwatched() -> float:
                    rid = start()
                    while c.get(f"/view/search/{rid}").status_code != 200:
                        time.sleep(1.0)
                    return _done(c, rid)

                def watched() -> float:
                    rid, n = start(), 0
                    with c.stream("GET", f"/api/search/{rid}/events") as stream:
                        for line in stream.iter_lines():
                            n += line.startswith("event: progress")
                            if line.startswith("event: done"):
                                break
                    events.append(n)
                    return _done(c, rid)

                for k in range(reps):
                    pair = (watched, unwatched) if k % 2 else (unwatched, watched)
                    got = {f: f() for f in pair}
                    quiet.append(got[unwatched])
                    streamed.append(got[watched])
                    direct.append(plan(scene, goal, onto, search="bfs", timeout=120).seconds)
        finally:
            proc.terminate()
            proc.wait(timeout=20)
    q = statistics.median(quiet)
    return {"blocks": n_blocks, "seed": seed, "quiet_s": q,
            "served_s": statistics.median(streamed), "direct_s": statistics.median(direct),
            "overhead": paired_overhead(quiet, streamed),
            "overhead_min": min(streamed) / min(quiet) - 1.0,
            "server_vs_direct": paired_overhead(direct, quiet), "progress_events": events,
            "quiet_all_s": quiet, "served_all_s": streamed, "direct_all_s": direct}


def _done(client, rid: str) -> float:
    """The finished search's own seconds, from its stream's last event."""
    with client.stream("GET", f"/api/search/{rid}/events") as stream:
        data = None
        for line in stream.iter_lines():
            if line.startswith("data: "):
                data = json.loads(line[6:])
            if data and data.get("done"):
                break
    assert data and data["search_seconds"] is not None, data
    return data["search_seconds"]


CHROMIUM = "/usr/bin/chromium"
_TYPE_AND_WAIT = """([line, text, needle]) => new Promise(resolve => {
  const box = document.getElementById('problems-box');
  const t0 = performance.now();
  const obs = new MutationObserver(() => {
    if (box.textContent.includes(needle)) { obs.disconnect(); resolve(performance.now() - t0); }
  });
  obs.observe(box, {childList: true, subtree: true, characterData: true});
  window.studioEditor.replaceRange(text, {line: line, ch: 0});
})"""
_CLICK_AND_WAIT = """() => new Promise(resolve => {
  const view = document.getElementById('plan-view');
  view.innerHTML = '';
  const t0 = performance.now();
  const obs = new MutationObserver(() => {
    if (view.querySelector('svg.panel')) { obs.disconnect(); resolve(performance.now() - t0); }
  });
  obs.observe(view, {childList: true, subtree: true});
  document.getElementById('plan-button').click();
})"""


def in_browser(runs: int) -> dict[str, list[float]]:
    """In Debian's chromium (playwright): the first page until the editor holds the file
    (navigation start to the file in the editor, on the page's clock), a
    typed typo until its message is listed, and a click on "plan" until the storyboard is
    drawn - what a user waits for, drawing included (seconds)."""
    from playwright.sync_api import sync_playwright

    from secplan.studio.server import start_in_thread

    if not Path(CHROMIUM).exists():
        raise SystemExit("benchmarks/studio.py: Debian's chromium is missing; run `make setup`")
    out: dict[str, list[float]] = {"first_page_s": [], "lint_s": [], "plan_click_s": []}
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM,
                                    args=["--no-sandbox", "--disable-gpu"])
        try:
            h = start_in_thread(str(ROOT / "ontology"), port=0)
            try:
                for k in range(runs):
                    page = browser.new_page()
                    page.goto(h.url + "&file=actions.yaml")
                    page.wait_for_function("window.studioReadyAt !== undefined")
                    # the page's own clock: navigation start to the editor holding the file
                    # (the browser's start-up and playwright's messages are not in it)
                    nav = page.evaluate("(() => { const n = performance.getEntriesByType("
                                        "'navigation')[0]; return [n.domContentLoadedEventEnd,"
                                        " n.loadEventEnd, window.studioReadyAt]; })()")
                    out["first_page_s"].append(nav[2] / 1000)
                    out.setdefault("dom_content_loaded_s", []).append(nav[0] / 1000)
                    out.setdefault("load_event_s", []).append(nav[1] / 1000)
                    page.wait_for_function("document.getElementById('problems')"
                                           ".textContent == 'no problems'", timeout=30000)
                    text = page.evaluate("window.studioEditor.getValue()")
                    starts = [i for i, ln in enumerate(text.split("\n"))
                              if ln.startswith("  - id: ")]
                    line = starts[(3 * k + 5) % len(starts)] + 1
                    ms = page.evaluate(_TYPE_AND_WAIT, [line, "    nmae: typo\n", "nmae"])
                    out["lint_s"].append(ms / 1000)
                    page.close()
            finally:
                h.stop()
            h = start_in_thread(str(ROOT / "examples"), port=0)
            try:
                page = browser.new_page()
                page.goto(h.url + "&file=board_onto_plate.yaml")
                page.locator("#plan-view svg.panel").first.wait_for()
                for _ in range(runs):
                    out["plan_click_s"].append(page.evaluate(_CLICK_AND_WAIT) / 1000)
                page.close()
            finally:
                h.stop()
        finally:
            browser.close()
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="a few runs each, nothing written")
    ap.add_argument("--no-write", action="store_true", help="print only")
    args = ap.parse_args(argv)
    quick = args.quick
    started = time.perf_counter()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    pages = first_page(1 if quick else 5)
    print(f"first page (page + {len(ASSETS)} files, fresh server): median "
          f"{statistics.median(pages):.3f} s, max {max(pages):.3f} s")
    quick_lint, full_lint = lint_round_trips(3 if quick else 30)
    print(f"lint round trip, shipped ontology: quick pass median "
          f"{statistics.median(quick_lint) * 1000:.1f} ms, max {max(quick_lint) * 1000:.1f} ms; "
          f"full pass median {statistics.median(full_lint) * 1000:.0f} ms")
    shown = plans_shown(2 if quick else 10, THESIS[:1] if quick else THESIS)
    for s, t in shown.items():
        print(f"plan shown, {s}: first {t['first_s'] * 1000:.0f} ms, warm median "
              f"{t['warm_median_s'] * 1000:.1f} ms")
    browser = in_browser(2 if quick else 10)
    print(f"in chromium: first page {statistics.median(browser['first_page_s']):.3f} s "
          f"(DOMContentLoaded {statistics.median(browser['dom_content_loaded_s']):.3f} s, load "
          f"{statistics.median(browser['load_event_s']):.3f} s), typo "
          f"to its message {statistics.median(browser['lint_s']) * 1000:.0f} ms, plan click to "
          f"storyboard {statistics.median(browser['plan_click_s']) * 1000:.0f} ms (medians)")
    synth = synthetic_overhead(20_000 if quick else 60_000, 2 if quick else 11)
    print(f"stream overhead, synthetic task ({synth['rate_per_s']:.0f} expansions/s): "
          f"{synth['overhead'] * 100:+.1f} %")
    served = server_overhead(5, 9, 1 if quick else 9)
    print(f"stream overhead, BFS {served['blocks']} blocks in a studio process, SSE client vs "
          f"none: {served['overhead'] * 100:+.1f} % (server vs no server: "
          f"{served['server_vs_direct'] * 100:+.1f} %)")
    verdicts = {
        "first page": (statistics.median(pages), TARGETS["first_page_s"], "s"),
        "lint round trip (quick pass)": (statistics.median(quick_lint), TARGETS["lint_s"], "s"),
        "plan shown (worst warm median)": (max(t["warm_median_s"] for t in shown.values()),
                                           TARGETS["plan_s"], "s"),
        "plan shown (worst first request)": (max(t["first_s"] for t in shown.values()),
                                             TARGETS["plan_s"], "s"),
        "in chromium: first page until the editor holds the file":
            (statistics.median(browser["first_page_s"]), TARGETS["first_page_s"], "s"),
        "in chromium: typo typed until its message shows":
            (statistics.median(browser["lint_s"]), 0.5, "s"),
        "in chromium: plan click until the storyboard is drawn (board_onto_plate)":
            (statistics.median(browser["plan_click_s"]), TARGETS["plan_s"], "s"),
        "stream overhead, synthetic": (synth["overhead"], TARGETS["overhead"], ""),
        "stream overhead, studio process: SSE client vs none": (served["overhead"], TARGETS["overhead"], ""),
    }
    for name, (value, target, _u) in verdicts.items():
        print(f"{name}: {'met' if value < target else 'NOT met'}")
    if quick or args.no_write:
        return 0
    md = ["## Studio (`benchmarks/studio.py`)", "",
          f"Machine: {machine_line()}; load average {load:.2f} at the start (the machine is "
          "shared with other work: timings are inflated by it).",
          f"Command: `{command_line()}` ({time.perf_counter() - started:.0f} s). Raw figures: "
          "`docs/results/studio.json`. Over real HTTP to a server in the same process, and "
          "(lines 'in chromium') in Debian's chromium driven by playwright, drawing included; "
          "medians.", "",
          "| what | measured | target | verdict |", "|---|---|---|---|"]
    for name, (value, target, unit) in verdicts.items():
        shown_v = f"{value * 1000:.1f} ms" if unit == "s" else f"{value * 100:+.1f} %"
        shown_t = f"< {target * 1000:.0f} ms" if unit == "s" else f"<= {target * 100:.0f} %"
        md.append(f"| {name} | {shown_v} | {shown_t} | {'met' if value < target else 'not met'} |")
    md += ["", "Plan shown per thesis scene (GET `/view/plan`: plan + storyboard HTML):", "",
           "| scene | first request ms | warm median ms |", "|---|---|---|"]
    md += [f"| {s} | {t['first_s'] * 1000:.0f} | {t['warm_median_s'] * 1000:.1f} |"
           for s, t in shown.items()]
    md += ["", f"Lint: quick pass (one action re-linted, the others from the cache) median "
           f"{statistics.median(quick_lint) * 1000:.1f} ms, max {max(quick_lint) * 1000:.1f} ms "
           f"over {len(quick_lint)} edits; the full pass (every action, what `secplan ontology "
           f"lint` does) median {statistics.median(full_lint) * 1000:.0f} ms.",
           "", "Stream overhead is the median of back-to-back pairs' ratios (with / without "
           "the stream; which runs first alternates), so that the machine's other load, which "
           "changes from minute to minute, cancels out; best-of-runs ratios for comparison: "
           f"{synth['overhead_min'] * 100:+.1f} % (synthetic), "
           f"{served['overhead_min'] * 100:+.1f} % (server + SSE).",
           "", f"Stream: the synthetic search ran at {synth['rate_per_s']:.0f} expansions/s "
           f"({synth['nodes']} expansions; the search reports every 1024, so the callback runs "
           f"about {synth['rate_per_s'] / 1024:.0f} times a second); the server's BFS "
           f"sent {served['progress_events']} progress events per run. The same search run "
           f"in a plain process (no server) against the studio's, nobody listening: "
           f"{served['server_vs_direct'] * 100:+.1f} % (median {served['direct_s']:.2f} s "
           f"against {served['quiet_s']:.2f} s)."]
    write_section("studio", "\n".join(md) + "\n")
    write_results("studio", {"load_average": load, "browser": browser, "first_page_s": pages, "lint_quick_s": quick_lint,
                             "lint_full_s": full_lint, "plans": shown, "synthetic": synth,
                             "server": served, "targets": TARGETS})
    print("wrote the studio section of docs/benchmarks.md and docs/results/studio.json")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
