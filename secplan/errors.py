"""Errors that the CLI turns into one-line messages and exit codes.

Every problem caused by what a user gave us (a file, a field, an argument) is raised as
:class:`InputError`; the CLI prints ``secplan: error: <message>`` and exits with 2. Code
that finds a bug of its own raises anything else, which is a real traceback.
"""

from __future__ import annotations


class InputError(ValueError):
    """Bad input from the user: a file, a line, a field or an argument.

    The message must be one line and name where the problem is (``scene.yaml:4:7: ...``,
    ``--window: ...``) and what is wrong.
    """

    exit_code = 2

    def __init__(self, message: str, *, where: str | None = None) -> None:
        self.where = where
        text = f"{where}: {message}" if where else message
        super().__init__(" ".join(text.split("\n")))


class MissingExtraError(InputError):
    """A command needs an optional dependency group that is not installed."""

    def __init__(self, extra: str, module: str) -> None:
        super().__init__(
            f"this command needs the '{extra}' extra (missing module {module!r}); "
            f"install it with: pip install 'secplan[{extra}]'"
        )


def suggest(name: str, choices: list[str] | tuple[str, ...] | set[str]) -> str:
    """Return a ' (did you mean X?)' hint for a misspelt name, or an empty string."""
    import difflib

    close = difflib.get_close_matches(name, sorted(choices), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""
