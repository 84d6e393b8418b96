"""``secplan studio [PATH]``: start the local workbench and print its address."""

from __future__ import annotations

import argparse
import sys

from secplan.cli.common import formatter

EXAMPLES = """\
examples:
  secplan studio examples/                        # every scene and overlay of the folder
  secplan studio examples/board_onto_plate.yaml   # its folder, that file opened first
  secplan studio . --port 9000 --no-browser
  secplan studio examples/ --open kitchen_tray.yaml

security: listens on 127.0.0.1 only (another --host needs --allow-remote); every request
must carry the token of the printed URL; only files under the folder are served or saved.
See docs/studio.md.
"""


def register(sub, common) -> None:
    p = sub.add_parser("studio", help="local web workbench: edit, lint, see scenes, plan",
                       description="Start a local web server for editing scenes and ontology "
                       "overlays with live lint, seeing a scene's SEM, affordances and plan "
                       "storyboard, and running the planner with live progress. Prints the "
                       "address (with its per-run token) and opens it in a browser. Ctrl-C "
                       "stops it. Needs the 'studio' extra.",
                       epilog=EXAMPLES, formatter_class=formatter())
    p.add_argument("path", nargs="?", default=".", metavar="PATH",
                   help="a scene, an ontology overlay, or a folder of them (default: .); "
                   "a file's folder is the root and the file is opened first")
    p.add_argument("--port", type=int, default=8765,
                   help="TCP port (default 8765; 0 picks a free one)")
    p.add_argument("--host", default="127.0.0.1",
                   help="address to listen on (default 127.0.0.1; others need --allow-remote)")
    p.add_argument("--allow-remote", action="store_true",
                   help="allow a --host that is not loopback (prints a warning)")
    p.add_argument("--no-browser", action="store_true", help="do not open a browser")
    p.add_argument("--open", metavar="FILE", dest="first",
                   help="the file (under the root) to open first in the editor")
    p.set_defaults(func=_studio)


def _studio(args: argparse.Namespace) -> int:
    from secplan.studio.server import prepare
    from secplan.studio.security import is_loopback

    if not 0 <= args.port <= 65535:
        from secplan.errors import InputError

        raise InputError(f"must be 0-65535, got {args.port}", where="--port")
    handle, sock = prepare(args.path, host=args.host, port=args.port,
                           allow_remote=args.allow_remote, first=args.first)
    if not is_loopback(args.host):
        print(f"secplan: warning: listening on {args.host}: anyone who can reach it and has "
              "the token can read and write the files under the root", file=sys.stderr)
    print(f"secplan studio: serving {handle.root}")
    print(f"  open {handle.url}", flush=True)
    if not args.no_browser:
        import webbrowser

        try:
            webbrowser.open(handle.url)
        except Exception:  # no browser here: the printed URL is enough
            pass
    try:
        handle.server.run(sockets=[sock])
    except KeyboardInterrupt:
        pass
    return 0
