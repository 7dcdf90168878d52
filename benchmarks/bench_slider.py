"""Notebook 05 in the browser: the time from a slider's input event to the last figure drawn.

    .venv/bin/python benchmarks/bench_slider.py [--moves 9] [--notebook notebooks/05_case_study.py]
        [--tabs]

Starts ``marimo run`` on the notebook (loopback only), opens it in headless Chromium
(``tests/browser.py``: offline, no flag that changes what a page may load; a 1280 x 1000
window), waits until the plotly figures and the inline Rerun viewer have drawn, then presses
the K_T slider's arrow key ``--moves`` times (right, left, ...). For each move it records, in
the page, the time of the key event and, every animation frame, when each plotly figure shown
shows data or axis ranges it did not show before (``_fullData``, ``_fullLayout``'s axes:
plotly has drawn it); the move's time is the last such change, so a figure drawn first with
its new data but the previous plan's axes and then again with its own counts at the second.
Every figure shown must redraw (``--figures`` to require fewer). A figure is shown when it
is in the page and not hidden (``display: none``): on or off screen, but not in a closed tab,
so with notebook 05's Figures 9-12 in tabs (only the open tab's figure is rebuilt per plan) a
move is timed to the last of three figures (Figure 4, the open tab's, the convergence),
against six before. A move ends 2 s after its last expected
figure (or at 10 s). The first move warms up and is dropped; the median and the range of the
others are printed, with the load average. marimo runs in the notebook's checkout (the folder
above ``notebooks/``), so the notebook imports that checkout's jerklib: ``--notebook
/tmp/old/notebooks/05_case_study.py`` times the old code, library and notebook (Python puts
the working folder before ``PYTHONPATH``). Kernel-side, ``benchmarks/bench_replan.py`` times
the compute cell alone.

With ``--tabs``, after the moves it also opens each closed tab of Figures 9-12 in turn (a click
on its label, then back to the first): the time from the click to that tab's figure drawn,
which is what a hidden tab costs its reader (``mo.lazy`` builds it for the plan of the moment
when it opens).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from browser import DEEP_JS, FOCUS_SLIDER_JS, OFFLINE, Browser, chromium, marimo_run  # noqa: E402

# Every shadow root the page makes is kept in ``__roots`` (installed before the page's own
# scripts), so the plotly figures (inside marimo's shadow roots) are found each animation frame
# without walking the whole page: a figure that marimo mounts anew (a tab's, a re-rendered
# cell's) is seen as soon as it exists.
ROOTS_JS = """window.__roots = new Set();
  const attach = Element.prototype.attachShadow;
  Element.prototype.attachShadow = function (init) {
    const root = attach.call(this, init); window.__roots.add(root); return root; };"""
# the plotly figures on the page that are shown (not in a closed tab, not display: none)
PLOTS_JS = """(() => [document, ...(window.__roots || [])].flatMap(r =>
  r.isConnected === false ? [] : [...r.querySelectorAll('.js-plotly-plot')])
  .filter(p => p.isConnected && p.getClientRects().length > 0))"""
# resolves with the times (ms after the key event) of every change a plotly figure shows, in
# its data or in its axes' ranges (a figure first drawn with new data but the previous plan's
# axes, then redrawn with its own, is drawn at the second): ``timeout`` ms after it is called,
# or 2 s after the last change once ``expected`` changes have been seen
WATCH_JS = """window.__watch = (timeout, expected) => new Promise(resolve => {
  const sig = (p) => (p._fullData || []).map(d => { const a = d.y || d.z || [];
    return a.length + ':' + a[Math.floor(a.length / 2)]; }).join('|') + '/' +
    Object.entries(p._fullLayout || {}).filter(([k]) => /^[xy]axis/.test(k))
      .map(([k, ax]) => k + String(ax.range)).join('|');
  const before = new Map(PLOTS().map(p => [p, sig(p)]));
  let t0 = null; const times = []; const changed = new Set();
  window.addEventListener('keydown', (e) => { t0 = e.timeStamp; }, {once: true, capture: true});
  const start = performance.now();
  const tick = () => { const now = performance.now(), plots = PLOTS();
    plots.forEach(p => { const s = sig(p);
      if (t0 !== null && s && before.get(p) !== s) {
        before.set(p, s); changed.add(p); times.push(now - t0); } });
    const quiet = changed.size >= expected && now - t0 - times[times.length - 1] > 2000;
    if (quiet || now - start > timeout) resolve({figures: plots.length, changed: changed.size,
                                                 times});
    else requestAnimationFrame(tick); };
  requestAnimationFrame(tick); });""".replace("PLOTS", PLOTS_JS)
VIEWER_DRAWN_JS = f"""({DEEP_JS}('.rerun_notebook canvas').length > 0
  && !document.body.innerText.includes('Loading Rerun'))"""


# opens the tab labelled ``label`` (a click on it) and resolves with the time (ms) from the
# click to the first shown plotly figure that was not shown before the click having drawn data
TAB_JS = """(label) => new Promise(resolve => {
  let tab = null;
  [document, ...(window.__roots || [])].forEach(r => r.querySelectorAll('[role=tab]')
    .forEach(e => { if (!tab && e.textContent.trim() === label) tab = e; }));
  if (!tab) { resolve(null); return; }
  const before = new Set(PLOTS());
  const t0 = performance.now();
  tab.dispatchEvent(new MouseEvent('mousedown', {bubbles: true}));
  tab.dispatchEvent(new PointerEvent('pointerdown', {bubbles: true}));
  tab.click();
  const tick = () => { const now = performance.now();
    const fresh = PLOTS().filter(p => !before.has(p) && (p._fullData || []).length > 0);
    if (fresh.length) resolve(now - t0);
    else if (now - t0 > 10000) resolve(-1);
    else requestAnimationFrame(tick); };
  requestAnimationFrame(tick); })""".replace("PLOTS", PLOTS_JS)


def measure(notebook: Path, moves: int, settle: float = 5.0,
            figures: int | None = None, tabs=()) -> tuple[int, list[list[float]], dict]:
    """The number of figures shown; per move after the first, the drawing times (ms after
    the key event) of every figure that changed (each move must redraw ``figures`` of them, by
    default every figure shown); and, after the moves, for each tab label in ``tabs`` opened in
    turn, the ms from the click on it to its figure drawn (-1: not in 10 s, None: no such
    tab)."""
    exe = chromium()
    if exe is None:
        raise SystemExit("bench_slider: chromium is not installed (apt-get install -y chromium)")
    out, opened = [], {}
    with marimo_run(notebook) as url:
        browser = Browser(exe, extra_flags=[OFFLINE])
        try:
            page = browser.open("about:blank", 1280, 1000)
            page.call("Page.addScriptToEvaluateOnNewDocument", {"source": ROOTS_JS})
            page.call("Page.navigate", {"url": url})
            page.call("Page.bringToFront")  # key events go to the focused page
            if not page.wait_for(f"{PLOTS_JS}().length >= {figures or 1}", timeout=120):
                raise SystemExit(f"bench_slider: fewer than {figures or 1} plotly figures "
                                 "appeared")
            page.wait_for(VIEWER_DRAWN_JS, timeout=90)
            time.sleep(settle)
            shown = page.evaluate(f"{PLOTS_JS}().length")
            figures = figures or shown
            page.evaluate(WATCH_JS)
            for k in range(moves):
                if not page.evaluate(FOCUS_SLIDER_JS):
                    raise SystemExit("bench_slider: no slider found")
                page.call("Runtime.evaluate",
                          {"expression": f"window.__res = window.__watch(10000, {figures})"})
                key, code = ("ArrowRight", 39) if k % 2 == 0 else ("ArrowLeft", 37)
                for kind in ("keyDown", "keyUp"):
                    page.call("Input.dispatchKeyEvent", {"type": kind, "key": key, "code": key,
                                                         "windowsVirtualKeyCode": code})
                res = page.evaluate("window.__res", timeout=60)
                if k > 0 and res["changed"] < figures:
                    raise SystemExit(f"bench_slider: move {k}: only {res['changed']} of "
                                     f"{figures} figures redrawn in 10 s ({res})")
                out.append(res["times"])
                time.sleep(1.5)
            for label in tabs:
                opened[label] = page.evaluate(f"({TAB_JS})({label!r})", timeout=60)
                time.sleep(1.5)
            page.close()
        finally:
            browser.close()
    return shown, out[1:], opened


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--moves", type=int, default=9, help="slider moves (the first warms up)")
    ap.add_argument("--notebook", type=Path, default=ROOT / "notebooks" / "05_case_study.py")
    ap.add_argument("--figures", type=int, default=None,
                    help="plotly figures that must redraw (default: every figure shown)")
    ap.add_argument("--tabs", action="store_true",
                    help="then open each closed tab of Figures 9-12 and time its figure")
    args = ap.parse_args()
    if args.moves < 2:
        raise SystemExit("bench_slider: --moves must be at least 2")
    load = Path("/proc/loadavg").read_text().split()[:3] if Path("/proc/loadavg").exists() else []
    tabs = ()
    if args.tabs:
        sys.path.insert(0, str(args.notebook.resolve().parents[1]))
        from jerklib.outputs.plots import JOINT_TABS

        labels = list(JOINT_TABS.values())
        tabs = [*labels[1:], labels[0]]
    shown, runs, opened = measure(args.notebook, args.moves, figures=args.figures, tabs=tabs)
    last = sorted(max(r) for r in runs)
    first = sorted(min(r) for r in runs)
    load_after = Path("/proc/loadavg").read_text().split()[:3] if load else []
    print(f"{args.notebook}: {shown} figures shown; slider to last of "
          f"{args.figures or shown} figures drawn, {len(runs)} moves: median "
          f"{statistics.median(last):.0f} ms (range {last[0]:.0f}-{last[-1]:.0f}); first figure "
          f"median {statistics.median(first):.0f} ms; load average {' '.join(load)} before, "
          f"{' '.join(load_after)} after")
    print("per move, figures in drawing order (ms):", [[round(t) for t in r] for r in runs])
    if opened:
        print("tab opened after the moves, click to its figure drawn (ms):",
              {k: None if v is None else round(v) for k, v in opened.items()})


if __name__ == "__main__":
    main()
