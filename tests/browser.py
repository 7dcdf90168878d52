"""A minimal headless-Chromium driver for the browser tests (DevTools protocol over websockets).

One ``Browser`` (a Chromium process) serves several ``Page`` s (targets). Chromium is started
as a user would have it, except for what a headless run as root needs: no
``--allow-file-access-from-files`` or other flag that changes what a page may load.
Every request a page makes is recorded (``Page.requests``) so a test can check that none
leaves the machine.
"""

from __future__ import annotations

import base64
import contextlib
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from urllib.parse import urlparse

FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run", "--hide-scrollbars",
    "--mute-audio", "--remote-debugging-port=0", "--window-size=1280,1400",
]
LOCAL_SCHEMES = ("file", "data", "blob", "about", "chrome", "devtools", "chrome-extension")
LOCAL_HOSTS = ("127.0.0.1", "localhost", "[::1]", "::1")
OFFLINE = "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1, EXCLUDE localhost"
"""The flag that keeps a browser offline: no host name but this machine's resolves."""
DEEP_JS = """((selector) => { const out = [];
  const walk = (root) => { out.push(...root.querySelectorAll(selector));
    root.querySelectorAll('*').forEach(e => { if (e.shadowRoot) walk(e.shadowRoot); }); };
  walk(document); return out; })"""
"""A JavaScript function: the elements matching a selector in the page and in every shadow root
in it (marimo draws its cells' outputs in shadow roots), in document order."""
FOCUS_SLIDER_JS = f"""(() => {{ const s = {DEEP_JS}('[role=slider]')[0];
  if (s) {{ s.scrollIntoView(); s.focus(); }} return !!s; }})()"""
"""Focuses the page's first slider (its arrow keys then move it); true if there is one."""


def chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


@contextlib.contextmanager
def marimo_run(notebook: Path, timeout: float = 60):
    """``marimo run`` of ``notebook`` (headless, no token) on a free port of this machine, from
    its repository's folder: yields the app's URL once the port accepts connections (or after
    ``timeout`` s) and stops the server on exit."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    server = subprocess.Popen(
        [sys.executable, "-m", "marimo", "run", str(notebook), "--headless", "--host",
         "127.0.0.1", "--port", str(port), "--no-token"],
        cwd=Path(notebook).resolve().parents[1], stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL, env={**os.environ, "MARIMO_SERVER_SKIP_UPDATE_CHECK": "1"})
    try:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1).close()
                break
            except OSError:
                time.sleep(0.3)
        yield f"http://127.0.0.1:{port}/"
    finally:
        server.terminate()
        try:
            server.wait(15)
        except subprocess.TimeoutExpired:
            server.kill()


def is_local(url: str) -> bool:
    u = urlparse(url)
    return u.scheme in LOCAL_SCHEMES or (u.hostname or "") in LOCAL_HOSTS


class Browser:
    """One headless Chromium; ``open(url)`` gives a new page (tab)."""

    def __init__(self, executable: str, extra_flags=()):
        from websockets.sync.client import connect

        self.profile = tempfile.mkdtemp(prefix="jerklib-chromium-")
        self.proc = subprocess.Popen([executable, *FLAGS, *extra_flags,
                                      f"--user-data-dir={self.profile}", "about:blank"],
                                     stderr=subprocess.PIPE, text=True)
        ws_url, t0 = None, time.monotonic()
        for line in self.proc.stderr:
            m = re.search(r"DevTools listening on (ws://\S+)", line)
            if m:
                ws_url = m.group(1)
                break
            if time.monotonic() - t0 > 30:
                break
        if not ws_url:
            self.close()
            raise RuntimeError("chromium did not start its DevTools endpoint")
        self.ws = connect(ws_url, max_size=2**28, open_timeout=20, ping_interval=None).__enter__()
        self.next_id = 0
        self.events: dict[str | None, list[dict]] = {}

    def call(self, method: str, params: dict | None = None, session: str | None = None,
             timeout: float = 60) -> dict:
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        self.ws.send(json.dumps(msg))
        deadline = time.monotonic() + timeout
        while True:
            reply = json.loads(self.ws.recv(timeout=max(0.1, deadline - time.monotonic())))
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply["result"]
            self.events.setdefault(reply.get("sessionId"), []).append(reply)

    def open(self, url: str, width: int = 1280, height: int = 1400) -> Page:
        target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = self.call("Target.attachToTarget",
                            {"targetId": target, "flatten": True})["sessionId"]
        page = Page(self, target, session)
        for method in ("Runtime.enable", "Log.enable", "Page.enable", "Network.enable"):
            self.call(method, session=session)
        page.resize(width, height)
        self.call("Page.navigate", {"url": url}, session=session)
        return page

    def close(self) -> None:
        with contextlib.suppress(Exception):  # the browser may close the socket first
            self.call("Browser.close", timeout=10)
        with contextlib.suppress(Exception):
            self.ws.close()
        self.proc.kill()
        self.proc.wait(10)
        shutil.rmtree(self.profile, ignore_errors=True)


class Page:
    def __init__(self, browser: Browser, target: str, session: str):
        self.browser, self.target, self.session = browser, target, session

    @property
    def events(self) -> list[dict]:
        return self.browser.events.get(self.session, [])

    def call(self, method: str, params: dict | None = None, timeout: float = 60) -> dict:
        return self.browser.call(method, params, session=self.session, timeout=timeout)

    def evaluate(self, expression: str, timeout: float = 60):
        res = self.call("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                             "awaitPromise": True}, timeout=timeout)
        return res["result"].get("value")

    def wait_for(self, expression: str, timeout: float = 60, poll: float = 0.25):
        """Poll ``expression`` until it is truthy; returns its last value."""
        deadline = time.monotonic() + timeout
        value = None
        while time.monotonic() < deadline:
            value = self.evaluate(expression)
            if value:
                return value
            time.sleep(poll)
        return value

    def resize(self, width: int, height: int) -> None:
        self.call("Emulation.setDeviceMetricsOverride",
                  {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False})

    def screenshot(self, path: Path, clip: dict | None = None) -> bytes:
        params = {"format": "png"}
        if clip:
            params["clip"] = {**clip, "scale": 1}
            params["captureBeyondViewport"] = True
        data = base64.b64decode(self.call("Page.captureScreenshot", params)["data"])
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)
        return data

    def requests(self) -> list[str]:
        return [e["params"]["request"]["url"] for e in self.events
                if e.get("method") == "Network.requestWillBeSent"]

    def errors(self, allowed=()) -> list[str]:
        out = []
        for e in self.events:
            method, p = e.get("method"), e.get("params", {})
            if method == "Runtime.exceptionThrown":
                d = p["exceptionDetails"]
                out.append("uncaught: " + d.get("exception", {}).get("description",
                                                                     d.get("text", "")))
            elif method == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append("console.error: " + " ".join(
                    str(a.get("value", a.get("description", ""))) for a in p.get("args", [])))
            elif method == "Log.entryAdded" and p["entry"]["level"] == "error":
                entry = p["entry"]
                out.append(f"log: {entry.get('text', '')} {entry.get('url', '')}")
        return [m for m in out if not any(a in m for a in allowed)]

    def close(self) -> None:
        with contextlib.suppress(Exception):  # the page may be gone with its browser
            self.browser.call("Target.closeTarget", {"targetId": self.target}, timeout=10)
