"""The CLI's sub-commands, enumerated from the parser (shared by the tests that must cover
every command, so that a new one is covered automatically)."""

from __future__ import annotations

import argparse
from collections.abc import Iterator


def leaves(parser: argparse.ArgumentParser,
           prefix: tuple = ()) -> Iterator[tuple[str, argparse.ArgumentParser]]:
    """``("pddl export", its parser)`` for every command without sub-commands of its own."""
    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subs:
        yield " ".join(prefix), parser
    for a in subs:
        for name, sp in a.choices.items():
            yield from leaves(sp, prefix + (name,))
