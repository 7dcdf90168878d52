"""The paper's printed Tables 4-6 (package data) and the bench.csv / tables.md renderings."""

from __future__ import annotations

import math

import pytest
from helpers import ROOT

from jerklib.experiments import functions, tables
from jerklib.experiments.config import ALGORITHM_ORDER
from jerklib.experiments.results import ExperimentResult
from jerklib.paper import TABLES_FILE

BENCH = ROOT / "data" / "bench"


@pytest.fixture(scope="module")
def paper():
    return tables.load_paper_tables()


def test_tables_are_package_data():
    assert TABLES_FILE.is_file() and TABLES_FILE.parent.name == "paper"
    assert tables.load_paper_tables.__defaults__ == (TABLES_FILE,)


def test_paper_tables_complete(paper):
    assert len(paper) == 23 * 2 * 7
    for f in functions.NAMES:
        for stat in ("mean", "std"):
            for a in ALGORITHM_ORDER:
                assert (f, stat, a) in paper
    # spot checks against the printed tables
    assert paper[("F1", "mean", "woa")]["value"] == 1.41e-30
    assert paper[("F4", "std", "pso")]["printed"] == "0.32 E-0"
    assert paper[("F8", "std", "iwoa-pso")]["value"] == 123.0
    assert paper[("F18", "mean", "gwo")]["value"] == 3.000028
    assert paper[("F22", "std", "hho")]["value"] == 1.352375


def test_paper_flags(paper):
    for (f, stat, a), c in paper.items():
        opt = functions.get(f).optimum
        if stat == "mean" and opt == 0 and c["value"] < 0:
            assert "negative_mean" in c["flag"], (f, a)
        if stat == "std" and c["value"] < 0:
            assert "negative_std" in c["flag"], (f, a)
        if c["flag"]:
            assert c["note"], (f, stat, a)
    for f in ("F16", "F17", "F18"):
        assert "std_equals_mean" in paper[(f, "std", "gwo")]["flag"]
    for f in ("F19", "F20", "F21", "F22", "F23"):
        assert "negative_std" in paper[(f, "std", "gwo")]["flag"]
    damaged = {("F3", "mean", "iwoa"): 1.04e-253, ("F8", "mean", "pso"): -4840.0,
               ("F23", "mean", "mpa"): -10.5364}
    for key, value in damaged.items():
        assert "extraction" in paper[key]["flag"] and paper[key]["value"] == value
        assert paper[key]["printed"] in ("1.04E253", "-4.84E+-3", "10.5364")


def test_paper_unflagged_cells_are_possible(paper):
    """An unflagged std never exceeds sqrt(20) (mean - minimum), allowing print rounding."""
    for f in functions.NAMES:
        opt = functions.get(f).optimum
        for a in ALGORITHM_ORDER:
            m, s = paper[(f, "mean", a)], paper[(f, "std", a)]
            if s["flag"] or m["flag"]:
                continue
            slack = 0.51 * 10 ** math.floor(math.log10(abs(m["value"]))) if m["value"] else 0
            assert s["value"] <= math.sqrt(20) * (m["value"] - opt + slack) + 1e-300, (f, a)


def test_labels_cover_the_algorithms():
    assert list(tables.LABELS) == list(ALGORITHM_ORDER)
    assert [t[0] for t in tables.TABLES] == ["Table 4", "Table 5", "Table 6"]
    assert sum(len(t[2]) for t in tables.TABLES) == 23


def test_renderings_reproduce_the_cached_files(paper):
    """bench.csv and tables.md rendered from data/bench/bench.json equal the files written by
    ``jerklib bench --out data/bench``."""
    result = ExperimentResult.read(BENCH / "bench.json")
    assert tables.to_csv(result.records, result.statistics) == \
        (BENCH / "bench.csv").read_text(encoding="utf-8")
    md = tables.to_markdown(result.config, result.records, result.statistics, paper,
                            result.meta["command"])
    assert md == (BENCH / "tables.md").read_text(encoding="utf-8")


def test_markdown_without_paper_cells():
    result = ExperimentResult.read(BENCH / "bench.json")
    md = tables.to_markdown(result.config, result.records[:2], result.statistics, {})
    assert not md.startswith("Command")
    assert "Flagged paper cells" not in md
    rows = [line for line in md.splitlines() if line.startswith("| F") and "(min" in line]
    assert rows and all(line.count(" — |") == 2 and "`" not in line for line in rows)


def test_one_notation_per_column(paper):
    """Tables 4-6: ours in one notation per column (%.3e, %.7g for F14-F23), the paper's
    strings verbatim in their own columns, marked as printed."""
    import re

    result = ExperimentResult.read(BENCH / "bench.json")
    md = tables.to_markdown(result.config, result.records, result.statistics, paper)
    sci = re.compile(r"^-?\d\.\d{3}e[+-]\d{2}$")
    for part in md.split("\n### ")[1:4]:
        title = part.split("\n", 1)[0]
        rows = [line.split(" | ") for line in part.splitlines() if line.startswith("| ")][2:]
        assert rows, title
        ours = [r[k] for r in rows for k in (2, 4)]
        printed = [r[k] for r in rows for k in (3, 5)]
        if title.startswith("Table 6"):
            assert not any(sci.match(x) for x in ours), title  # %.7g
        else:
            assert all(sci.match(x) for x in ours), [x for x in ours if not sci.match(x)]
        assert all(x == "—" or x.startswith("`") for x in printed), title
    assert "`1.36 E-4`" in md  # PSO's printed F1 mean, verbatim
