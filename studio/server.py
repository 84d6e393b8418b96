"""Start the studio's server: bind, print the URL with the token, run uvicorn.

The socket is bound here (not by uvicorn) so that ``port=0`` picks a free port whose number
is known before the URL is printed, and so that tests can run a server in a thread
(:class:`Handle`).
"""

from __future__ import annotations

import socket
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from secplan.errors import InputError
from secplan.studio.security import allowed_hosts, is_loopback, new_token


def bind(host: str, port: int) -> socket.socket:
    """A listening TCP socket on ``host:port`` (InputError when it cannot be had)."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    # accepted connections inherit it: a response's head and body go out at once instead of
    # waiting 40 ms for the client's delayed ACK (Nagle's algorithm)
    sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    try:
        sock.bind((host.strip("[]"), port))
    except OSError as exc:
        sock.close()
        raise InputError(f"cannot listen on {host}:{port}: {exc.strerror or exc}",
                         where="--port") from None
    sock.listen(64)
    sock.set_inheritable(True)
    return sock


@dataclass
class Handle:
    """A running server: its URL (with the token), root and a way to stop it."""

    url: str
    base: str
    token: str
    root: Path
    server: object
    thread: threading.Thread | None = None
    studio: object = None

    def stop(self) -> None:
        """Ask uvicorn to exit and wait for its thread."""
        self.server.should_exit = True  # type: ignore[attr-defined]
        if self.thread is not None:
            self.thread.join(timeout=10)


def prepare(path: str, *, host: str = "127.0.0.1", port: int = 8765,
            allow_remote: bool = False, first: str | None = None) -> tuple[Handle, socket.socket]:
    """Check the arguments, bind, and build the server (not started yet)."""
    import uvicorn

    from secplan.studio.app import Studio, build_app

    target = Path(path)
    if not target.exists():
        raise InputError("no such file or folder", where=path)
    root = target if target.is_dir() else target.parent
    root = root.resolve()
    if target.is_file() and first is None:
        first = target.name
    if not is_loopback(host) and not allow_remote:
        raise InputError(f"{host!r} is not a loopback address; the studio serves and writes "
                         "your files, so listening beyond this machine needs --allow-remote",
                         where="--host")
    sock = bind(host, port)
    port = sock.getsockname()[1]
    token = new_token()
    shown = f"[{host.strip('[]')}]" if ":" in host else host
    studio = Studio(root=root, token=token, first=first)
    app = build_app(studio, hosts=allowed_hosts(shown, port))
    config = uvicorn.Config(app, log_level="warning", lifespan="off", access_log=False)
    server = uvicorn.Server(config)
    base = f"http://{shown}:{port}"
    return Handle(f"{base}/?token={token}", base, token, root, server, studio=studio), sock


def start_in_thread(path: str, **kwargs) -> Handle:
    """Run a server in a daemon thread (tests, benchmarks); returns once it answers."""
    handle, sock = prepare(path, **kwargs)
    thread = threading.Thread(target=handle.server.run, kwargs={"sockets": [sock]},
                              daemon=True, name="secplan-studio")
    thread.start()
    handle.thread = thread
    t0 = time.monotonic()
    while not getattr(handle.server, "started", False):
        if time.monotonic() - t0 > 20 or not thread.is_alive():
            raise RuntimeError("the studio server did not start")
        time.sleep(0.01)
    return handle
