"""The exported notebook reports render in a real browser (headless Chromium, offline).

What is checked, per notebook (``notebooks/NN_*.py``, exported with
``python -m jerklib.outputs.notebooks``, i.e. with marimo's frontend copied next to the pages):

- the page is opened from disk (``file://``) in Debian's ``chromium`` with networking off
  (``--disable-background-networking`` etc.) and ``--allow-file-access-from-files``, which the
  browser needs to load ES modules from a ``file://`` page;
- every plotly figure the notebook outputs has drawn its SVG (``svg.main-svg``). marimo renders
  plotly inside shadow roots, which ``chromium --dump-dom`` does not serialize, so the page is
  driven over the DevTools protocol (``--remote-debugging-port``, the ``websockets`` package)
  and the count is taken by a script that walks the shadow roots;
- no uncaught exception (``Runtime.exceptionThrown``), no ``console.error`` and no error-level
  log entry, except the one expected offline: marimo's plotly renderer requests MathJax from
  its CDN (``ALLOWED_OFFLINE_ERRORS``);
- no marimo cell shows an error output (``.marimo-cell.has-error``, a traceback) and none shows
  marimo's red "ancestor-stopped" box (a cell below a ``mo.stop`` at the default values);
- a full-page screenshot per notebook is kept in ``tests/artifacts/browser/``.

Without ``chromium`` the tests skip, unless ``CI`` is set, when they fail.
"""

from __future__ import annotations

import base64
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.py"))
ARTIFACTS = ROOT / "tests" / "artifacts" / "browser"
CHROMIUM_FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run",
    "--allow-file-access-from-files", "--window-size=1280,1400", "--remote-debugging-port=0",
    "--hide-scrollbars", "--mute-audio",
]
ALLOWED_OFFLINE_ERRORS = ("cdn.jsdelivr.net/npm/mathjax",)
# how many plotly figures each exported page must show (at least)
MIN_FIGURES = {
    "01_problem": 2,
    "02_quintic_bspline": 4,
    "03_optimizers": 3,
    "04_benchmarks": 1,
    "05_case_study": 4,
    "06_beyond_the_paper": 1,
}
COUNT_JS = """(() => {
  const out = {svg: 0, plots: 0, errors: 0, cells: 0};
  const walk = (root) => {
    out.svg += root.querySelectorAll('svg.main-svg').length;
    out.plots += root.querySelectorAll('.js-plotly-plot').length;
    out.errors += root.querySelectorAll('.marimo-cell.has-error, marimo-error').length;
    root.querySelectorAll('*').forEach(e => { if (e.shadowRoot) walk(e.shadowRoot); });
  };
  walk(document);
  out.cells = document.querySelectorAll('[data-cell-id]').length;
  const text = document.body.innerText;
  out.stopped = text.includes('ancestor-stopped') ? 1 : 0;
  out.traceback = text.includes('Traceback (most recent call last)') ? 1 : 0;
  return out;
})()"""
HEIGHT_JS = """Math.max(...[...document.querySelectorAll('*')].map(e => e.scrollHeight))"""


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


CHROMIUM = _chromium()
if CHROMIUM is None:
    if os.environ.get("CI"):
        pytest.fail("CI is set but chromium is not installed (apt-get install -y chromium)",
                    pytrace=False)
    pytest.skip("chromium not installed (apt-get install -y chromium); set CI=true to require it",
                allow_module_level=True)


class DevTools:
    """A minimal DevTools-protocol client: one page, its events collected."""

    def __init__(self, ws_url: str):
        from websockets.sync.client import connect

        self.ws = connect(ws_url, max_size=2**28, open_timeout=20).__enter__()
        self.next_id = 0
        self.events: list[dict] = []
        targets = self.call("Target.getTargets")["targetInfos"]
        page = next(t for t in targets if t["type"] == "page")
        self.session = self.call("Target.attachToTarget",
                                 {"targetId": page["targetId"], "flatten": True})["sessionId"]
        for method in ("Runtime.enable", "Log.enable", "Page.enable"):
            self.call(method, session=True)

    def call(self, method: str, params: dict | None = None, session: bool = False,
             timeout: float = 60) -> dict:
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = self.session
        self.ws.send(json.dumps(msg))
        deadline = time.monotonic() + timeout
        while True:
            reply = json.loads(self.ws.recv(timeout=max(0.1, deadline - time.monotonic())))
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply["result"]
            self.events.append(reply)

    def evaluate(self, expression: str):
        res = self.call("Runtime.evaluate", {"expression": expression, "returnByValue": True},
                        session=True)
        return res["result"].get("value")

    def errors(self) -> list[str]:
        out = []
        for e in self.events:
            method, p = e.get("method"), e.get("params", {})
            if method == "Runtime.exceptionThrown":
                d = p["exceptionDetails"]
                out.append("uncaught: " + d.get("exception", {}).get("description", d.get("text", "")))
            elif method == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append("console.error: " + " ".join(
                    str(a.get("value", a.get("description", ""))) for a in p.get("args", [])))
            elif method == "Log.entryAdded" and p["entry"]["level"] == "error":
                entry = p["entry"]
                out.append(f"log: {entry.get('text', '')} {entry.get('url', '')}")
        return [m for m in out if not any(a in m for a in ALLOWED_OFFLINE_ERRORS)]

    def close(self):
        try:
            self.call("Browser.close", timeout=10)
        except Exception:  # noqa: BLE001 - the browser may close the socket first
            pass
        self.ws.close()


@pytest.fixture(scope="module")
def reports(tmp_path_factory) -> Path:
    """All notebooks exported once with ``python -m jerklib.outputs.notebooks`` (offline
    assets)."""
    out = tmp_path_factory.mktemp("reports")
    proc = subprocess.run([sys.executable, "-m", "jerklib.outputs.notebooks", "--out",
                           str(out)], cwd=ROOT, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return out


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_report_renders_offline(notebook: Path, reports: Path):
    page = reports / f"{notebook.stem}.html"
    assert page.exists(), f"{page} was not exported"
    assert "cdn.jsdelivr.net/npm/@marimo-team" not in page.read_text(encoding="utf-8")
    profile = tempfile.mkdtemp(prefix="jerklib-chromium-")
    proc = subprocess.Popen([CHROMIUM, *CHROMIUM_FLAGS, f"--user-data-dir={profile}",
                             "about:blank"], stderr=subprocess.PIPE, text=True)
    try:
        ws_url = None
        t0 = time.monotonic()
        for line in proc.stderr:
            m = re.search(r"DevTools listening on (ws://\S+)", line)
            if m:
                ws_url = m.group(1)
                break
            if time.monotonic() - t0 > 30:
                break
        assert ws_url, "chromium did not start its DevTools endpoint"
        dt = DevTools(ws_url)
        dt.call("Page.navigate", {"url": page.as_uri()}, session=True)
        want = MIN_FIGURES.get(notebook.stem, 1)
        counts, deadline = {}, time.monotonic() + 60
        while time.monotonic() < deadline:
            counts = dt.evaluate(COUNT_JS) or {}
            if counts.get("plots", 0) >= want and counts.get("svg", 0) >= counts.get("plots", 0):
                break
            time.sleep(0.5)
        time.sleep(1.0)  # let late console messages arrive
        counts = dt.evaluate(COUNT_JS) or counts
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        # marimo scrolls inside its own container: grow the viewport to the content's height
        height = int(dt.evaluate(HEIGHT_JS) or 1400)
        dt.call("Emulation.setDeviceMetricsOverride",
                {"width": 1280, "height": min(max(height, 1400), 16000),
                 "deviceScaleFactor": 1, "mobile": False}, session=True)
        time.sleep(1.5)
        shot = dt.call("Page.captureScreenshot", {"format": "png"}, session=True)
        (ARTIFACTS / f"{notebook.stem}.png").write_bytes(base64.b64decode(shot["data"]))
        errors = dt.errors()
        dt.close()
    finally:
        proc.kill()
        proc.wait(10)
        shutil.rmtree(profile, ignore_errors=True)
    assert counts.get("cells", 0) > 0, f"marimo did not render any cell: {counts}"
    assert counts.get("plots", 0) >= want, f"expected >= {want} plotly figures, found {counts}"
    assert counts.get("svg", 0) >= counts["plots"], f"a plotly figure drew no SVG: {counts}"
    assert counts.get("errors", 0) == 0 and not counts.get("traceback"), \
        f"a cell shows an error: {counts}"
    assert not counts.get("stopped"), f"a cell shows 'ancestor-stopped' at the defaults: {counts}"
    assert not errors, "browser console errors:\n" + "\n".join(errors)
