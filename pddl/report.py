"""Read a cross-check anywhere: a results file in the forms planning researchers compare
planners by, as text, one self-contained HTML page and CSV files.

``secplan report RESULTS.jsonl`` prints the disagreements first (each with its problem file),
then what ``crosscheck`` prints at the end of a run (:class:`Summary`, shared by both), then
the field's tables (:class:`Report`): coverage, time-outs and IPC quality and agile scores per
solver, coverage per family, expansions where the planner reports them. ``--html FILE``
writes the same with the cactus plot (:mod:`secplan.pddl.cactus`, inline SVG) as one page
that opens offline; ``--csv DIR`` writes every table as a CSV file (:data:`CSV_FILES`).
The scores are defined in :mod:`secplan.pddl.scores` and docs/pddl.md, "Reports".
"""

from __future__ import annotations

import csv
import functools
import html
import io
import os
import statistics
import sys
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field

from secplan.pddl.crosscheck import CaseResult

#: above this many problems the per-problem table gives way to one row per object count
MAX_ROWS = 200


def load_records(path: str) -> list[dict]:
    """The records of a results file (last one of each problem), in the order given."""
    from secplan.errors import InputError
    from secplan.scaleout import read_results

    recs = read_results(path)
    if not recs:
        raise InputError("holds no finished problem", where=path)
    for r in recs.values():
        if r["status"] == "ok" and not isinstance(r.get("native"), dict):
            raise InputError(f"task {r['task']!r} is not a crosscheck record (no 'native'); "
                             "report reads the --results of 'secplan crosscheck'", where=path)
    return sorted(recs.values(), key=lambda r: (r.get("index", 0), str(r["task"])))


def load(path: str) -> list[CaseResult]:
    """The problems of a results file (last record of each), in the order they were given."""
    from secplan.pddl.batch import to_result

    return [to_result(r) for r in load_records(path)]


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
    """The problems of one object count: their verdicts, the times of the answers (solved
    or unsolvable: a time-out's seconds are the limit, not a time) and the time-outs."""

    verdicts: Counter = field(default_factory=Counter)
    native: list[float] = field(default_factory=list)
    planners: dict[str, list[float]] = field(default_factory=dict)
    timeouts: Counter = field(default_factory=Counter)  # solver -> time-outs


#: statuses whose seconds are a time to an answer (the medians read only these)
_ANSWERED = ("solved", "unsolvable")
#: statuses that ran out of time (or of the native search limits)
_TIMED_OUT = ("timeout", "limit")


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
        if r.native.get("status") in _ANSWERED:
            b.native.append(r.native["seconds"])
        elif r.native.get("status") in _TIMED_OUT:
            b.timeouts["native"] += 1
        for p in self.planners:
            info = r.planners.get(p)
            if info is None:
                continue
            times = b.planners.setdefault(p, [])
            if info.get("status") in _ANSWERED:
                times.append(info["seconds"])
            elif info.get("status") in _TIMED_OUT:
                b.timeouts[p] += 1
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
        # medians over the answered problems only; time-outs counted apart, never as times
        head = ["objs", "problems", "native s (median)", *[f"{p} s (median)" for p in planners],
                *VERDICTS, "time-outs (native" + "".join(f", {p}" for p in planners) + ")"]
        rows = []
        for n, b in sorted(self._buckets.items()):
            rows.append([str(n), str(sum(b.verdicts.values())), f"{_median(b.native):.3f}",
                         *[f"{_median(b.planners.get(p, [])):.2f}" for p in planners],
                         *(str(b.verdicts[v]) for v in VERDICTS),
                         " / ".join(str(b.timeouts[s]) for s in ["native", *planners])])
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


# --- the field's forms: coverage, IPC scores, cactus plot, expansions ---------------------

#: the files ``--csv DIR`` writes, one per table
CSV_FILES = ("scores.csv", "coverage_by_family.csv", "expansions.csv", "disagreements.csv",
             "problems.csv")

Table = tuple[list[str], list[list]]


def _once(method):
    """Compute a :class:`Report` table once (the terminal and the page both show it)."""
    name = method.__name__

    @functools.wraps(method)
    def wrapper(self):
        if name not in self._memo:
            self._memo[name] = method(self)
        return self._memo[name]
    return wrapper


def _num(v: float | None, digits: int = 2) -> str:
    if v is None:
        return "-"
    return f"{v:.{digits}f}" if isinstance(v, float) and not float(v).is_integer() else f"{v:g}"


class Report:
    """The tables of a results file, each as ``(column names, rows)`` of plain values, so
    the terminal, the HTML page and the CSV files show the same numbers.

    ``limit`` is the time limit in seconds (time-outs are drawn there, agile scores use it);
    ``problems_dir`` a folder holding ``NAME.yaml`` per problem, for the links where a
    record names no ``path``.
    """

    def __init__(self, records: Sequence[dict], *, limit: float | None = None,
                 problems_dir: str | None = None) -> None:
        from secplan.pddl.batch import to_result
        from secplan.pddl.scores import best_costs, problem_of, solvers_of, time_limit

        self.results = [to_result(r) for r in records]
        self.planners = planners_of(self.results)
        self.limit, self.limit_source = time_limit(records, limit)
        self.problems = []
        for rec, r in zip(records, self.results):
            meta = dict(rec)
            if not meta.get("path") and problems_dir is not None:
                meta["path"] = os.path.join(problems_dir, f"{r.name}.yaml")
            self.problems.append(problem_of(r, self.planners, meta))
        self.solvers = solvers_of(self.problems)
        self._best = best_costs(self.problems)
        self._memo: dict[str, object] = {}

    @_once
    def summary(self) -> Summary:
        """What ``crosscheck`` prints at the end of a run, of these results."""
        return Summary.of(self.results, self.planners)

    # tables ---------------------------------------------------------------------------

    @_once
    def scores(self) -> Table:
        """Per solver: coverage, time-outs, IPC quality and agile scores."""
        from secplan.pddl.scores import agile_score, coverage, quality

        head = ["solver", "problems", "solved", "proved unsolvable", "time-outs", "other",
                "coverage", "IPC quality", "IPC agile"]
        rows = []
        for s in self.solvers:
            c = coverage(self.problems, s)
            rows.append([s, c.problems, c.solved, c.unsolvable, c.timeouts, c.other, c.decided,
                         round(quality(self.problems, s, self._best), 2),
                         round(agile_score(self.problems, s, self.limit), 2)])
        return head, rows

    @_once
    def by_family(self) -> Table:
        """Coverage (decided problems) and time-outs per family and solver."""
        from secplan.pddl.scores import by_family, coverage

        head = ["family", "problems"]
        for s in self.solvers:
            head += [f"{s} coverage", f"{s} time-outs"]
        rows = []
        for fam, probs in by_family(self.problems).items():
            row: list = [fam, len(probs)]
            for s in self.solvers:
                c = coverage(probs, s)
                row += [c.decided, c.timeouts]
            rows.append(row)
        return head, rows

    @_once
    def expansions(self) -> Table:
        """States expanded, for the solvers that report them."""
        from secplan.pddl.scores import expansions

        ex = expansions(self.problems, self.solvers)
        head = ["solver", "decided with a count", "median", "common problems", "median (common)",
                "total (common)"]
        return head, [[s, e.reported, e.median, e.common_problems, e.common_median,
                       e.common_total] for s, e in ex.items()]

    @_once
    def disagreements(self) -> Table:
        """The problems the solvers disagree on (and those whose task failed), first."""
        head = ["problem", "family", "verdict", "file", "what differs"]
        rows = [[p.name, p.family, p.verdict, p.path or "", "; ".join(p.notes)]
                for p in self.problems if p.verdict in ("disagree", "error")]
        rows.sort(key=lambda r: (r[2] != "disagree", r[0]))
        return head, rows

    @_once
    def per_problem(self) -> Table:
        """One row per problem and solver; a time-out has no time (``wall seconds`` keeps
        what the record says the run took)."""
        head = ["problem", "family", "objects", "verdict", "solver", "status", "seconds",
                "timed out", "wall seconds", "cost", "expanded"]
        rows = []
        for p in self.problems:
            for s, a in p.answers.items():
                rows.append([p.name, p.family, p.objects, p.verdict, s, a.status,
                             round(a.seconds, 4) if a.decided else None, int(a.timed_out),
                             round(a.seconds, 4), a.cost, a.expanded])
        return head, rows

    def tables(self) -> dict[str, Table]:
        """Every table by its CSV file name."""
        return dict(zip(CSV_FILES, (self.scores(), self.by_family(), self.expansions(),
                                    self.disagreements(), self.per_problem())))

    @_once
    def cactus(self) -> str:
        """The cactus plot (inline SVG)."""
        from secplan.pddl.cactus import cactus_svg
        from secplan.pddl.scores import cactus, coverage

        times = {s: cactus(self.problems, s) for s in self.solvers}
        outs = {s: coverage(self.problems, s).timeouts for s in self.solvers}
        return cactus_svg(times, outs, self.limit, len(self.problems))

    def cactus_file(self) -> str:
        """The cactus plot as a stand-alone SVG file (an image viewer needs the namespace;
        inline in the page it is not needed, so the page names no URL at all)."""
        svg = self.cactus().replace("<svg ", '<svg xmlns="http://www.w3.org/2000/svg" ', 1)
        return '<?xml version="1.0" encoding="UTF-8"?>\n' + svg + "\n"

    # output ---------------------------------------------------------------------------

    def limit_line(self) -> str:
        return f"time limit {self.limit:g} s ({self.limit_source})"

    def print(self) -> None:
        """Disagreements, the crosscheck summary, then the field's tables (terminal)."""
        from rich.console import Console
        from rich.table import Table as RichTable

        console = Console(width=None if sys.stdout.isatty() else 160)
        head, rows = self.disagreements()
        if rows:
            print(f"{len(rows)} problem(s) to look at first:")
            for name, _fam, verdict, path, what in rows:
                print(f"  {name} [{verdict}]{' ' + path if path else ''}: {what}")
        self.summary().print()

        def show(title: str, table: Table) -> None:
            t = RichTable(title=title)
            for col in table[0]:
                t.add_column(col)
            for row in table[1]:
                t.add_row(*(_num(v) if not isinstance(v, str) else v for v in row))
            console.print(t)

        show(f"coverage and IPC scores ({self.limit_line()})", self.scores())
        head, rows = self.by_family()  # terminal: one column per solver, "coverage (time-outs)"
        show("coverage by family (time-outs)",
             (head[:2] + self.solvers,
              [row[:2] + [f"{row[2 + 2 * k]} ({row[3 + 2 * k]})" for k in range(len(self.solvers))]
               for row in rows]))
        ex = self.expansions()
        if ex[1]:
            show("states expanded", ex)

    def write_csv(self, folder: str | os.PathLike[str]) -> list[str]:
        """Write every table as ``folder/NAME.csv`` (atomically); the paths written."""
        from secplan.atomic import prepare_dir, write_text

        prepare_dir(folder)
        out = []
        for name, (head, rows) in self.tables().items():
            buf = io.StringIO()
            w = csv.writer(buf, lineterminator="\n")
            w.writerow(head)
            w.writerows(rows)  # the csv module writes None as an empty field
            path = os.path.join(folder, name)
            write_text(path, buf.getvalue())
            out.append(path)
        return out

    def html(self, source: str, page: str | None = None) -> str:
        """One self-contained page (no external URL: inline CSS and SVG); ``page`` is where
        it will be written, so that links to problem files are relative to it."""
        esc = html.escape
        start = os.path.dirname(os.path.abspath(page)) if page else os.getcwd()

        def link(path: str) -> str:
            if not path:
                return ""
            href = os.path.relpath(os.path.abspath(path), start)
            return f'<a href="{esc(href)}">{esc(path)}</a>'

        def table(t: Table, cls: str = "") -> str:
            head, rows = t
            return (f'<table class="{cls}"><tr>' + "".join(f"<th>{esc(h)}</th>" for h in head)
                    + "</tr>" + "".join("<tr>" + "".join(
                        f"<td>{esc(_num(c) if not isinstance(c, str) else c)}</td>" for c in row)
                        + "</tr>" for row in rows) + "</table>")

        _head, bad = self.disagreements()
        if bad:
            items = "".join(f"<li><b>{esc(n)}</b> [{esc(v)}] {link(p)}: {esc(w)}</li>"
                            for n, _f, v, p, w in bad)
            first = f'<h2 id="disagreements">Look at these first ({len(bad)})</h2><ul>{items}</ul>'
        else:
            first = '<h2 id="disagreements">Disagreements</h2><p>none</p>'
        summary = self.summary()
        names, m = agreement(self.results, self.planners)
        agree_rows = [[a, *[(f"{s}/{n}" if n else "-") for s, n in row]] for a, row in zip(names, m)]
        ex = self.expansions()
        return f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>secplan report: {esc(source)}</title>
<style>body{{font-family:sans-serif;margin:2em;max-width:1100px}}table{{border-collapse:collapse;margin:.5em 0 1.5em}}
td,th{{border:1px solid #ccc;padding:2px 6px;font-size:90%;text-align:right}}td:first-child,th:first-child{{text-align:left}}
li{{margin:.2em 0}}</style></head><body>
<h1>Cross-check report: {esc(source)}</h1>
<p>{len(self.problems)} problems; {esc(self.limit_line())}.<br>{'<br>'.join(esc(s) for s in summary.lines())}</p>
{first}
<h2>Coverage and IPC scores</h2>
<p>Coverage: problems decided (a plan the native simulator accepts, or an unrefuted proof of
unsolvability). IPC quality: sum of best known cost / the solver's cost. IPC agile: 1 within
1 s, else 1 - log(t)/log({self.limit:g}), 0 past the limit or undecided. Time-outs count as
undecided.</p>
{table(self.scores(), "scores")}
<h2>Cactus plot</h2>
<p>Problems decided within time t; time-outs are the crosses at the time limit, not times.</p>
{self.cactus()}
<h2>Coverage by family</h2>
{table(self.by_family(), "families")}
<h2>States expanded</h2>
{table(ex, "expansions") if ex[1] else "<p>no solver reports expansions</p>"}
<h2>Agreement (same answer / both decided)</h2>
{table((["", *names], agree_rows), "agreement")}
<h2>Problems</h2>
{table(summary.head_and_rows(), "problems")}
</body></html>
"""

