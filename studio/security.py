"""The studio's security rules: it serves and writes files of the user's disk.

Every request goes through :class:`Guard` (an ASGI middleware) before any route sees it, in
this order, each refusal a plain-text 4xx with one line saying why:

1. **Host header** (DNS rebinding): the ``Host`` must be the address the server listens on
   (``127.0.0.1:PORT``, ``localhost:PORT``, ``[::1]:PORT`` for a loopback bind). A page of
   ``evil.example`` whose name was re-pointed at 127.0.0.1 sends ``Host: evil.example`` and is
   refused (403).
2. **Token**: a random per-run token (:func:`new_token`, in the printed URL as Jupyter does)
   must come with every request: as ``?token=`` (the first page; the answer sets it as an
   HttpOnly, SameSite=Strict cookie so the page's own requests carry it), the cookie, or an
   ``X-Studio-Token`` header (scripts). Compared in constant time. Missing or wrong: 403.
3. **Cross-origin writes**: a request that is not GET/HEAD whose ``Origin`` is not the
   server's own, or whose ``Sec-Fetch-Site`` says another site sent it, is refused (403) even
   with the cookie.
4. **Bounded bodies**: a ``Content-Length`` above the limit is refused (413) before reading;
   a body without one is read (before the app sees it) and cut at the limit (413).

Files are confined to the root by :func:`resolve_under`: relative paths only, no ``..``, and
the resolved path (symlinks followed) must lie under the resolved root.
"""

from __future__ import annotations

import hmac
import ipaddress
import secrets
from collections.abc import Awaitable, Callable, Iterable
from http.cookies import SimpleCookie
from pathlib import Path, PurePosixPath
from urllib.parse import parse_qs

from secplan.errors import InputError

COOKIE = "secplan_studio_token"
HEADER = "x-studio-token"
#: request bodies larger than this are refused: the largest editor buffer we accept
MAX_BODY = 2 * 1024 * 1024
SAFE_METHODS = frozenset({"GET", "HEAD", "OPTIONS"})

Scope = dict
Receive = Callable[[], Awaitable[dict]]
Send = Callable[[dict], Awaitable[None]]


def new_token() -> str:
    """A fresh random token (32 bytes of the OS's randomness, URL-safe text)."""
    return secrets.token_urlsafe(32)


def is_loopback(host: str) -> bool:
    """Is ``host`` (a name or an address) a loopback one: ``localhost``, 127.0.0.0/8, ::1?"""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def allowed_hosts(host: str, port: int) -> frozenset[str]:
    """The ``Host`` header values a server bound to ``host:port`` answers."""
    names = {host}
    if is_loopback(host):
        names |= {"127.0.0.1", "localhost", "[::1]"}
    return frozenset(f"{n}:{port}" for n in names)


def allowed_origins(hosts: Iterable[str]) -> frozenset[str]:
    """The ``Origin`` values of the server's own pages (``http://`` + each allowed host)."""
    return frozenset(f"http://{h}" for h in hosts)


def resolve_under(root: Path, relative: str) -> Path:
    """``relative`` as a path under ``root``, or an :class:`InputError` saying why not.

    Refused: an empty or absolute path, a NUL byte, a ``..`` part, and a path that leaves the
    root once symlinks are followed (a link inside the root that points outside). The result
    is the resolved path (it need not exist)."""
    if not relative or "\0" in relative:
        raise InputError("path: empty or contains a NUL byte", where=repr(relative))
    pure = PurePosixPath(relative.replace("\\", "/"))
    if pure.is_absolute() or (pure.parts and pure.parts[0].endswith(":")):
        raise InputError("path: absolute paths are refused; give a path under the studio's root",
                         where=relative)
    if ".." in pure.parts:
        raise InputError("path: '..' is refused; give a path under the studio's root",
                         where=relative)
    base = root.resolve()
    target = (base / Path(*pure.parts)).resolve()
    if target != base and base not in target.parents:
        raise InputError("path: leaves the studio's root (a symlink pointing outside?)",
                         where=relative)
    return target


def _headers(scope: Scope) -> dict[str, str]:
    return {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope.get("headers", [])}


def token_of(scope: Scope, headers: dict[str, str]) -> str | None:
    """The token a request carries: query ``token``, the header, or the cookie (that order)."""
    query = parse_qs(scope.get("query_string", b"").decode("latin-1"))
    if query.get("token"):
        return query["token"][0]
    if HEADER in headers:
        return headers[HEADER]
    if "cookie" in headers:
        jar: SimpleCookie = SimpleCookie()
        try:
            jar.load(headers["cookie"])
        except Exception:  # a malformed cookie header carries no token
            return None
        if COOKIE in jar:
            return jar[COOKIE].value
    return None


async def _refuse(send: Send, status: int, message: str) -> None:
    body = (message + "\n").encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"text/plain; charset=utf-8"),
                            (b"content-length", str(len(body)).encode())]})
    await send({"type": "http.response.body", "body": body})


class Guard:
    """ASGI middleware applying the module's four rules before the app sees a request."""

    def __init__(self, app: Callable, *, token: str, hosts: frozenset[str],
                 max_body: int = MAX_BODY) -> None:
        self.app = app
        self.token = token
        self.hosts = hosts
        self.origins = allowed_origins(hosts)
        self.max_body = max_body

    def check(self, scope: Scope) -> tuple[int, str] | None:
        """The refusal (status, reason) for a request's head, or None when it may go on."""
        h = _headers(scope)
        if h.get("host", "") not in self.hosts:
            return 403, f"refused: Host header {h.get('host', '')!r} is not this server's"
        given = token_of(scope, h)
        if given is None or not hmac.compare_digest(given.encode(), self.token.encode()):
            return 403, ("refused: missing or wrong token; open the URL that "
                         "'secplan studio' printed (it ends in ?token=...)")
        if scope.get("method", "GET") not in SAFE_METHODS:
            origin = h.get("origin")
            if origin is not None and origin not in self.origins:
                return 403, f"refused: cross-origin write from {origin!r}"
            if h.get("sec-fetch-site", "same-origin") not in ("same-origin", "none"):
                return 403, "refused: cross-site write (Sec-Fetch-Site)"
        length = h.get("content-length")
        if length is not None:
            try:
                n = int(length)
            except ValueError:
                return 400, "refused: Content-Length is not a number"
            if n > self.max_body:
                return 413, f"refused: request body of {n} bytes is over the {self.max_body} limit"
        return None

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "websocket":  # the studio has none: refuse them all
            await send({"type": "websocket.close", "code": 1008})
            return
        if scope["type"] != "http":  # lifespan
            await self.app(scope, receive, send)
            return
        refusal = self.check(scope)
        if refusal is not None:
            await _refuse(send, *refusal)
            return
        # the body (bounded, so buffering it is cheap) is read here, before the app, so that
        # one without a Content-Length is cut at the limit with a 413 and not a broken read
        chunks: list[bytes] = []
        seen = 0
        while True:
            message = await receive()
            if message["type"] != "http.request":
                return  # the client went away
            chunk = message.get("body", b"")
            seen += len(chunk)
            if seen > self.max_body:
                await _refuse(send, 413, f"refused: request body is over the {self.max_body} "
                              "byte limit")
                return
            chunks.append(chunk)
            if not message.get("more_body", False):
                break
        pending = [{"type": "http.request", "body": b"".join(chunks), "more_body": False}]

        async def replay() -> dict:
            return pending.pop() if pending else await receive()

        await self.app(scope, replay, send)
