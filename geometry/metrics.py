"""Scores for the geometric reasoning against ground truth (the thesis's protocol, Sec. 3.3.1).

The thesis calls a pair a success "if and only if the 3d-cone of the found angles is
entirely within the cone defined by ground truth", where the ground truth gives the
*access* angles, and it relaxes this to "the center of the computed cone must be within
the allowed cone of the ground truth". Read with access (free) cones, as the thesis does:

* **relaxed**: the recommended free direction is free in the ground truth;
* **strict**: relaxed holds, and every direction the method calls free is free in the
  ground truth (checked on a 4,000-direction lattice, about 3.2 degrees apart). A method
  that calls everything blocked fails both: it offers no free direction.

Relations are scored as sets of scene-file strings ("A on B", "A beside B" with the names
sorted), and touching as a set of unordered pairs: precision, recall and F1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .cones import fibonacci_sphere, in_union
from .reasoning import PairDirections

LATTICE = 4000


@dataclass(frozen=True)
class ConeScore:
    """One pair's outcome: both criteria and how much of the true free space is offered."""

    strict: bool
    relaxed: bool
    free_share: float  # computed free area / true free area (1 = nothing lost, 0 = none)


def score_pair(result: PairDirections, truth) -> ConeScore:
    """Score one ordered pair; ``truth`` is a :class:`~secplan.geometry.ground_truth.PairTruth`."""
    grid = fibonacci_sphere(LATTICE)
    true_blocked = truth.blocked_samples
    mine_free = ~in_union(grid, result.blocked)
    relaxed = bool(not truth.blocked(result.free)[0])
    strict = relaxed and not bool(np.any(mine_free & true_blocked))
    true_free = int((~true_blocked).sum())
    share = float((mine_free & ~true_blocked).sum() / true_free) if true_free else 0.0
    return ConeScore(strict, relaxed, share)


@dataclass(frozen=True)
class SetScore:
    """Precision, recall and F1 of a predicted set against a true set."""

    tp: int
    fp: int
    fn: int

    @property
    def precision(self) -> float:
        """tp / (tp + fp); 1 when nothing was predicted and nothing was true."""
        return self.tp / (self.tp + self.fp) if self.tp + self.fp else float(self.fn == 0)

    @property
    def recall(self) -> float:
        """tp / (tp + fn); 1 when nothing was true."""
        return self.tp / (self.tp + self.fn) if self.tp + self.fn else 1.0

    @property
    def f1(self) -> float:
        """Harmonic mean of precision and recall."""
        p, r = self.precision, self.recall
        return 2 * p * r / (p + r) if p + r else 0.0

    def __add__(self, other: SetScore) -> SetScore:
        return SetScore(self.tp + other.tp, self.fp + other.fp, self.fn + other.fn)


def score_sets(predicted, true) -> SetScore:
    """Compare two sets of hashable items (relation strings, frozensets of names...)."""
    p, t = set(predicted), set(true)
    return SetScore(len(p & t), len(p - t), len(t - p))
