"""The plotly figures (jerklib.outputs.plots) and the self-contained HTML report (jerklib.outputs.report)."""

import re
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
from conftest import PAPER_CASE

from jerklib import paper
from jerklib.case import load_case, parse_case
from jerklib.evaluation import evaluate
from jerklib.outputs.assemble import baselines_for
from jerklib.outputs.plots import (
    MAX_POINTS,
    convergence_figure,
    decimate,
    joint_derivative_figure,
    pareto_figure,
    tool_path_figure,
    utilization_figure,
)
from jerklib.outputs.report import SECTIONS, build_report
from jerklib.planning import plan, settings_with

EXTERNAL = re.compile(r"<(?:script|link|img|iframe|source)\b[^>]*\b(?:src|href)\s*=\s*[\"']?"
                      r"(?:https?:)?//", re.I)


@pytest.fixture(scope="module")
def paper_run():
    case = settings_with(load_case(PAPER_CASE), iterations=30)
    result = plan(case)
    before = evaluate(case, case.reference_intervals)
    baselines = baselines_for(case, result)
    return case, result, before, baselines


@pytest.fixture(scope="module")
def paper_html(paper_run):
    return build_report(*paper_run)


def _plotlyjs():
    from plotly.offline import get_plotlyjs

    return get_plotlyjs()


def _plotlyjs_marker():
    return _plotlyjs()[:300]


def _check_document(text):
    assert text.startswith("<!DOCTYPE html>")
    assert text.count("<html") == 1 and text.rstrip().endswith("</html>")
    assert text.count("</body>") == 1
    assert text.count(_plotlyjs_marker()) == 1, "plotly.js must be inlined exactly once"
    # plotly.js's own source mentions URLs and "<link"; the page around it must not load any.
    page = text.replace(_plotlyjs(), "")
    assert len(page) < len(text) - 1_000_000
    assert not EXTERNAL.search(page), EXTERNAL.search(page)
    assert "<link" not in page and "cdn.plot.ly" not in page
    assert "http://" not in page and "https://" not in page


def _headings(text):
    return re.findall(r"<h2>(.*?)</h2>", text)


def test_paper_report_is_one_offline_document(paper_html):
    _check_document(paper_html)
    assert _headings(paper_html) == [html_escape(v) for v in SECTIONS.values()]
    # One figure div per joint-curve kind, plus Pareto, convergence and the tool path.
    assert len(re.findall(r'<div id="fig\d+"', paper_html)) == 7


def html_escape(s):
    import html

    return html.escape(s, quote=True)


def test_paper_report_numbers(paper_run, paper_html):
    case, result, before, baselines = paper_run
    m = result.evaluation.metrics
    s = baselines["summary"]
    assert f"{m.total_time:.3f} s" in paper_html
    assert f"{result.objective_value:.4f}" in paper_html
    assert f"{s['reference_optimum']['objective']:.4f}" in paper_html
    # The paper's Table 10: printed total beside the actual sum of its intervals.
    assert f"printed total {paper.TABLE10_TOTAL_PRINTED:.2f}" in paper_html
    assert "19.85" in paper_html and "19.78" in paper_html
    for h in paper.TABLE10_AFTER:
        assert f"<td>{h:.2f}</td>" in paper_html.replace('<td class="">', "<td>")
    # Printed "after" jerk coincides with the 30 s trajectory: both appear in the maxima table.
    assert f"{paper.MAX_JERK_AFTER_PRINTED[5]:.3f}" in paper_html
    assert f"{before.metrics.max_jerk[5]:.3f}" in paper_html
    assert "coincide with jerklib's <em>unoptimized</em> 30 s trajectory" in paper_html
    # Baselines: TOPP-RA marked infeasible with its finite-difference caveat; Ruckig's time.
    assert f"{s['toppra']['total_time']:.3f}" in paper_html
    assert "finite differences" in paper_html and "unbounded" in paper_html
    assert f"{s['ruckig']['total_time']:.3f}" in paper_html
    assert f"{s['min_time']['total_time']:.3f}" in paper_html
    # TOPP-RA's jerk exceeds the limits: highlighted cells.
    assert '<td class="over">' in paper_html


def test_report_without_baselines(paper_run):
    case, result, before, _ = paper_run
    text = build_report(case, result, before, None)
    _check_document(text)
    assert "--no-baselines" in text
    assert "TOPP-RA, T =" not in text  # no baseline motions plotted
    assert "19.85" in text  # the printed Table 10 still shows for the paper case
    assert _headings(text) == [html_escape(v) for v in SECTIONS.values()]


def test_report_without_before_and_robot(paper_run):
    case, result, _, baselines = paper_run
    case2 = replace(case, robot=None, reference_intervals=None)
    text = build_report(case2, result, None, baselines)
    _check_document(text)
    assert html_escape(SECTIONS["toolpath"]) not in _headings(text)
    assert "unoptimized (T =" not in text
    assert len(re.findall(r'<div id="fig\d+"', text)) == 6


def _small_case():
    return parse_case({
        "name": "two joints <test>",
        "path": {"via_points": [[0, 0], [20, -10], [35, 5], [50, 0]]},
        "limits": {"velocity": [60, 60], "acceleration": [40, 40], "jerk": [80, 80]},
        "optimizer": {"population": 10, "iterations": 15, "algorithm": "pso"},
    })


def test_report_generic_case_ours_vs_reference():
    case = _small_case()
    result = plan(case)
    baselines = baselines_for(case, result)
    assert "paper_table10" not in baselines["summary"]
    text = build_report(case, result, None, baselines)
    _check_document(text)
    assert "two joints &lt;test&gt;" in text  # escaped
    assert "printed total" not in text and "paper, Table 10" not in text
    assert "exact optimum (SLSQP)" in text
    assert f"{result.evaluation.metrics.total_time:.3f} s" in text
    assert html_escape(SECTIONS["toolpath"]) not in _headings(text)
    text2 = build_report(case, result, None, None)
    _check_document(text2)


def test_report_size_reasonable(paper_html):
    from plotly.offline import get_plotlyjs

    figures = len(paper_html) - len(get_plotlyjs())
    assert figures < 2_500_000, f"figure data {figures / 1e6:.1f} MB"


# ---------------------------------------------------------------- plots


def test_decimate_keeps_peaks_and_ends():
    t = np.linspace(0, 10, 10_001)
    y = np.sin(t)
    y[4321] = 50.0
    tt, yy = decimate(t, y, 600)
    assert tt.size <= 600 and tt[0] == 0 and tt[-1] == 10
    assert yy.max() == 50.0 and np.all(np.diff(tt) > 0)
    t2, y2 = decimate(t[:10], y[:10])
    assert t2.size == 10
    with pytest.raises(ValueError):
        decimate(t, y[:-1])


def test_joint_derivative_figure(paper_run):
    case, result, before, baselines = paper_run
    tp = baselines["motions"]["toppra"]
    m = result.evaluation.trajectory.sample(1000.0)
    motions = {"ours": (m.t, m.dddq), "toppra": (tp.motion.t, tp.motion.dddq)}
    fig = joint_derivative_figure(motions, "jerk", limits=case.limits.jerk, hidden={"toppra"})
    lines = [tr for tr in fig.data if tr.x is not None and tr.x[0] is not None]
    assert len(lines) == 2 * 6
    assert all(len(tr.x) <= MAX_POINTS for tr in lines)
    assert {tr.visible for tr in lines if tr.name == "toppra"} == {"legendonly"}
    assert sum(1 for s in fig.layout.shapes) == 2 * 6  # +-limit per joint
    assert "deg/s³" in fig.layout.yaxis.title.text and fig.layout.xaxis4.title.text == "t (s)"
    with pytest.raises(ValueError, match="kind"):
        joint_derivative_figure(motions, "snap")
    with pytest.raises(ValueError, match="limits"):
        joint_derivative_figure(motions, "jerk", limits=[1, 2])


def test_other_figures(paper_run):
    case, result, before, baselines = paper_run
    s = baselines["summary"]
    fig = tool_path_figure(case.robot, {"ours": result.evaluation.trajectory.sample(50).q},
                           via_points=case.via_points)
    assert [tr.name for tr in fig.data] == ["ours", "arm at start", "arm at end", "via points"]
    np.testing.assert_allclose(fig.data[3].x[-1], 327.5, atol=0.1)  # Eq. (22), mm
    fig = pareto_figure(s["pareto_front"], {"paper": (s["paper_table10"]["total_time"],
                                                      s["paper_table10"]["mean_jerk_squared"])})
    assert fig.layout.yaxis.type == "log" and len(fig.data) == 2
    fig = convergence_figure({"a": result.optimizer.history}, reference=97.0)
    assert fig.layout.yaxis.type == "log"
    assert convergence_figure({"a": [-1.0, -2.0]}).layout.yaxis.type == "linear"
    fig = utilization_figure({"before": before.utilization, "after": result.evaluation.utilization})
    assert len(fig.data) == 6


def test_numerical_core_does_not_import_plotly():
    code = ("import sys, jerklib, jerklib.planning, jerklib.evaluation, jerklib.baselines.spline_family; "
            "assert 'plotly' not in sys.modules, 'plotly imported'")
    subprocess.run([sys.executable, "-c", code], check=True)
