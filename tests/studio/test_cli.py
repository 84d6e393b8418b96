"""``secplan studio``: prints its URL and serves it; bad arguments are one line, exit 2."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import httpx
import pytest

ROOT = Path(__file__).resolve().parents[2]
SECPLAN = [sys.executable, "-m", "secplan"]


def test_the_command_prints_a_token_url_that_serves_the_page():
    proc = subprocess.Popen(SECPLAN + ["studio", "examples", "--port", "0", "--no-browser"],
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        first = proc.stdout.readline()
        assert first.startswith("secplan studio: serving ") and first.strip().endswith("examples")
        url = proc.stdout.readline().split("open ", 1)[1].strip()
        assert url.startswith("http://127.0.0.1:") and "?token=" in url
        r = httpx.get(url, timeout=20)
        assert r.status_code == 200 and "board_onto_plate.yaml" in r.text
        assert httpx.get(url.split("?")[0], timeout=20).status_code == 403
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()


@pytest.mark.parametrize("args, message", [
    (["studio", "no/such/folder", "--no-browser"], "no/such/folder: no such file or folder"),
    (["studio", "examples", "--host", "0.0.0.0", "--no-browser"], "--allow-remote"),
    (["studio", "examples", "--port", "70000", "--no-browser"], "--port: must be 0-65535"),
])
def test_bad_arguments_are_one_line_and_exit_2(args, message):
    r = subprocess.run(SECPLAN + args, cwd=ROOT, capture_output=True, text=True, timeout=60,
                       env={**os.environ, "BROWSER": "true"})
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("secplan: error: ") and message in lines[0]
    assert "Traceback" not in r.stderr


def test_the_studio_is_listed_in_the_help():
    r = subprocess.run(SECPLAN + ["--help"], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert "studio" in r.stdout
