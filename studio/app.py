"""The studio's ASGI application: a page, its fragments and a small JSON API.

Routes (all behind :class:`secplan.studio.security.Guard`):

=========================  =====  ==========================================================
``/``                      GET    the page (``?file=`` opens that file first)
``/static/...``            GET    vendored htmx and CodeMirror, the page's script and style
``/api/files``             GET    the YAML files under the root, each with its kind
``/api/file?path=``        GET    one file's text and version
``/api/lint``              POST   ``{path, text, quick}`` -> the lint problems (+ HTML list)
``/api/save``              POST   ``{path, text, version, force}`` -> saved, or 409 + diff
``/view/scene?path=``      GET    SEM matrix and SEM graph of a scene file
``/view/affordance``       GET    the affordance table (``path``, ``overlay``)
``/view/plan``             GET    the plan of the scene's goal and its storyboard
``/view/crosscheck``       GET    native vs Fast Downward (:mod:`secplan.studio.crosscheck`)
``/api/search``            POST   start a search (``path``, ``overlay``, ``search``) -> id
``/api/search/ID/events``  GET    its progress as server-sent events, then ``done``
``/api/search/ID/stop``    POST   stop it
``/view/search/ID``        GET    the finished search's plan
``/view/tree/ID?node=``    GET    a node of its search tree (:mod:`secplan.studio.tree`)
=========================  =====  ==========================================================

Bad input (a path outside the root, YAML that does not parse, an unknown goal) is a 400 with
the one-line message of the :class:`~secplan.errors.InputError`; it never stops the server.
"""

from __future__ import annotations

import asyncio
import json
from dataclasses import dataclass, field
from html import escape
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import HTMLResponse, JSONResponse, PlainTextResponse, Response
from starlette.routing import Mount, Route
from starlette.staticfiles import StaticFiles

from secplan.errors import InputError
from secplan.studio import files, views
from secplan.studio.lint import Linter
from secplan.studio.runs import Runs
from secplan.studio.security import COOKIE, MAX_BODY, Guard, resolve_under

STATIC = Path(__file__).parent / "static"
#: how often the search stream reads and sends progress (seconds): live enough to watch, and
#: few enough wake-ups of the server's thread that the search keeps the interpreter's lock
STREAM_EVERY = 0.2


@dataclass
class Studio:
    """What one server knows: its root, token, linter, and cached ontologies."""

    root: Path
    token: str
    first: str | None = None
    linter: Linter = field(default_factory=Linter)
    runs: Runs = field(default_factory=Runs)
    scenes: dict = field(default_factory=dict)  # run id -> (scene, goal, ontology) searched
    trees: dict = field(default_factory=dict)  # run id -> its Explorer, made on first use
    _ontologies: dict = field(default_factory=dict)

    def path(self, relative: str | None) -> Path:
        """``relative`` resolved under the root (InputError: refused, see security)."""
        return resolve_under(self.root, relative or "")

    def ontology(self, overlay: str | None):
        """The built-in ontology with the overlay file (under the root) merged on it,
        cached by the overlay's version."""
        from secplan.sec.ontology import load_ontology

        if not overlay:
            key: tuple = ("",)
            paths: list = []
        else:
            p = self.path(overlay)
            key = (overlay, files.read(p, overlay)[1])
            paths = [p]
        if key not in self._ontologies:
            if len(self._ontologies) > 8:
                self._ontologies.clear()
            self._ontologies[key] = load_ontology(paths)
        return self._ontologies[key]

    def scene(self, relative: str | None):
        """The scene file ``relative`` (under the root), loaded by the core."""
        from secplan.sec.scene import load_scene

        if not relative:
            raise InputError("path: no scene chosen")
        return load_scene(self.path(relative))


def _bad(exc: InputError, status: int = 400) -> Response:
    return JSONResponse({"error": str(exc)}, status_code=status)


async def _json_body(request: Request) -> dict[str, Any]:
    try:
        data = json.loads(await request.body() or b"{}")
    except (ValueError, UnicodeDecodeError):
        raise InputError("request body: not JSON") from None
    if not isinstance(data, dict):
        raise InputError("request body: expected a JSON object")
    return data


def _fragment(body: str, status: int = 200) -> HTMLResponse:
    return HTMLResponse(body, status_code=status)


def _error_fragment(exc: InputError) -> HTMLResponse:
    # 200 so that htmx swaps the message in where the view would have been
    return _fragment(f"<p class='error' role='alert'>{escape(str(exc))}</p>")


def build_app(studio: Studio, *, hosts: frozenset[str], max_body: int = MAX_BODY) -> Guard:
    """The Starlette app for ``studio`` wrapped in the security :class:`Guard`."""

    async def page(request: Request) -> Response:
        from secplan.studio.page import render_page

        listing = [(p, _kind(studio, p)) for p in files.listing(studio.root)]
        first = request.query_params.get("file") or studio.first
        html = render_page(studio.root, listing, first)
        response = HTMLResponse(html)
        if request.query_params.get("token"):
            response.set_cookie(COOKIE, studio.token, httponly=True, samesite="strict",
                                path="/")
        return response

    async def list_files(request: Request) -> Response:
        return JSONResponse({"files": [{"path": p, "kind": _kind(studio, p)}
                                       for p in files.listing(studio.root)]})

    async def get_file(request: Request) -> Response:
        rel = request.query_params.get("path", "")
        try:
            text, version = files.read(studio.path(rel), rel)
        except InputError as exc:
            return _bad(exc, 404 if "no such file" in str(exc) else 400)
        return JSONResponse({"path": rel, "text": text, "version": version,
                             "kind": files.kind_of(text)})

    async def lint(request: Request) -> Response:
        try:
            data = await _json_body(request)
            rel = str(data.get("path", ""))
            studio.path(rel)  # confined like every other path, though nothing is read
            text = data.get("text")
            if not isinstance(text, str):
                raise InputError("text: expected the editor's text")
        except InputError as exc:
            return _bad(exc)
        kind = str(data.get("kind") or files.kind_of(text))
        quick = bool(data.get("quick", True))
        problems = await asyncio.to_thread(studio.linter.lint, text, rel, kind, quick=quick)
        return JSONResponse({"problems": [p.to_json() for p in problems], "quick": quick,
                             "html": views.problems_list(problems)})

    async def save(request: Request) -> Response:
        try:
            data = await _json_body(request)
            rel = str(data.get("path", ""))
            target = studio.path(rel)
            text, opened = data.get("text"), data.get("version")
            if not isinstance(text, str) or not isinstance(opened, str):
                raise InputError("save: expected text and the version the editor opened")
            result = files.save(target, rel, text, opened, force=bool(data.get("force")))
        except InputError as exc:
            return _bad(exc)
        body = {"saved": result.saved, "version": result.version, "diff": result.diff,
                "backup": result.backup}
        return JSONResponse(body, status_code=200 if result.saved else 409)

    async def view_scene(request: Request) -> Response:
        try:
            scene = studio.scene(request.query_params.get("path"))
        except InputError as exc:
            return _error_fragment(exc)
        return _fragment("<h3>SEM</h3>" + views.sem_table(scene) + "<h3>graph</h3>"
                         + views.storyboard(scene, element_id="sem-graph"))

    async def view_affordance(request: Request) -> Response:
        q = request.query_params
        try:
            scene = studio.scene(q.get("path"))
            onto = studio.ontology(q.get("overlay"))
            html = await asyncio.to_thread(views.affordance_table, scene, onto)
        except InputError as exc:
            return _error_fragment(exc)
        return _fragment(html)

    async def view_plan(request: Request) -> Response:
        from secplan.sec.planner import plan

        q = request.query_params
        try:
            scene = studio.scene(q.get("path"))
            onto = studio.ontology(q.get("overlay"))
            goal = q.get("goal") or scene.goal
            if not goal:
                raise InputError("goal: the scene has no goal: field; give one in the box")
            result = await asyncio.to_thread(plan, scene, goal, onto, timeout=10.0)
        except InputError as exc:
            return _error_fragment(exc)
        return _fragment(views.plan_view(scene, result))

    async def view_crosscheck(request: Request) -> Response:
        from secplan.sec import yamlio
        from secplan.studio.crosscheck import crosscheck_html

        q = request.query_params
        try:
            rel = q.get("path") or ""
            data = yamlio.load_file(studio.path(rel))
            if not isinstance(data, dict):
                raise InputError("a scene file must be a mapping", where=rel)
            goal = q.get("goal") or data.get("goal")
            if not goal:
                raise InputError("goal: the scene has no goal: field; give one in the box")
            overlays = [str(studio.path(q["overlay"]))] if q.get("overlay") else []
            html = await asyncio.to_thread(crosscheck_html, data, Path(rel).stem, goal, overlays)
        except InputError as exc:
            return _error_fragment(exc)
        return _fragment(html)

    async def start_search(request: Request) -> Response:
        from secplan.sec.planner import SEARCHES, plan

        try:
            data = await _json_body(request)
            scene = studio.scene(data.get("path"))
            onto = studio.ontology(data.get("overlay"))
            goal = data.get("goal") or scene.goal
            if not goal:
                raise InputError("goal: the scene has no goal: field; give one in the box")
            search = str(data.get("search") or "astar")
            if search not in SEARCHES:
                raise InputError(f"search: unknown search {search!r}; choose {', '.join(SEARCHES)}")
            timeout = float(data.get("timeout") or 60.0)
        except (InputError, ValueError) as exc:
            return _bad(exc if isinstance(exc, InputError) else InputError(f"timeout: {exc}"))
        run = studio.runs.start(lambda progress: plan(scene, goal, onto, search=search,
                                                       timeout=timeout, progress=progress))
        studio.scenes[run.id] = (scene, goal, onto)
        for old in [k for k in studio.scenes if studio.runs.get(k) is None]:  # runs dropped
            studio.scenes.pop(old, None)
            studio.trees.pop(old, None)
        return JSONResponse({"id": run.id})

    async def search_events(request: Request) -> Response:
        from sse_starlette.sse import EventSourceResponse

        run = studio.runs.get(request.path_params["run"])
        if run is None:
            return PlainTextResponse("no such search\n", status_code=404)

        async def stream():
            last = None
            while True:
                snap = run.snapshot()
                if snap != last:
                    yield {"event": "progress", "data": json.dumps(snap)}
                    last = snap
                if run.done:
                    yield {"event": "done", "data": json.dumps(snap)}
                    return
                if await request.is_disconnected():
                    run.stop()  # nobody watches it any more
                    return
                await asyncio.sleep(STREAM_EVERY)

        return EventSourceResponse(stream(), ping=5)

    async def stop_search(request: Request) -> Response:
        run = studio.runs.get(request.path_params["run"])
        if run is None:
            return PlainTextResponse("no such search\n", status_code=404)
        run.stop()
        return JSONResponse({"stopping": True})

    async def view_search(request: Request) -> Response:
        run = studio.runs.get(request.path_params["run"])
        if run is None or not run.done:
            return _fragment("<p class='error'>no finished search of that id</p>", 404)
        if run.stopped:
            return _fragment(f"<p id='plan-status'>stopped after {run.expanded} expanded</p>")
        if run.error:
            return _fragment(f"<p class='error' role='alert'>{escape(run.error)}</p>")
        scene = studio.scenes[run.id][0]
        explore = (f"<p><button type='button' id='tree-open' onclick='studioTree(\"{run.id}\", \"\")'>"
                   "explore the search tree</button></p><div id='tree-view'></div>")
        return _fragment(views.plan_view(scene, run.result) + explore)

    async def view_tree(request: Request) -> Response:
        from secplan.studio.tree import Explorer

        run = studio.runs.get(request.path_params["run"])
        if run is None or not run.done or run.result is None:
            return _fragment("<p class='error'>no finished search of that id</p>", 404)
        try:
            if run.id not in studio.trees:
                scene, goal, onto = studio.scenes[run.id]
                labels = [s.label() for s in run.result.plan]
                studio.trees[run.id] = await asyncio.to_thread(Explorer, scene, goal, onto, labels)
            tree = studio.trees[run.id]
            html = await asyncio.to_thread(tree.html, run.id, request.query_params.get("node", ""))
        except InputError as exc:
            return _error_fragment(exc)
        return _fragment(html)

    routes = [
        Route("/", page),
        Route("/api/files", list_files),
        Route("/api/file", get_file),
        Route("/api/lint", lint, methods=["POST"]),
        Route("/api/save", save, methods=["POST"]),
        Route("/view/scene", view_scene),
        Route("/view/affordance", view_affordance),
        Route("/view/plan", view_plan),
        Route("/view/crosscheck", view_crosscheck),
        Route("/api/search", start_search, methods=["POST"]),
        Route("/api/search/{run}/events", search_events),
        Route("/api/search/{run}/stop", stop_search, methods=["POST"]),
        Route("/view/search/{run}", view_search),
        Route("/view/tree/{run}", view_tree),
        Mount("/static", StaticFiles(directory=STATIC, follow_symlink=False), name="static"),
    ]
    app = Starlette(routes=routes)
    return Guard(app, token=studio.token, hosts=hosts, max_body=max_body)


def _kind(studio: Studio, rel: str) -> str:
    try:
        return files.kind_of(files.read(studio.path(rel), rel)[0])
    except InputError:
        return "unreadable"
