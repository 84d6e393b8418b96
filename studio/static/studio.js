// secplan studio: the editor (CodeMirror 5 + live lint), save, the scene views and the
// search stream. Plain script, no build step; the views are server-rendered fragments that
// htmx swaps in.
"use strict";

var studio = {path: null, version: null, kind: null, editor: null, run: null, source: null,
              fullTimer: null};

function studioPost(url, body) {
  return fetch(url, {method: "POST", headers: {"Content-Type": "application/json"},
                     body: JSON.stringify(body), credentials: "same-origin"});
}

function studioAnnotations(problems) {
  var cm = studio.editor, out = [];
  problems.forEach(function (p) {
    var line = Math.max(0, (p.line || 1) - 1);
    var ch = Math.max(0, (p.column || 1) - 1);
    var len = cm.getLine(line) ? cm.getLine(line).length : ch + 1;
    out.push({from: CodeMirror.Pos(line, ch), to: CodeMirror.Pos(line, Math.max(len, ch + 1)),
              message: p.message, severity: "error"});
  });
  return out;
}

function studioShowProblems(data) {
  document.getElementById("problems-box").innerHTML = data.html;
}

// quick pass on every change (entry by entry, cached); a full pass when typing pauses
function studioLint(text, update) {
  var path = studio.path, kind = studio.kind;
  if (!path) { update([]); return; }
  studioPost("/api/lint", {path: path, text: text, kind: kind, quick: true})
    .then(function (r) { return r.json(); })
    .then(function (data) {
      if (data.error) { studioShowProblems({html: "<p class='error'>" + data.error + "</p>"}); return; }
      update(studioAnnotations(data.problems));
      studioShowProblems(data);
      clearTimeout(studio.fullTimer);
      if (kind !== "ontology") return;
      studio.fullTimer = setTimeout(function () {
        if (studio.editor.getValue() !== text) return;
        studioPost("/api/lint", {path: path, text: text, kind: kind, quick: false})
          .then(function (r) { return r.json(); })
          .then(function (full) {
            if (studio.editor.getValue() !== text || full.error) return;
            update(studioAnnotations(full.problems));
            studioShowProblems(full);
          });
      }, 1200);
    });
}
studioLint.async = true;

function studioOpen(path) {
  return fetch("/api/file?path=" + encodeURIComponent(path), {credentials: "same-origin"})
    .then(function (r) { return r.json(); })
    .then(function (data) {
      if (data.error) { document.getElementById("save-status").textContent = data.error; return; }
      studio.path = data.path; studio.version = data.version; studio.kind = data.kind;
      document.getElementById("editor-title").textContent = data.path + " (" + data.kind + ")";
      document.getElementById("conflict").hidden = true;
      document.getElementById("save-status").textContent = "";
      studio.editor.setValue(data.text);
      studio.editor.clearHistory();
      // when the page first held a file, in ms since navigation start (benchmarks/studio.py)
      if (window.studioReadyAt === undefined) window.studioReadyAt = performance.now();
      if (data.kind === "scene") document.getElementById("scene-select").value = data.path;
      if (data.kind === "ontology") document.getElementById("overlay-select").value = data.path;
      studioRefresh();
    });
}

function studioSave(force) {
  var text = studio.editor.getValue();
  return studioPost("/api/save", {path: studio.path, text: text, version: studio.version,
                                  force: !!force})
    .then(function (r) { return r.json().then(function (d) { return [r.status, d]; }); })
    .then(function (res) {
      var status = res[0], d = res[1], box = document.getElementById("save-status");
      if (status === 200 && d.saved) {
        studio.version = d.version;
        document.getElementById("conflict").hidden = true;
        box.textContent = "saved" + (d.backup ? " (previous text kept as " + d.backup + ")" : "");
        studioRefresh();
      } else if (status === 409) {
        document.getElementById("diff").textContent = d.diff;
        document.getElementById("conflict").hidden = false;
        box.textContent = "not saved: the file changed on disk since it was opened";
      } else {
        box.textContent = "not saved: " + (d.error || status);
      }
    });
}

function studioQuery() {
  var q = "path=" + encodeURIComponent(document.getElementById("scene-select").value) +
          "&overlay=" + encodeURIComponent(document.getElementById("overlay-select").value);
  var goal = document.getElementById("goal").value;
  if (goal) q += "&goal=" + encodeURIComponent(goal);
  return q;
}

// each view is its own htmx source, so that its requests do not queue behind the others'
function studioLoad(url, target) {
  return htmx.ajax("GET", url, {source: target, target: target, swap: "innerHTML"});
}

function studioRefresh() {
  if (!document.getElementById("scene-select").value) return;
  var q = studioQuery();
  studioLoad("/view/scene?" + q, "#scene-view");
  studioLoad("/view/affordance?" + q, "#affordance-view");
  studioPlan();
}

function studioPlan() {
  if (!document.getElementById("scene-select").value) return;
  return studioLoad("/view/plan?" + studioQuery(), "#plan-view");
}

// the storyboard: one panel shown at a time when playing, each step highlighted in turn
function studioShow(board, k) {
  var panels = board.querySelectorAll("svg.panel");
  k = Math.max(0, Math.min(panels.length - 1, k));
  panels.forEach(function (p, i) { p.classList.toggle("current", i === k); });
  board.dataset.current = k;
  var list = board.parentNode.querySelectorAll("ol.plan li");
  list.forEach(function (li) { li.classList.toggle("current", Number(li.dataset.step) === k); });
  return k;
}

function studioStep(button, by) {
  var board = button.closest(".view").querySelector(".storyboard");
  studioShow(board, Number(board.dataset.current || 0) + by);
}

function studioPlay(button) {
  var board = button.closest(".view").querySelector(".storyboard");
  var n = board.querySelectorAll("svg.panel").length, k = 0;
  board.classList.add("playing");
  studioShow(board, 0);
  var timer = setInterval(function () {
    k += 1;
    if (k >= n) { clearInterval(timer); board.classList.remove("playing"); return; }
    studioShow(board, k);
  }, 900);
}

function studioSearch() {
  var body = {path: document.getElementById("scene-select").value,
              overlay: document.getElementById("overlay-select").value,
              goal: document.getElementById("goal").value,
              search: document.getElementById("search-kind").value};
  var line = document.getElementById("search-progress");
  document.getElementById("search-result").innerHTML = "";
  studioPost("/api/search", body).then(function (r) { return r.json(); }).then(function (d) {
    if (d.error) { line.textContent = d.error; return; }
    studio.run = d.id;
    document.getElementById("search-stop").disabled = false;
    var source = new EventSource("/api/search/" + d.id + "/events");
    studio.source = source;
    var show = function (ev) {
      var s = JSON.parse(ev.data);
      line.textContent = "expanded " + s.expanded + ", generated " + s.generated + ", " +
        (s.f === null ? "" : "f " + s.f + ", best h " + s.best_h + ", ") +
        s.seconds + " s, " + s.rate + " expanded/s" + (s.done ? " - done" : "") +
        (s.stopped ? " (stopped)" : "") + (s.error ? " - " + s.error : "");
      line.dataset.expanded = s.expanded;
    };
    source.addEventListener("progress", show);
    source.addEventListener("done", function (ev) {
      show(ev);
      source.close();
      document.getElementById("search-stop").disabled = true;
      studioLoad("/view/search/" + d.id, "#search-result");
    });
  });
}

function studioTree(run, node) {
  return studioLoad("/view/tree/" + run + "?node=" + encodeURIComponent(node), "#tree-view");
}

function studioCrosscheck() {
  document.getElementById("xcheck-view").innerHTML = "<p>running the native planner and Fast Downward...</p>";
  return studioLoad("/view/crosscheck?" + studioQuery(), "#xcheck-view");
}

function studioStop() {
  if (studio.run) studioPost("/api/search/" + studio.run + "/stop", {});
}

document.addEventListener("DOMContentLoaded", function () {
  studio.editor = CodeMirror(document.getElementById("editor"), {
    mode: "yaml", lineNumbers: true, gutters: ["CodeMirror-lint-markers"],
    lint: {getAnnotations: studioLint, async: true, delay: 80}, indentWithTabs: false,
    extraKeys: {"Ctrl-S": function () { studioSave(false); }, Tab: function (cm) {
      cm.replaceSelection("  "); }}
  });
  window.studioEditor = studio.editor;  // for tests and the console
  var first = document.body.dataset.first;
  if (first) studioOpen(first); else studioRefresh();
});
