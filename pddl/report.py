"""Read a cross-check anywhere: the summary of a results file, as a table and an HTML page.

``secplan report RESULTS.jsonl`` prints what ``crosscheck`` prints at the end of a run
(:func:`print_summary`, shared by both); ``--html FILE`` adds two plots - time per object
count for each planner, and the agreement matrix of the planners - embedded in one
self-contained page (written atomically).
"""

from __future__ import annotations

import base64
import html
import io
import statistics
import sys
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field

from secplan.pddl.crosscheck import CaseResult

#: above this many problems the per-problem table gives way to one row per object count
MAX_ROWS = 200


def load(path: str) -> list[CaseResult]:
    """The problems of a results file (last record of each), in the order they were given."""
    from secplan.errors import InputError
    from secplan.pddl.batch import to_result
    from secplan.scaleout import read_results

    recs = read_results(path)
    if not recs:
        raise InputError("holds no finished problem", where=path)
    for r in recs.values():
        if r["status"] == "ok" and not isinstance(r.get("native"), dict):
            raise InputError(f"task {r['task']!r} is not a crosscheck record (no 'native'); "
                             "report reads the --results of 'secplan crosscheck'", where=path)
    ordered = sorted(recs.values(), key=lambda r: (r.get("index", 0), str(r["task"])))
    return [to_result(r) for r in ordered]


def planners_of(results: Sequence[CaseResult]) -> list[str]:
    """The PDDL planners of a run, in their order in the records."""
    seen: dict[str, None] = {}
    for r in results:
        seen.update(dict.fromkeys(r.planners))
    return list(seen)


def cell(status: str, length, seconds: float) -> str:
    return f"{length} ({seconds:.2f}s)" if status == "solved" else f"{status} ({seconds:.2f}s)"


def row_cells(r: CaseResult, planners: Sequence[str]) -> list[str]:
    """One problem's row of the per-problem table (terminal and HTML alike)."""
    n = r.native
    cells = [r.name, str(r.objects), cell(n["status"], n["length"], n["seconds"])]
    for p in planners:
        i = r.planners.get(p)
        cells.append(cell(i["status"], i["length"], i["seconds"]) if i else "-")
    return cells + [r.native_on_pddl, r.verdict]


VERDICTS = ("agree", "disagree", "undecided", "error")


@dataclass
class _Bucket:
    """The problems of one object count: their verdicts and solve times."""

    verdicts: Counter = field(default_factory=Counter)
    native: list[float] = field(default_factory=list)
    planners: dict[str, list[float]] = field(default_factory=dict)


class Summary:
    """What the end of a cross-check shows, gathered one result at a time.

    ``crosscheck`` and ``report`` print a table (one row per problem up to ``max_rows``
    problems, one per object count above) and the verdict and plan-cost lines; the HTML page
    shows the same. None of it needs a problem's plans, and above ``max_rows`` problems not
    the problem either: a few numbers per problem are kept (its solve times, in the bucket of
    its object count) and the results themselves only while there are at most ``max_rows``.
    So a run of 100,000 problems holds floats, not 100,000 results with their plans.
    """

    def __init__(self, planners: Sequence[str] = (), max_rows: int = MAX_ROWS) -> None:
        self.planners = list(planners)
        self.max_rows = max_rows
        self.n = 0
        self._rows: list[tuple[int, CaseResult]] | None = []
        self._buckets: dict[int, _Bucket] = {}
        self._costs: dict[str, list[int]] = {p: [0, 0] for p in self.planners}  # same, both
        self.native_on_up: Counter = Counter()

    @classmethod
    def of(cls, results: Sequence[CaseResult], planners: Sequence[str] = (),
           max_rows: int = MAX_ROWS) -> Summary:
        out = cls(planners, max_rows)
        for i, r in enumerate(results):
            out.add(r, i)
        return out

    def add(self, r: CaseResult, index: int | None = None) -> None:
        """Count ``r``; ``index`` (its place among the problems given) orders the rows."""
        self.n += 1
        if self._rows is not None:
            self._rows.append((self.n if index is None else index, r))
            if len(self._rows) > self.max_rows:
                self._rows = None  # a table by object count from now on
        b = self._buckets.setdefault(r.objects, _Bucket())
        b.verdicts[r.verdict] += 1
        b.native.append(r.native["seconds"])
        for p in self.planners:
            info = r.planners.get(p)
            if info is None:
                continue
            b.planners.setdefault(p, []).append(info["seconds"])
            if r.native.get("cost") is not None and info.get("cost") is not None:
                c = self._costs[p]
                c[0] += r.native["cost"] == info["cost"]
                c[1] += 1
        self.native_on_up[r.native_on_up] += 1

    def counts(self) -> dict[str, int]:
        """Problems per verdict."""
        total: Counter = Counter()
        for b in self._buckets.values():
            total.update(b.verdicts)
        return {v: total[v] for v in VERDICTS}

    def lines(self) -> list[str]:
        """The verdict counts and, per planner, how often its cost equals the native plan's."""
        c = self.counts()
        lines = [f"{c['agree']} agree, {c['disagree']} disagree, {c['undecided']} undecided"
                 + (f", {c['error']} error" if c["error"] else "")]
        for p in self.planners:
            same, both = self._costs[p]
            if both:
                rest = "" if same == both else " (the rest: a cheaper choice among equally short plans)"
                lines.append(f"{p}: plan cost equal to the native plan's on {same} of {both} "
                             f"solved problems{rest}")
        return lines

    def head_and_rows(self) -> tuple[list[str], list[list[str]]]:
        """The table's column names and cells, for the terminal and the HTML page alike."""
        planners = self.planners
        if self._rows is not None:
            head = ["problem", "objs", "native", *planners, "native on PDDL", "verdict"]
            return head, [row_cells(r, planners) for _, r in sorted(self._rows, key=lambda t: t[0])]
        head = ["objs", "problems", "native s (median)", *[f"{p} s (median)" for p in planners],
                *VERDICTS]
        rows = []
        for n, b in sorted(self._buckets.items()):
            rows.append([str(n), str(sum(b.verdicts.values())), f"{_median(b.native):.3f}",
                         *[f"{_median(b.planners.get(p, [])):.2f}" for p in planners],
                         *(str(b.verdicts[v]) for v in VERDICTS)])
        return head, rows

    def table(self):
        """The rich table of :meth:`head_and_rows`."""
        from rich.table import Table

        title = ("native planner vs PDDL planners" if self._rows is not None else
                 f"native planner vs PDDL planners ({self.n} problems, by object count)")
        head, rows = self.head_and_rows()
        t = Table(title=title)
        for col in head:
            t.add_column(col)
        for row in rows:
            t.add_row(*row)
        return t

    def print(self) -> None:
        """What ``crosscheck`` and ``report`` print: the table and the summary lines."""
        from rich.console import Console

        Console(width=None if sys.stdout.isatty() else 160).print(self.table())
        for line in self.lines():
            print(line)


def print_summary(results: Sequence[CaseResult], planners: Sequence[str]) -> None:
    """What ``crosscheck`` and ``report`` print: the table and the summary lines."""
    Summary.of(results, planners).print()


def _by_objects(results: Sequence[CaseResult]) -> dict[int, list[CaseResult]]:
    groups: dict[int, list[CaseResult]] = {}
    for r in results:
        groups.setdefault(r.objects, []).append(r)
    return groups


def _median(xs) -> float:
    return statistics.median(xs) if xs else float("nan")


def _answer(info: dict) -> tuple[str, int | None] | None:
    """A planner's answer (status, length) when it decided the problem, else None."""
    if info.get("status") == "solved":
        return ("solved", info.get("length"))
    if info.get("status") == "unsolvable":
        return ("unsolvable", None)
    return None


def agreement(results: Sequence[CaseResult], planners: Sequence[str]) -> tuple[list[str], list[list[tuple[int, int]]]]:
    """For every pair of solvers (native first): ``(same answer, both decided)`` counts.

    Two answers are the same when both say unsolvable, or both solve it - with the same
    length when both planners are optimal (the native planner is)."""
    from secplan.pddl.planners import OPTIMAL

    names = ["native", *planners]
    optimal = {"native": True, **{p: OPTIMAL.get(p, False) for p in planners}}
    m = [[(0, 0) for _ in names] for _ in names]
    for r in results:
        answers = {"native": _answer(r.native), **{p: _answer(r.planners.get(p, {})) for p in planners}}
        for i, a in enumerate(names):
            for j, b in enumerate(names):
                x, y = answers[a], answers[b]
                if x is None or y is None:
                    continue
                same = x[0] == y[0] and (x[0] != "solved" or not (optimal[a] and optimal[b])
                                         or x[1] == y[1])
                s, n = m[i][j]
                m[i][j] = (s + same, n + 1)
    return names, m


def _png(fig) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    return base64.b64encode(buf.getvalue()).decode("ascii")


def plots(results: Sequence[CaseResult], planners: Sequence[str]) -> dict[str, str]:
    """Two PNGs (base64): ``time`` - median seconds per object count for each solver (native
    and every PDDL planner, with its PDDL compilation) - and ``agreement``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = {}
    groups = _by_objects(results)
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for name in ["native", *planners]:
        xs, ys = [], []
        for n, rs in sorted(groups.items()):
            secs = [(r.native if name == "native" else r.planners.get(name, {})).get("seconds")
                    for r in rs]
            secs = [s for s in secs if s is not None and s > 0]
            if secs:
                xs.append(n)
                ys.append(_median(secs))
        if xs:
            ax.plot(xs, ys, marker="o", label=name)
    ax.set_xlabel("objects in the scene")
    ax.set_ylabel("seconds per problem (median)")
    ax.set_yscale("log")
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title("time per object count")
    out["time"] = _png(fig)
    plt.close(fig)

    names, m = agreement(results, planners)
    fig, ax = plt.subplots(figsize=(1.4 + 1.1 * len(names), 1.0 + 1.0 * len(names)))
    share = [[(s / n if n else float("nan")) for s, n in row] for row in m]
    im = ax.imshow(share, vmin=0.0, vmax=1.0, cmap="RdYlGn")
    ax.set_xticks(range(len(names)), names, rotation=30, ha="right")
    ax.set_yticks(range(len(names)), names)
    for i, row in enumerate(m):
        for j, (s, n) in enumerate(row):
            ax.text(j, i, f"{s}/{n}" if n else "-", ha="center", va="center", fontsize=9)
    fig.colorbar(im, ax=ax, label="share of problems both decided with the same answer")
    ax.set_title("agreement")
    out["agreement"] = _png(fig)
    plt.close(fig)
    return out


def html_report(results: Sequence[CaseResult], planners: Sequence[str], source: str) -> str:
    """A self-contained HTML page: summary lines, the two plots and the table."""
    imgs = plots(results, planners)
    summary = Summary.of(results, planners)
    head, rows = summary.head_and_rows()
    esc = html.escape
    table_html = ("<table><tr>" + "".join(f"<th>{esc(h)}</th>" for h in head) + "</tr>"
                  + "".join("<tr>" + "".join(f"<td>{esc(c)}</td>" for c in row) + "</tr>"
                            for row in rows) + "</table>")
    bad = [r for r in results if r.verdict in ("disagree", "error")]
    problems = "".join(f"<li><b>{esc(r.name)}</b>: {esc('; '.join(r.problems))}</li>" for r in bad)
    return f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>secplan cross-check: {esc(source)}</title>
<style>body{{font-family:sans-serif;margin:2em}}table{{border-collapse:collapse}}
td,th{{border:1px solid #ccc;padding:2px 6px;font-size:90%}}</style></head><body>
<h1>Cross-check {esc(source)}</h1>
<p>{'<br>'.join(esc(s) for s in summary.lines())}</p>
<ul>{problems}</ul>
<img alt="time per object count" src="data:image/png;base64,{imgs['time']}">
<img alt="agreement matrix" src="data:image/png;base64,{imgs['agreement']}">
<h2>Problems</h2>
{table_html}
</body></html>
"""
