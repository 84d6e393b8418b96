"""Each security rule of docs/studio.md refused over real HTTP (and the allowed case passes)."""

from __future__ import annotations

from pathlib import Path

import httpx
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from secplan.errors import InputError
from secplan.studio.security import MAX_BODY, allowed_hosts, is_loopback, resolve_under


def test_the_token_url_opens_the_page_and_sets_a_strict_cookie(server):
    r = httpx.get(server.url)
    assert r.status_code == 200 and "secplan studio" in r.text
    cookie = r.headers["set-cookie"].lower()
    assert "httponly" in cookie and "samesite=strict" in cookie
    # the cookie alone then carries the token, as it does for the page's own requests
    again = httpx.get(server.base + "/api/files", cookies=r.cookies)
    assert again.status_code == 200


@pytest.mark.parametrize("how", ["none", "wrong", "wrong-cookie"])
def test_a_request_without_the_token_is_refused(server, how):
    kwargs = {"none": {}, "wrong": {"params": {"token": "x" * 43}},
              "wrong-cookie": {"cookies": {"secplan_studio_token": "nope"}}}[how]
    for path in ("/", "/api/files", "/static/studio.js", "/api/file?path=cut_cucumber.yaml"):
        r = httpx.get(server.base + path, **kwargs)
        assert r.status_code == 403, path
        assert "token" in r.text


def test_a_foreign_host_header_is_refused(server):
    # DNS rebinding: a page of evil.example whose name now points at 127.0.0.1
    r = httpx.get(server.url, headers={"Host": "evil.example"})
    assert r.status_code == 403 and "Host header" in r.text
    r = httpx.get(server.url, headers={"Host": f"evil.example:{server.base.rsplit(':', 1)[1]}"})
    assert r.status_code == 403
    assert httpx.get(server.url.replace("127.0.0.1", "localhost")).status_code == 200


@pytest.mark.parametrize("path", ["../secret.yaml", "/etc/passwd", "a/../../secret.yaml",
                                  "escape.yaml", "..", "%2e%2e/secret.yaml"])
def test_files_outside_the_root_are_neither_read_nor_written(client, studio_root, path):
    from urllib.parse import unquote

    r = client.get("/api/file", params={"path": unquote(path)})
    assert r.status_code in (400, 404) and "[secret]" not in r.text  # not the file's text
    before = (studio_root.parent / "secret.yaml").read_text()
    r = client.post("/api/save", json={"path": unquote(path), "text": "objects: [x]\n",
                                       "version": "0" * 64, "force": True})
    assert r.status_code == 400
    assert (studio_root.parent / "secret.yaml").read_text() == before


def test_the_symlink_that_leaves_the_root_is_not_listed(client):
    listed = [f["path"] for f in client.get("/api/files").json()["files"]]
    assert "escape.yaml" not in listed and "cut_cucumber.yaml" in listed


def test_static_files_do_not_follow_paths_out(server, client):
    r = client.get("/static/../app.py")
    assert r.status_code == 404 or "build_app" not in r.text


def test_an_oversized_body_is_refused(client):
    big = "x" * (MAX_BODY + 1)
    r = client.post("/api/lint", content=big, headers={"Content-Type": "application/json"})
    assert r.status_code == 413
    # a body without Content-Length is counted while it arrives and cut at the limit
    def chunks():
        for _ in range(MAX_BODY // 65536 + 2):
            yield b" " * 65536
    r = client.post("/api/lint", content=chunks(), headers={"Content-Type": "application/json"})
    assert r.status_code == 413


def test_cross_origin_writes_are_refused(client):
    body = {"path": "cut_cucumber.yaml", "text": "objects: [a]\n"}
    r = client.post("/api/lint", json=body, headers={"Origin": "http://evil.example"})
    assert r.status_code == 403 and "cross-origin" in r.text
    r = client.post("/api/lint", json=body, headers={"Sec-Fetch-Site": "cross-site"})
    assert r.status_code == 403
    own = client.base_url.scheme + "://" + client.base_url.netloc.decode()
    assert client.post("/api/lint", json=body, headers={"Origin": own}).status_code == 200


def test_bad_yaml_and_bad_requests_never_crash_the_server(client):
    for text in ("objects: [a\n", "\0\0", "- - - :\n  ::", "actions: 3\n", "a: &x [*x]\n"):
        r = client.post("/api/lint", json={"path": "new.yaml", "text": text})
        assert r.status_code == 200, text
    assert client.post("/api/lint", content=b"{not json").status_code == 400
    assert client.post("/api/save", json={"path": "x.yaml"}).status_code == 400
    assert client.get("/view/plan", params={"path": "nope.yaml"}).status_code == 200
    assert client.get("/api/files").status_code == 200  # still serving


def test_a_host_beyond_loopback_needs_the_explicit_flag(tmp_path):
    from secplan.studio.server import prepare

    with pytest.raises(InputError, match="--allow-remote"):
        prepare(str(tmp_path), host="0.0.0.0", port=0)


def test_loopback_names():
    assert is_loopback("127.0.0.1") and is_loopback("::1") and is_loopback("localhost")
    assert not is_loopback("0.0.0.0") and not is_loopback("192.168.1.2")
    assert "localhost:8765" in allowed_hosts("127.0.0.1", 8765)
    assert allowed_hosts("10.0.0.5", 80) == frozenset({"10.0.0.5:80"})


@settings(max_examples=200, deadline=None)
@given(st.lists(st.sampled_from(["a", "b", "..", ".", "", "c.yaml", "/", "\\"]), max_size=6))
def test_resolve_under_never_leaves_the_root(tmp_path_factory, parts):
    root = tmp_path_factory.getbasetemp() / "confine"
    root.mkdir(exist_ok=True)
    rel = "/".join(parts)
    try:
        p = resolve_under(root, rel)
    except InputError:
        return
    assert p == root.resolve() or root.resolve() in p.parents
    assert ".." not in Path(rel.replace("\\", "/")).parts
