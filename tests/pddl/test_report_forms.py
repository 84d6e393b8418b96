"""``secplan report`` in the field's forms: coverage, IPC scores, the cactus plot, CSV, HTML.

The records here are written by hand (the fields ``crosscheck --results`` writes), so each
test knows what every solver did; the numbers are checked against direct counts of them.
"""

from __future__ import annotations

import csv
import json
import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from secplan.cli.main import main
from secplan.pddl.cactus import axes_for
from secplan.pddl.report import CSV_FILES, Report
from secplan.pddl.scores import agile, family_of

STATUSES = ("solved", "unsolvable", "timeout", "error", "unsupported")


def record(i: int, name: str, native: tuple, planners: dict[str, tuple], *,
           verdict: str = "agree", problems=(), timeout: float | None = 30.0) -> dict:
    """One results-file record; an answer is ``(status, seconds, cost, expanded)``."""
    def info(a):
        status, seconds, cost, expanded = a
        return {"status": status, "length": (cost // 1000 if cost else None) if status == "solved" else None,
                "cost": cost if status == "solved" else None, "seconds": seconds,
                "expanded": expanded, "plan": [], "message": ""}
    rec = {"task": name, "index": i, "name": name, "goal": "g", "knowledge": False, "status": "ok",
           "objects": 5, "native": info(native), "planners": {p: info(a) for p, a in planners.items()},
           "native_on_pddl": "valid", "verdict": verdict, "problems": list(problems)}
    if timeout is not None:
        rec["timeout"] = timeout
    return rec


@pytest.fixture()
def records():
    """Four problems of two families; fd times out on one and is slower and dearer on one."""
    return [
        record(0, "0000-tower-5", ("solved", 0.01, 2000, 3), {"fd": ("solved", 2.0, 2000, 5)}),
        record(1, "0001-tower-6", ("solved", 0.02, 3000, 4), {"fd": ("timeout", 30.7, None, None)},
               verdict="undecided"),
        record(2, "0002-clutter-5", ("solved", 0.5, 1000, 1), {"fd": ("solved", 8.0, 1200, 9)},
               verdict="disagree", problems=["fd optimal cost 1200 > native plan's cost 1000"]),
        record(3, "0003-clutter-4", ("unsolvable", 0.1, None, 7), {"fd": ("unsolvable", 1.5, None, 2)}),
    ]


def write(tmp_path: Path, records) -> Path:
    path = tmp_path / "r.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in records))
    return path


def test_family_of_reads_the_generator_names():
    assert family_of("0012-board_towers-17") == "board_towers"
    assert family_of("0004-unsolvable-3") == "unsolvable"


def test_agile_score_follows_the_ipc_formula():
    assert agile(1.0, 300) == 1.0 and agile(301, 300) == 0.0
    assert agile(30.0, 300.0) == pytest.approx(1 - math.log(30) / math.log(300))


def test_scores_by_hand(records):
    rep = Report(records)
    head, rows = rep.scores()
    by = {r[0]: dict(zip(head, r)) for r in rows}
    assert by["native"]["coverage"] == 4 and by["fd"]["coverage"] == 3
    assert by["fd"]["time-outs"] == 1 and by["native"]["time-outs"] == 0
    # quality: best/own cost; an unrefuted proof of unsolvability scores 1
    assert by["native"]["IPC quality"] == 4.0
    assert by["fd"]["IPC quality"] == pytest.approx(1 + 1000 / 1200 + 1, abs=0.01)
    assert by["fd"]["IPC agile"] == pytest.approx(
        sum(1 - math.log(t) / math.log(30) for t in (2.0, 8.0, 1.5)), abs=0.01)
    assert rep.limit == 30.0 and rep.limit_source == "the results"


def test_a_refuted_unsolvable_and_an_invalid_plan_decide_nothing():
    recs = [record(0, "a", ("solved", 0.1, 1000, 1), {"fd": ("unsolvable", 1.0, None, None)},
                   verdict="disagree")]
    recs[0]["planners"]["fd"]["status"] = "unsolvable"
    bad = record(1, "b", ("solved", 0.1, 1000, 1), {"fd": ("solved", 1.0, 1000, 2)}, verdict="disagree")
    bad["planners"]["fd"]["native_check"] = "step 1: put_on_top(a, b) does not apply"
    rows = {r[0]: r for r in Report(recs + [bad]).scores()[1]}
    assert rows["fd"][6] == 0 and rows["native"][6] == 2


answers = st.tuples(st.sampled_from(STATUSES), st.floats(0.001, 60.0), st.integers(1, 9),
                    st.integers(0, 50))


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(answers, answers, st.sampled_from(["tower", "clutter", "board"])),
                min_size=1, max_size=25))
def test_coverage_equals_a_direct_count(draw):
    recs = [record(i, f"{i:04d}-{fam}-5", (n[0], n[1], n[2] * 1000, n[3]),
                   {"fd": (f[0], f[1], f[2] * 1000, f[3])}) for i, (n, f, fam) in enumerate(draw)]
    rep = Report(recs)

    def decided(rec, who):
        info = rec["native"] if who == "native" else rec["planners"][who]
        someone_solved = rec["native"]["status"] == "solved" or rec["planners"]["fd"]["status"] == "solved"
        return info["status"] == "solved" or (info["status"] == "unsolvable" and not someone_solved)

    rows = {r[0]: r for r in rep.scores()[1]}
    for who in ("native", "fd"):
        assert rows[who][6] == sum(decided(r, who) for r in recs)
        timeouts = sum((r["native"] if who == "native" else r["planners"][who])["status"] == "timeout"
                       for r in recs)
        assert rows[who][4] == timeouts
    head, fam_rows = rep.by_family()
    col = head.index("fd coverage")
    assert sum(r[col] for r in fam_rows) == rows["fd"][6]
    for r in fam_rows:
        assert r[col] == sum(decided(x, "fd") for x in recs if x["name"].split("-")[1] == r[0])


def _svg(page: str) -> ET.Element:
    m = re.search(r"<svg class=\"cactus-plot\".*?</svg>", page, re.DOTALL)
    assert m, "no cactus plot in the page"
    return ET.fromstring(m.group(0))


def test_a_timeout_is_drawn_at_the_limit_not_as_a_time(records):
    rep = Report(records)
    svg = ET.fromstring(rep.cactus())
    ax = axes_for({"native": [0.01, 0.02, 0.1, 0.5], "fd": [1.5, 2.0, 8.0]}, 30.0, 4)
    line = svg.find(".//polyline[@data-solver='fd']")
    xs = {round(float(p.split(",")[0]), 1) for p in line.get("points").split()}
    ys = [float(p.split(",")[1]) for p in line.get("points").split()]
    assert xs == {round(ax.x(t), 1) for t in (1.5, 2.0, 8.0)}  # the three decided, no 30.7
    assert round(ax.x(30.7), 1) not in xs and line.get("data-decided") == "3"
    assert min(ys) == pytest.approx(ax.y(3), abs=0.1)  # the line climbs to 3, not 4
    mark = svg.find(".//g[@class='timeouts'][@data-solver='fd']")
    assert mark.get("data-count") == "1" and float(mark.get("data-seconds")) == 30.0
    cross = [float(v) for v in re.findall(r"[-\d.]+", mark.find("path").get("d"))]
    assert (cross[0] + cross[2]) / 2 == pytest.approx(ax.x(30.0), abs=0.1)  # at the limit
    assert svg.find(".//g[@class='timeouts'][@data-solver='native']") is None
    limit = svg.find(".//line[@class='limit']")
    assert float(limit.get("x1")) == pytest.approx(ax.x(30.0), abs=0.1)


def test_the_page_is_self_contained_and_lists_disagreements_first(records, tmp_path, capsys):
    results = write(tmp_path, records)
    (tmp_path / "suite").mkdir()
    (tmp_path / "suite" / "0002-clutter-5.yaml").write_text("objects: []\n")
    page = tmp_path / "out" / "report.html"
    assert main(["report", str(results), "--html", str(page), "--problems",
                 str(tmp_path / "suite")]) == 0
    out = capsys.readouterr().out
    assert out.index("0002-clutter-5 [disagree]") < out.index("coverage and IPC scores")
    text = page.read_text()
    assert not re.search(r"https?:|//cdn|<script|<link|src=", text)
    assert text.index('id="disagreements"') < text.index("Coverage and IPC scores")
    href = re.search(r'<a href="([^"]+)">', text).group(1)
    assert (page.parent / href).resolve() == (tmp_path / "suite" / "0002-clutter-5.yaml").resolve()
    _svg(text)  # parses as XML


def test_csv_writes_every_table(records, tmp_path):
    results = write(tmp_path, records)
    out = tmp_path / "tables"
    assert main(["report", str(results), "--csv", str(out)]) == 0
    rep = Report(records)
    for name, (head, rows) in rep.tables().items():
        with open(out / name, newline="") as fh:
            got = list(csv.reader(fh))
        assert got[0] == head and len(got) == len(rows) + 1
    with open(out / "problems.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    fd_timeout = next(r for r in rows if r["problem"] == "0001-tower-6" and r["solver"] == "fd")
    assert fd_timeout["seconds"] == "" and fd_timeout["timed out"] == "1"
    assert set(CSV_FILES) == {p.name for p in out.iterdir()}
    assert main(["report", str(results), "--csv", str(out)]) == 2  # no overwrite without --force


def test_the_time_limit_comes_from_the_option_else_the_default(records, tmp_path, capsys):
    for r in records:
        del r["timeout"]
    rep = Report(records)
    assert rep.limit == 120.0 and "pass --time-limit" in rep.limit_source
    assert Report(records, limit=10.0).limit == 10.0
    with pytest.raises(SystemExit) as exit_:
        main(["report", str(write(tmp_path, records)), "--time-limit", "-3"])
    assert exit_.value.code == 2
    assert "--time-limit" in capsys.readouterr().err


def test_crosscheck_records_the_problem_file_and_the_limit(tmp_path, capsys):
    suite = tmp_path / "suite"
    assert main(["suite", "generate", "--n", "3", "--seed", "1", "--max-objects", "5",
                 "-o", str(suite)]) == 0
    out = tmp_path / "r.jsonl"
    assert main(["crosscheck", "--suite", str(suite), "--planners", "none", "--scheduler", "none",
                 "--timeout", "7", "--results", str(out)]) == 0
    rep = Report([json.loads(x) for x in out.read_text().splitlines()])
    assert rep.limit == 7.0
    assert all(Path(p.path).is_file() for p in rep.problems)
    capsys.readouterr()


def test_cactus_writes_the_plot_alone(records, tmp_path):
    out = tmp_path / "cactus.svg"
    assert main(["report", str(write(tmp_path, records)), "--cactus", str(out)]) == 0
    svg = ET.parse(out).getroot()
    assert svg.tag == "{http://www.w3.org/2000/svg}svg"
    lines = svg.findall(".//{http://www.w3.org/2000/svg}polyline")
    assert {ln.get("data-solver"): ln.get("data-decided") for ln in lines} == {"native": "4", "fd": "3"}
