"""How planning researchers compare planners: coverage, IPC scores, cactus curves, expansions.

Plain functions over the problems of a cross-check results file (:mod:`secplan.pddl.report`
reads it); every solver - the native planner and each PDDL planner - is scored alike.
The definitions, with the reasons for each choice, are in docs/pddl.md, "Reports":

* **decided**: a plan the native simulator accepts (``native_check`` ``valid ...`` where the
  record has one), or a proof of unsolvability that no solver contradicted with a valid plan.
  A plan that fails the simulator, and an "unsolvable" that another solver refuted, decide
  nothing.
* **coverage**: decided problems, per solver and per family.
* **time-out**: a PDDL planner's ``timeout``, the native planner's search ``limit``. It is
  counted and drawn at the time limit, never as a time.
* **IPC quality**: sum over problems of ``best known cost / the solver's cost`` (0 when not
  decided; a proof of unsolvability scores 1). Costs are the PDDL metric (``cost``) where
  every plan of the problem has one, else plan lengths.
* **IPC agile**: sum over problems of 1 if decided within 1 s, 0 if not decided or slower
  than the limit, else ``1 - log(t) / log(limit)``.

>>> agile(0.5, 300.0), agile(300.0, 300.0), round(agile(10.0, 100.0), 3)
(1.0, 0.0, 0.5)
"""

from __future__ import annotations

import math
import re
import statistics
from collections.abc import Sequence
from dataclasses import dataclass

from secplan.pddl.crosscheck import CaseResult

#: the name of the native planner among the solvers
NATIVE = "native"
#: statuses that mean "ran out of time (or of its search limit)": drawn at the limit
TIMEOUT_STATUSES = ("timeout", "limit")
#: ``crosscheck --timeout``'s default, the limit assumed when the results name none
DEFAULT_LIMIT = 120.0

_FAMILY = re.compile(r"^(?:\d+-)?(?P<family>.+?)(?:-\d+)*$")


def family_of(name: str) -> str:
    """The generator family of a problem from its name (``suite generate`` names problems
    ``NNNN-FAMILY-OBJECTS``): the name without its leading index and trailing numbers.

    >>> family_of("0003-board_towers-17"), family_of("tower-6"), family_of("cup_on_board")
    ('board_towers', 'tower', 'cup_on_board')
    """
    m = _FAMILY.match(name)
    return m.group("family") if m else name


@dataclass(frozen=True)
class Answer:
    """What one solver said about one problem, as the scores read it."""

    status: str  # solved | unsolvable | timeout | limit | error | invalid | refuted | ...
    seconds: float
    cost: float | None = None
    expanded: int | None = None

    @property
    def decided(self) -> bool:
        """A valid plan or an uncontradicted proof of unsolvability."""
        return self.status in ("solved", "unsolvable")

    @property
    def timed_out(self) -> bool:
        return self.status in TIMEOUT_STATUSES


@dataclass(frozen=True)
class Problem:
    """One problem of the results: its name, family, file and each solver's answer."""

    name: str
    family: str
    objects: int
    verdict: str
    answers: dict[str, Answer]
    path: str | None = None
    notes: tuple[str, ...] = ()


def _valid(info: dict) -> bool:
    check = info.get("native_check")
    return check is None or str(check).startswith("valid")


def _answer(info: dict | None, use_cost: bool) -> Answer:
    if not info:
        return Answer("missing", 0.0)
    status = str(info.get("status"))
    if status == "solved" and not _valid(info):
        status = "invalid"
    measure = info.get("cost") if use_cost else info.get("length")
    exp = info.get("expanded")
    return Answer(status, float(info.get("seconds") or 0.0),
                  measure if status == "solved" and isinstance(measure, (int, float)) else None,
                  int(exp) if isinstance(exp, (int, float)) and not isinstance(exp, bool) else None)


def problem_of(r: CaseResult, planners: Sequence[str], meta: dict | None = None) -> Problem:
    """The :class:`Problem` of one result; ``meta`` is its record (``path``, ``family``)."""
    meta = meta or {}
    infos = {NATIVE: dict(r.native), **{p: r.planners.get(p) for p in planners}}
    if r.native_on_pddl == "invalid":  # the native plan is no plan of the PDDL problem
        infos[NATIVE]["native_check"] = "invalid on the PDDL problem"
    solved = [i for i in infos.values() if i and i.get("status") == "solved"]
    use_cost = bool(solved) and all(i.get("cost") is not None for i in solved)
    answers = {s: _answer(i, use_cost) for s, i in infos.items()}
    if any(a.status == "solved" for a in answers.values()):  # a valid plan refutes "unsolvable"
        answers = {s: (Answer("refuted", a.seconds, None, a.expanded) if a.status == "unsolvable"
                       else a) for s, a in answers.items()}
    return Problem(r.name, str(meta.get("family") or family_of(r.name)), r.objects, r.verdict,
                   answers, meta.get("path"), tuple(r.problems))


def solvers_of(problems: Sequence[Problem]) -> list[str]:
    """``native`` and then the PDDL planners, in their order in the records."""
    seen: dict[str, None] = {}
    for p in problems:
        seen.update(dict.fromkeys(p.answers))
    return list(seen)


@dataclass(frozen=True)
class Coverage:
    """Counts of one solver on a set of problems."""

    problems: int
    solved: int
    unsolvable: int
    timeouts: int
    other: int  # error, invalid plan, refuted "unsolvable", unsupported, missing

    @property
    def decided(self) -> int:
        return self.solved + self.unsolvable


def coverage(problems: Sequence[Problem], solver: str) -> Coverage:
    """How many of ``problems`` ``solver`` solved, proved unsolvable, ran out of time on."""
    solved = unsolvable = timeouts = 0
    for p in problems:
        a = p.answers.get(solver)
        if a is None:
            continue
        solved += a.status == "solved"
        unsolvable += a.status == "unsolvable"
        timeouts += a.timed_out
    n = len(problems)
    return Coverage(n, solved, unsolvable, timeouts, n - solved - unsolvable - timeouts)


def by_family(problems: Sequence[Problem]) -> dict[str, list[Problem]]:
    """The problems grouped by family, families in name order."""
    out: dict[str, list[Problem]] = {}
    for p in problems:
        out.setdefault(p.family, []).append(p)
    return dict(sorted(out.items()))


def agile(seconds: float, limit: float) -> float:
    """IPC agile score of a problem decided in ``seconds`` under a time limit ``limit``."""
    if seconds <= 1.0:
        return 1.0
    if seconds > limit or limit <= 1.0:
        return 0.0
    return 1.0 - math.log(seconds) / math.log(limit)


def best_costs(problems: Sequence[Problem]) -> list[float | None]:
    """Per problem, the cheapest plan any solver found (None where none found one)."""
    out = []
    for p in problems:
        costs = [a.cost for a in p.answers.values() if a.status == "solved" and a.cost is not None]
        out.append(min(costs) if costs else None)
    return out


def quality(problems: Sequence[Problem], solver: str, best: Sequence[float | None] | None = None) -> float:
    """IPC quality score of ``solver``: sum of best known cost / its cost over the problems."""
    best = best_costs(problems) if best is None else best
    total = 0.0
    for p, b in zip(problems, best):
        a = p.answers.get(solver)
        if a is None or not a.decided:
            continue
        if a.status == "unsolvable":
            total += 1.0
        elif a.cost is not None and b is not None:
            total += b / a.cost if a.cost > 0 else 1.0
    return total


def agile_score(problems: Sequence[Problem], solver: str, limit: float) -> float:
    """IPC agile score of ``solver`` over ``problems`` (see :func:`agile`)."""
    return sum(agile(a.seconds, limit) for p in problems
               if (a := p.answers.get(solver)) is not None and a.decided)


def cactus(problems: Sequence[Problem], solver: str) -> list[float]:
    """The sorted times of the problems ``solver`` decided: the k-th is the time by which it
    had decided k problems. Time-outs and failures are not in it."""
    return sorted(a.seconds for p in problems
                  if (a := p.answers.get(solver)) is not None and a.decided)


@dataclass(frozen=True)
class Expansions:
    """States expanded by one solver: where it reports them, and on the common problems."""

    reported: int  # decided problems with a count
    median: float | None  # over those
    common_problems: int  # problems every reporting solver decided, with a count
    common_median: float | None
    common_total: int | None


def expansions(problems: Sequence[Problem], solvers: Sequence[str]) -> dict[str, Expansions]:
    """Expansion counts for the solvers that report them (Fast Downward, the native A*)."""
    reporting = [s for s in solvers
                 if any((a := p.answers.get(s)) and a.decided and a.expanded is not None
                        for p in problems)]
    common = [p for p in problems
              if all((a := p.answers.get(s)) and a.decided and a.expanded is not None
                     for s in reporting)]
    out = {}
    for s in reporting:
        own = [a.expanded for p in problems
               if (a := p.answers.get(s)) and a.decided and a.expanded is not None]
        com = [p.answers[s].expanded for p in common]
        out[s] = Expansions(len(own), statistics.median(own) if own else None, len(com),
                            statistics.median(com) if com else None,
                            sum(com) if com else None)  # type: ignore[arg-type]
    return out


def time_limit(records: Sequence[dict], given: float | None) -> tuple[float, str]:
    """The time limit of a run and where it comes from: ``--time-limit``, else the records'
    ``timeout`` (crosscheck writes it), else crosscheck's default."""
    if given is not None:
        return given, "--time-limit"
    found = [float(r["timeout"]) for r in records if isinstance(r.get("timeout"), (int, float))]
    if found:
        return max(found), "the results"
    return DEFAULT_LIMIT, "crosscheck's default: the results name none, pass --time-limit"
