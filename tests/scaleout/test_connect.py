"""A scheduler address nobody listens on is refused by a plain socket probe, before Dask is
imported: exit 2, one line, in well under the connect timeout (docs/reliability.md)."""

from __future__ import annotations

import socket
import subprocess
import sys
import textwrap

import pytest

from secplan.errors import InputError
from secplan.scaleout import check_scheduler


def _free_port() -> int:
    """A local port that nothing listens on (bound, then closed again)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.parametrize("argv", [
    ["epf", "{d}/frames", "-o", "{d}/out", "--scheduler", "{addr}"],
    ["crosscheck", "--suite", "{d}/none", "--scheduler", "{addr}"],
])
def test_a_refused_address_is_one_line_and_dask_is_never_imported(tmp_path, argv):
    (tmp_path / "frames").mkdir()
    (tmp_path / "frames" / "a.csv").write_text("1,2,3\n4,5,6\n7,8,9\n")
    addr = f"tcp://127.0.0.1:{_free_port()}"
    args = [a.format(d=tmp_path, addr=addr) for a in argv]
    code = textwrap.dedent(f"""
        import sys
        from secplan.cli.main import main
        rc = main({args!r})
        print(rc, 'dask' in sys.modules, 'distributed' in sys.modules)
    """)
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60, env={"SECPLAN_CONNECT_TIMEOUT": "30", "PATH": "/usr/bin:/bin"})
    assert proc.stdout.split() == ["2", "False", "False"], proc.stderr
    err = proc.stderr.strip().splitlines()
    assert err == [f"secplan: error: --scheduler: cannot reach {addr} within 30 s (connection "
                   "refused; set SECPLAN_CONNECT_TIMEOUT to wait longer)"]
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("addr,message", [
    ("tcp://127.0.0.1:x", "has no valid port"),
    ("tcp://:8786", "names no host"),
    ("tcp://127.0.0.1:99999", "has no valid port"),
])
def test_a_malformed_address_is_refused(addr, message):
    with pytest.raises(InputError, match=message):
        check_scheduler(addr, None)


def test_a_listening_address_passes_the_probe():
    with socket.socket() as server:
        server.bind(("127.0.0.1", 0))
        server.listen(1)
        check_scheduler(f"tcp://127.0.0.1:{server.getsockname()[1]}", None)
