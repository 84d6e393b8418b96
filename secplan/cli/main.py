"""Entry point of the ``secplan`` command.

Sub-commands come from two places: the core modules listed in :data:`CORE_COMMANDS` and
entry points in the group ``secplan.cli`` (plugins). Each provides
``register(subparsers, common)`` which adds its parsers and sets ``func`` — a callable
``func(args) -> int`` — as a default. ``common`` is a parent parser holding ``--ontology``:
a command takes it (``parents=[common]``) only if it loads the ontology, so that the flag
appears exactly where it acts (tests/cli/test_help.py checks every command). ``register`` must stay cheap: heavy dependencies
(open3d, OpenCV, pybullet, unified-planning) are imported inside ``func`` so that the core
installs and runs without the plugins' extras.

Start-up (docs/architecture.md, "Start-up"): :func:`main` registers the plugins only when the
command is not a core one (or no command is given, or ``--help`` comes before it), so that
``secplan plan`` neither scans the entry points nor imports a plugin's package.

Errors: :class:`secplan.errors.InputError` becomes ``secplan: error: ...`` on stderr and exit
code 2; an ``ImportError`` of an optional dependency says which extra to install (exit 2).
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
import warnings
from collections.abc import Callable, Collection, Sequence
from typing import TYPE_CHECKING

from secplan.errors import InputError, MissingExtraError

if TYPE_CHECKING:
    from importlib import metadata

CORE_COMMANDS = (
    "secplan.cli.plan_cmd",
    "secplan.cli.scene_cmd",
    "secplan.cli.ontology_cmd",
    "secplan.cli.demo_cmd",
    "secplan.cli.learn_cmd",
)

# which optional dependency belongs to which extra, for the "install X" message
_EXTRA_OF_MODULE = {
    "unified_planning": "pddl",
    "up_fast_downward": "pddl",
    "up_symk": "pddl",
    "up_pyperplan": "pddl",
    "open3d": "geometry",
    "cv2": "perception",
    "numba": "perception",
    "skimage": "perception",
    "evo": "perception",
    "pybullet": "robot",
    "pybullet_data": "robot",
    "ruckig": "robot",
    "movement_primitives": "robot",
    "matplotlib": "render",
    "dask": "scale",
    "distributed": "scale",
    "scipy": "geometry",
    "numpy": "geometry",
}
#: modules that several extras bring; the command's own package names the extra to install
_SHARED_MODULES = {"numpy", "scipy"}
_EXTRAS = {"pddl", "geometry", "perception", "robot"}


def _missing_extra(module: str, func: Callable) -> str | None:
    """Which extra to install for a missing module, or None where no extra brings it."""
    package = getattr(func, "__module__", "").split(".")
    if module in _SHARED_MODULES and len(package) > 1 and package[1] in _EXTRAS:
        return package[1]
    return _EXTRA_OF_MODULE.get(module)

EPILOG = """\
examples:
  secplan demo                                   # the four thesis scenarios
  secplan plan examples/board_onto_plate.yaml --goal "put_on_top(cutting_board, plate)"
  secplan affordance examples/cut_cucumber.yaml --main cucumber --json
  secplan ontology table --markdown
  secplan ontology lint my_actions.yaml
  secplan --limit yaml=20MiB scene check big_scene.yaml   # raise a read limit for one command
"""


class OneLineParser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose usage errors are one line on stderr (exit 2), like every
    other bad input: ``secplan plan: error: argument --max-depth: invalid int value: 'x'
    (see 'secplan plan --help')``. Sub-command parsers inherit the class."""

    def error(self, message: str):  # type: ignore[override]
        text = " ".join(message.split())
        self.exit(2, f"{self.prog}: error: {text} (see '{self.prog} --help')\n")


def _common_parser() -> argparse.ArgumentParser:
    common = OneLineParser(add_help=False)
    common.add_argument(
        "--ontology",
        metavar="FILE",
        action="append",
        default=None,
        help="overlay a YAML ontology file on the built-in one, by action id: a new id adds an "
        "action, an existing one changes the fields it writes (mappings key by key, null "
        "deletes; docs/ontology.md); may be given several times",
    )
    common.add_argument(
        "--ontology-base",
        metavar="FILE",
        default=None,
        help="a complete ontology file used in place of the built-in one (e.g. what "
        "'secplan learn' wrote; docs/learning.md); --ontology overlays go on top of it",
    )
    return common


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """Build the argument parser: the core commands, and the plugin commands unless ``argv``
    (the command line to be parsed) names a core command (:func:`_needs_plugins`); without
    ``argv`` the full parser."""
    parser = OneLineParser(
        prog="secplan",
        description="Planning for robot manipulation with Semantic Event Chains.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    from secplan import __version__

    parser.add_argument("--version", action="version", version=f"secplan {__version__}")
    parser.add_argument("--limit", action="append", type=_limit, default=[], dest="read_limits",
                        metavar="KIND=SIZE",
                        help="raise or lower a read limit for this command, e.g. --limit "
                        "yaml=10MiB --limit pixels=100M; KIND: yaml, results, line, text, "
                        "image (pixels), cloud (points); the same as its SECPLAN_MAX_* "
                        "variable (docs/reliability.md, 'Read limits'), which it overrides")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    common = _common_parser()
    for name in CORE_COMMANDS:
        importlib.import_module(name).register(sub, common)
    if argv is not None and not _needs_plugins(argv, sub.choices):
        return parser
    for ep in _plugin_entry_points():
        try:
            register: Callable = ep.load()
        except Exception as exc:  # a broken plugin must not break the core CLI
            print(f"secplan: warning: plugin {ep.name!r} failed to load: {exc}", file=sys.stderr)
            continue
        register(sub, common)
    return parser


def _limit(text: str) -> tuple[str, int]:
    """``--limit KIND=SIZE``, checked by :func:`secplan.readers.parse_limit`."""
    from secplan.readers import parse_limit

    try:
        return parse_limit(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _needs_plugins(argv: Sequence[str], core: Collection[str]) -> bool:
    """Whether parsing ``argv`` needs the plugin commands: its command (the first word that
    is not an option) is not a core one, or there is none, or a help flag comes first (the
    top-level help lists every command)."""
    value_next = False
    for tok in argv:
        if value_next:  # the value of a global option (--limit KIND=SIZE)
            value_next = False
            continue
        if tok in ("-h", "--help") or tok == "--":
            return True
        if tok == "--limit":
            value_next = True
        elif not tok.startswith("-"):
            return tok not in core
    return True


def _plugin_entry_points() -> list[metadata.EntryPoint]:
    from secplan.plugins import CLI, entry_points

    return list(entry_points(CLI).values())


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; return the process exit code."""
    from secplan.cli.common import split_knowledge_equals

    argv = split_knowledge_equals(list(sys.argv[1:] if argv is None else argv))
    parser = build_parser(argv)
    args = parser.parse_args(argv)
    func = getattr(args, "func", None)
    if func is None:
        parser.print_help()
        return 2
    from secplan.outputs import session
    from secplan.readers import limits_set

    try:
        with warnings.catch_warnings(), limits_set(args.read_limits), session(parser, args):
            warnings.simplefilter("default", DeprecationWarning)
            warnings.showwarning = _show_warning
            return int(func(args) or 0)
    except InputError as exc:
        print(f"secplan: error: {cli_message(str(exc), args)}", file=sys.stderr)
        return exc.exit_code
    except ModuleNotFoundError as exc:
        top = (exc.name or "").split(".")[0]
        extra = _missing_extra(top, func)
        if extra is None:
            raise
        missing = MissingExtraError(extra, top)
        print(f"secplan: error: {missing}", file=sys.stderr)
        return missing.exit_code
    except KeyboardInterrupt:
        print("secplan: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
    except OSError as exc:
        # a file the user named that cannot be read (permission, a folder, an I/O error)
        # and that no loader turned into an InputError: still bad input, one line, exit 2
        if exc.filename is None:
            raise
        reason = (exc.strerror or type(exc).__name__).lower()
        print(f"secplan: error: {exc.filename}: cannot read or write: {reason}", file=sys.stderr)
        return 2


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """Warnings as one line on stderr (``secplan: warning: ...``), without the source line:
    a deprecated role name (docs/semantics.md, "Roles") is a message for the user; other
    libraries' deprecations are not."""
    from secplan.sec.ontology import DeprecatedRoleWarning

    if issubclass(category, DeprecationWarning) and not issubclass(category, DeprecatedRoleWarning):
        return
    print(f"secplan: warning: {message}", file=sys.stderr)


#: library argument names (as the Python API raises them: ``goal: ...``) -> CLI flag
LIBRARY_ARGUMENTS = {
    "goal": ("goal", "--goal"),
    "main": ("main", "--main"),
    "primary": ("primary", "--primary"),
    "secondary": ("secondary", "--secondary"),
    "planner": ("planners", "--planners"),
    "jobs": ("jobs", "--jobs"),
    "frames": ("frames", "--frames"),
    "rpe_delta": ("rpe_delta", "--rpe-delta"),
    "align": ("align", "--align"),
    "fault": ("inject", "--inject"),
}
_ARGUMENT_PREFIX = re.compile(r"^([a-z_]+)(?=(?: stage \d+)?: )")


def cli_message(message: str, args: argparse.Namespace) -> str:
    """Name the CLI flag in an error the library raised about one of its arguments.

    The Python API names its own parameters (``secplan.plan(..., goal=...)`` raises
    ``goal: ...``); when the command line gave that value through a flag (the namespace has
    it, not ``None``) the message says ``--goal: ...`` instead. A value that came from a file
    (a scene's ``goal:``) keeps the library's name.
    """
    m = _ARGUMENT_PREFIX.match(message)
    if not m or m.group(1) not in LIBRARY_ARGUMENTS:
        return message
    dest, flag = LIBRARY_ARGUMENTS[m.group(1)]
    if getattr(args, dest, None) is None:
        scene = getattr(args, "scene", None)
        if dest == "goal" and isinstance(scene, str):  # the scene file's own goal: field
            from secplan.sec.yamlio import load_file_with_marks

            try:
                where = load_file_with_marks(scene)[1].value(("goal",))
            except InputError:
                where = scene
            return f"{where}: {message}"
        return message
    return flag + message[m.end():]


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
