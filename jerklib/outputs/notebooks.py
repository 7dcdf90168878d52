"""Export the notebooks of a jerklib checkout to static HTML (default: ``reports/``).

    python -m jerklib.outputs.notebooks                  # reports/NN_name.html, viewable offline
    python -m jerklib.outputs.notebooks --cdn            # marimo's CDN links (needs network)
    python -m jerklib.outputs.notebooks --out DIR 01 05  # a subset, by number or file name

The notebooks (``notebooks/NN_*.py``) live in the repository, not in the package: the folder is
found next to the package's checkout (``jerklib/../notebooks``) or given with ``--notebooks``;
from an installed wheel without a checkout the command stops with one line saying so.

Each notebook is run top to bottom by ``marimo export html`` (which fails on a cell error), so
the pages show the outputs at the default slider values; buttons that start expensive runs are
shown un-pressed.

Offline viewing
---------------
marimo 0.26's static HTML loads its frontend (React app, plotly.js, fonts) from a CDN
(``cdn.jsdelivr.net/npm/@marimo-team/frontend@VERSION/dist``); without network the page stays
blank. The same files ship inside the marimo wheel (``marimo/_static``), so by default the
export copies them once to ``OUT/_marimo/`` and points the pages there. Browsers refuse ES
modules from ``file://`` pages, so open the reports through any local web server::

    python -m http.server -d reports 8000     # then http://localhost:8000/01_problem.html

(or start Chromium with ``--allow-file-access-from-files``). ``--cdn`` keeps marimo's CDN links,
which work straight from disk when the browser is online. Either way marimo's plotly renderer
asks the CDN for MathJax; offline that one request fails and plots render without it.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

from jerklib.errors import JerklibError

__all__ = ["ASSET_DIR", "NOTEBOOKS_DIR", "NotebooksNotFound", "copy_assets", "export_one",
           "localize", "main", "notebooks"]

NOTEBOOKS_DIR = Path(__file__).resolve().parents[2] / "notebooks"
"""Where a checkout keeps its notebooks: ``jerklib/../notebooks``."""
ASSET_DIR = "_marimo"


class NotebooksNotFound(JerklibError):
    """No notebooks folder (or no notebook matching a selection): the one-line reason."""


def notebooks(selection: list[str] | None = None, folder: Path = NOTEBOOKS_DIR) -> list[Path]:
    """The notebooks ``NN_*.py`` of ``folder``, optionally filtered by number or name.

    Raises
    ------
    NotebooksNotFound
        If ``folder`` holds no notebook, or a selection matches none.
    """
    folder = Path(folder)
    found = sorted(folder.glob("[0-9][0-9]_*.py")) if folder.is_dir() else []
    if not found:
        raise NotebooksNotFound(
            f"no notebooks (NN_*.py) in {folder}: the notebooks ship with the jerklib "
            "repository, not the package; run from a checkout or pass --notebooks DIR")
    if not selection:
        return found
    out = []
    for s in selection:
        hits = [p for p in found if p.name == s or p.stem == s or p.name.startswith(f"{s}_")]
        if not hits:
            raise NotebooksNotFound(
                f"no notebook matches {s!r}; have {', '.join(p.name for p in found)}")
        out += hits
    return out


def cdn_prefix() -> str:
    from marimo._templates import get_default_asset_url

    return get_default_asset_url()


def copy_assets(out: Path) -> Path:
    """Copy marimo's bundled frontend (``marimo/_static``) to ``out/_marimo`` once."""
    import marimo

    src = Path(marimo.__file__).parent / "_static"
    dst = out / ASSET_DIR
    stamp = dst / ".marimo-version"
    if stamp.exists() and stamp.read_text() == marimo.__version__:
        return dst
    if dst.exists():
        shutil.rmtree(dst)
    shutil.copytree(src, dst, ignore=shutil.ignore_patterns("*.md", "index.html"))
    stamp.write_text(marimo.__version__)
    return dst


def localize(html_path: Path, prefix: str | None = None) -> int:
    """Point an exported page at ``./_marimo`` instead of the CDN; returns the links replaced."""
    prefix = prefix or cdn_prefix()
    text = html_path.read_text(encoding="utf-8")
    count = text.count(prefix)
    html_path.write_text(text.replace(prefix, f"./{ASSET_DIR}"), encoding="utf-8")
    return count


def export_one(nb: Path, out: Path, offline: bool = True) -> tuple[Path, float]:
    """Run ``marimo export html`` on one notebook (from its repository's folder); raises
    ``RuntimeError`` on failure."""
    target = out / f"{nb.stem}.html"
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-m", "marimo", "export", "html", str(nb), "-o", str(target), "-f",
         "--no-sandbox"],
        cwd=nb.resolve().parent.parent, capture_output=True, text=True,
        env={**os.environ, "MARIMO_SERVER_SKIP_UPDATE_CHECK": "1"},
    )
    wall = time.perf_counter() - t0
    if proc.returncode != 0 or not target.exists():
        raise RuntimeError(
            f"marimo export html {nb.name} failed (exit {proc.returncode}):\n"
            f"{proc.stdout}\n{proc.stderr}"
        )
    if offline:
        localize(target)
    return target, wall


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m jerklib.outputs.notebooks",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*",
                    help="notebooks to export (number or file name); all by default")
    ap.add_argument("--out", type=Path, default=None,
                    help="output folder (default: reports/ next to the notebooks folder)")
    ap.add_argument("--notebooks", type=Path, default=NOTEBOOKS_DIR,
                    help=f"the notebooks folder (default {NOTEBOOKS_DIR})")
    ap.add_argument("--cdn", action="store_true",
                    help="keep marimo's CDN links (needs network to view)")
    args = ap.parse_args(argv)
    try:
        selected = notebooks(args.names, args.notebooks)
    except NotebooksNotFound as exc:
        print(f"{ap.prog}: {exc}", file=sys.stderr)
        return 2
    out = (args.out or Path(args.notebooks).resolve().parent / "reports").resolve()
    out.mkdir(parents=True, exist_ok=True)
    if not args.cdn:
        copy_assets(out)
    failed = 0
    for nb in selected:
        try:
            target, wall = export_one(nb, out, offline=not args.cdn)
        except RuntimeError as exc:
            failed += 1
            print(f"FAILED {nb.name}\n{exc}", file=sys.stderr)
            continue
        print(f"{target.relative_to(out.parent) if out.parent in target.parents else target}"
              f"  ({wall:.1f} s)")
    if not args.cdn and not failed:
        print(f"view offline: python -m http.server -d {out} 8000")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
