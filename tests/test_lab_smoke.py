"""``make lab`` smoke test: JupyterLab starts headless on loopback, lists the
notebooks and the kernel they name (python3, which every Jupyter has), and that
kernel is this environment's and imports kinsym from this repo.

Runs ``.venv/bin/jupyter lab`` (what ``make lab`` runs) with a random token on
a free 127.0.0.1 port, with runtime/config/workspace dirs in tmp_path. Every
wait is bounded; the kernel and the server are stopped in ``finally``.
"""

from __future__ import annotations

import json
import os
import secrets
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
import uuid
from pathlib import Path

import pytest

pytestmark = pytest.mark.lab

REPO = Path(__file__).resolve().parents[1]
VENV = REPO / ".venv"
JUPYTER = VENV / "bin" / "jupyter"
NOTEBOOKS = REPO / "notebooks"
START_TIMEOUT = 60.0  # s for the server to answer
EXEC_TIMEOUT = 60.0  # s for the kernel to start and run the import
CODE = "import sys, kinsym\nprint(kinsym.__file__)\nprint(sys.prefix)"

_OPENER = urllib.request.build_opener(urllib.request.ProxyHandler({}))  # no proxy


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class _Api:
    def __init__(self, port: int, token: str):
        self.base = f"http://127.0.0.1:{port}"
        self.port, self.token = port, token

    def call(self, method: str, path: str, body: dict | None = None,
             timeout: float = 10.0):
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(self.base + path, data=data, method=method,
                                     headers={"Authorization": f"token {self.token}",
                                              "Content-Type": "application/json"})
        with _OPENER.open(req, timeout=timeout) as resp:
            raw = resp.read()
            ctype = resp.headers.get("Content-Type", "")
            payload = json.loads(raw) if raw and "json" in ctype else raw
            return resp.status, payload


def _wait_ready(api: _Api, proc: subprocess.Popen, log: Path) -> None:
    deadline = time.monotonic() + START_TIMEOUT
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            pytest.fail(f"jupyter exited early ({proc.returncode}):\n"
                        f"{log.read_text()[-2000:]}")
        try:
            if api.call("GET", "/api/status", timeout=2.0)[0] == 200:
                return
        except (urllib.error.URLError, ConnectionError, TimeoutError, OSError):
            pass
        time.sleep(0.25)
    pytest.fail(f"jupyter did not answer within {START_TIMEOUT:.0f} s:\n"
                f"{log.read_text()[-2000:]}")


def _stop_server(api: _Api, proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        try:
            api.call("POST", "/api/shutdown", timeout=5.0)
        except (urllib.error.URLError, ConnectionError, TimeoutError, OSError):
            pass
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            proc.terminate()
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(timeout=10)


def _execute_ws(api: _Api, kernel_id: str, code: str) -> str:
    """Run ``code`` over the kernel's websocket (Jupyter messaging v5 JSON)."""
    import websocket

    session = uuid.uuid4().hex
    ws = websocket.create_connection(
        f"ws://127.0.0.1:{api.port}/api/kernels/{kernel_id}/channels"
        f"?session_id={session}",
        header=[f"Authorization: token {api.token}"], timeout=10,
        http_no_proxy=["127.0.0.1"])
    try:
        msg_id = uuid.uuid4().hex
        ws.send(json.dumps({
            "header": {"msg_id": msg_id, "username": "test", "session": session,
                       "msg_type": "execute_request", "version": "5.3",
                       "date": ""},
            "parent_header": {}, "metadata": {}, "channel": "shell", "buffers": [],
            "content": {"code": code, "silent": False, "store_history": False,
                        "user_expressions": {}, "allow_stdin": False,
                        "stop_on_error": True}}))
        out, reply, idle = [], None, False
        deadline = time.monotonic() + EXEC_TIMEOUT
        while time.monotonic() < deadline and not (reply and idle):
            try:
                msg = json.loads(ws.recv())
            except websocket.WebSocketTimeoutException:
                continue
            if msg.get("parent_header", {}).get("msg_id") != msg_id:
                continue
            kind, content = msg["msg_type"], msg["content"]
            if kind == "stream" and content.get("name") == "stdout":
                out.append(content["text"])
            elif kind == "error":
                pytest.fail(f"kernel error: {content.get('ename')}: "
                            f"{content.get('evalue')}")
            elif kind == "execute_reply":
                reply = content
            elif kind == "status" and content.get("execution_state") == "idle":
                idle = True
        assert reply is not None, f"no execute_reply within {EXEC_TIMEOUT:.0f} s"
        assert reply["status"] == "ok", reply
        return "".join(out)
    finally:
        ws.close()


def _execute_km(kernel_name: str, code: str) -> str:
    """Fallback without a websocket client: the same kernelspec, locally."""
    from jupyter_client.manager import start_new_kernel

    km, kc = start_new_kernel(kernel_name=kernel_name, startup_timeout=EXEC_TIMEOUT)
    out: list[str] = []
    try:
        reply = kc.execute_interactive(
            code, timeout=EXEC_TIMEOUT,
            output_hook=lambda m: out.append(m["content"]["text"])
            if m["msg_type"] == "stream" else None)
        assert reply["content"]["status"] == "ok", reply["content"]
    finally:
        kc.stop_channels()
        km.shutdown_kernel(now=True)
    return "".join(out)


def _check_argv(spec: dict) -> None:
    argv0 = spec["spec"]["argv"][0]
    # jupyter_client maps a bare "python" to the server's own interpreter
    if argv0 in ("python", f"python{sys.version_info[0]}"):
        return
    assert os.path.abspath(argv0) == os.path.abspath(VENV / "bin" / "python") or \
        Path(argv0).parent == VENV / "bin", argv0


def test_lab_serves_notebooks_and_kinsym_kernel(tmp_path):
    if not JUPYTER.exists():
        pytest.skip(f"{JUPYTER} not found (run make setup)")
    token, port = secrets.token_hex(16), _free_port()
    env = {**os.environ,
           "JUPYTER_RUNTIME_DIR": str(tmp_path / "runtime"),
           "JUPYTER_CONFIG_DIR": str(tmp_path / "config"),
           "JUPYTERLAB_WORKSPACES_DIR": str(tmp_path / "workspaces"),
           "JUPYTERLAB_SETTINGS_DIR": str(tmp_path / "settings")}
    log = tmp_path / "jupyter.log"
    env["JUPYTER_PREFER_ENV_PATH"] = "1"  # as make lab runs it
    cmd = [str(JUPYTER), "lab", "--no-browser", "--ServerApp.ip=127.0.0.1",
           f"--ServerApp.port={port}", "--ServerApp.port_retries=0",
           f"--ServerApp.token={token}", f"--ServerApp.root_dir={NOTEBOOKS}"]
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        cmd.append("--allow-root")  # containers run as root; jupyter refuses it
    api = _Api(port, token)
    with log.open("w") as fh:
        proc = subprocess.Popen(cmd, stdout=fh, stderr=subprocess.STDOUT, env=env,
                                cwd=REPO, stdin=subprocess.DEVNULL)
    kernel_id = None
    try:
        _wait_ready(api, proc, log)
        status, lab = api.call("GET", "/lab")
        assert status == 200 and b"JupyterLab" in lab  # the lab app, not bare server
        status, listing = api.call("GET", "/api/contents")
        served = {c["name"] for c in listing["content"] if c["type"] == "notebook"}
        on_disk = {p.name for p in NOTEBOOKS.glob("*.ipynb")}
        assert served and served == on_disk
        _status, specs = api.call("GET", "/api/kernelspecs")
        named = {json.loads((NOTEBOOKS / n).read_text())["metadata"]["kernelspec"]
                 ["name"] for n in on_disk}
        assert named == {"python3"}
        name = "python3"
        assert name in specs["kernelspecs"], sorted(specs["kernelspecs"])
        _check_argv(specs["kernelspecs"][name])
        try:
            import websocket  # noqa: F401
        except ImportError:
            text = _execute_km(name, CODE)
        else:
            status, kernel = api.call("POST", "/api/kernels", {"name": name})
            assert status == 201 and kernel["name"] == name
            kernel_id = kernel["id"]
            text = _execute_ws(api, kernel_id, CODE)
        file_line, prefix_line = text.strip().splitlines()[-2:]
        assert Path(file_line).resolve() == (REPO / "kinsym" / "__init__.py").resolve()
        assert Path(prefix_line).resolve() == VENV.resolve()
    finally:
        if kernel_id is not None:
            try:
                api.call("DELETE", f"/api/kernels/{kernel_id}", timeout=15.0)
            except (urllib.error.URLError, ConnectionError, TimeoutError, OSError):
                pass  # the server's shutdown stops its kernels as well
        _stop_server(api, proc)
    assert proc.returncode is not None
