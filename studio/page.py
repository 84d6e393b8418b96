"""The studio's one page: file list, editor pane, scene pane, search pane.

Plain HTML; the panes fill themselves through htmx (``hx-get`` on the ``/view/...``
fragments) and ``static/studio.js`` (CodeMirror, live lint, save, the search stream).
"""

from __future__ import annotations

from html import escape
from pathlib import Path


def _options(paths: list[str], chosen: str | None, *, none: str | None = None) -> str:
    out = [f"<option value=''>{escape(none)}</option>"] if none is not None else []
    for p in paths:
        sel = " selected" if p == chosen else ""
        out.append(f"<option value='{escape(p, quote=True)}'{sel}>{escape(p)}</option>")
    return "".join(out)


def render_page(root: Path, listing: list[tuple[str, str]], first: str | None) -> str:
    """The page for ``listing`` (``(path, kind)`` under ``root``), opening ``first``."""
    scenes = [p for p, k in listing if k == "scene"]
    overlays = [p for p, k in listing if k == "ontology"]
    if first not in {p for p, _k in listing}:
        first = scenes[0] if scenes else (listing[0][0] if listing else None)
    scene = first if first in scenes else (scenes[0] if scenes else None)
    overlay = first if first in overlays else None
    items = "".join(
        f"<li><a href='#' data-path='{escape(p, quote=True)}' data-kind='{k}' "
        f"onclick='studioOpen(this.dataset.path); return false'>{escape(p)}</a>"
        f" <small>{k}</small></li>" for p, k in listing)
    return f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<title>secplan studio - {escape(root.name or str(root))}</title>
<link rel="icon" href="data:,">
<link rel="stylesheet" href="/static/codemirror/codemirror.css">
<link rel="stylesheet" href="/static/codemirror/lint.css">
<link rel="stylesheet" href="/static/studio.css">
<script src="/static/htmx/htmx.min.js"></script>
<script src="/static/codemirror/codemirror.js"></script>
<script src="/static/codemirror/yaml.js"></script>
<script src="/static/codemirror/lint.js"></script>
<script src="/static/studio.js"></script>
</head>
<body data-first="{escape(first or '', quote=True)}">
<header><b>secplan studio</b> <span class="root">{escape(str(root))}</span></header>
<main>
<nav id="files"><h2>files</h2><ul>{items or '<li>no YAML files under the root</li>'}</ul></nav>
<section id="editor-pane"><h2 id="editor-title">editor</h2>
  <div id="editor"></div>
  <p><button type="button" id="save" onclick="studioSave(false)">save</button>
     <span id="save-status" role="status"></span></p>
  <div id="conflict" hidden><p>The file changed on disk since it was opened. Differences
    from the disk to the editor:</p><pre id="diff"></pre>
    <button type="button" id="overwrite" onclick="studioSave(true)">overwrite anyway</button></div>
  <h3>problems</h3><div id="problems-box"><p id="problems">not linted yet</p></div>
</section>
<section id="scene-pane"><h2>scene</h2>
  <form id="scene-form" onsubmit="return false">
    <label>scene <select name="path" id="scene-select" onchange="studioRefresh()">
      {_options(scenes, scene)}</select></label>
    <label>ontology overlay <select name="overlay" id="overlay-select" onchange="studioRefresh()">
      {_options(overlays, overlay, none='(built-in)')}</select></label>
    <label>goal <input name="goal" id="goal" placeholder="the scene's goal"></label>
    <button type="button" id="plan-button" onclick="studioPlan()">plan</button>
  </form>
  <div id="plan-view" class="view"></div>
  <div id="scene-view" class="view"></div>
  <h3>affordance</h3><div id="affordance-view" class="view"></div>
  <h3>search</h3>
  <p><label>search <select id="search-kind">
      <option>astar</option><option>greedy</option><option>wastar</option>
      <option>bfs</option><option>anytime</option></select></label>
    <button type="button" id="search-start" onclick="studioSearch()">run search</button>
    <button type="button" id="search-stop" onclick="studioStop()" disabled>stop</button></p>
  <p id="search-progress" role="status"></p>
  <div id="search-result" class="view"></div>
  <h3>cross-check</h3>
  <p><button type="button" id="xcheck-start" onclick="studioCrosscheck()">cross-check with
    Fast Downward</button> <small>(needs secplan[pddl]; seconds)</small></p>
  <div id="xcheck-view" class="view"></div>
</section>
</main></body></html>"""
