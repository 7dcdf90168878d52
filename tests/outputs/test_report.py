"""The HTML report (jerklib.outputs.report): plain data rendered by the template; the page is
one offline document, escapes every string and survives failed baselines."""

import re
from dataclasses import replace

import pytest
from markupsafe import escape

from jerklib.baselines import BaselineFailure, Baselines, run_baselines
from jerklib.case import parse_case
from jerklib.evaluation import evaluate
from jerklib.outputs.report import (
    SECTIONS,
    build_report,
    report_context,
)
from jerklib.paper import checks
from jerklib.planning import plan, settings_with

EXTERNAL = re.compile(r"<(?:script|link|img|iframe|source)\b[^>]*\b(?:src|href)\s*=\s*[\"']?"
                      r"(?:https?:)?//", re.I)


@pytest.fixture(scope="module")
def paper_run(case):
    case = settings_with(case, iterations=30)
    result = plan(case)
    before = evaluate(case, case.reference_intervals)
    return case, result, before, run_baselines(case, result)


@pytest.fixture(scope="module")
def paper_html(paper_run):
    return build_report(*paper_run)

PAPER_HEADINGS = ["Summary", "The case (Tables 7-9)", "Interval times (Table 10)",
                  "Joint curves (Figures 5-12)", "Limit utilization", "Baselines", "Pareto front",
                  "Convergence", "Tool path (Figure 4)"]


def _esc(text) -> str:
    """``text`` as the template's autoescaping writes it."""
    return str(escape(text))


def _plotlyjs():
    from plotly.offline import get_plotlyjs

    return get_plotlyjs()


def _page(text):
    """The document without plotly.js (whose source mentions tags and URLs)."""
    return text.replace(_plotlyjs(), "")


def _check_document(text):
    assert text.startswith("<!DOCTYPE html>")
    assert text.count("<html") == 1 and text.rstrip().endswith("</html>")
    assert text.count("</body>") == 1
    assert text.count(_plotlyjs()[:300]) == 1, "plotly.js must be inlined exactly once"
    page = _page(text)
    assert len(page) < len(text) - 1_000_000
    assert not EXTERNAL.search(page), EXTERNAL.search(page)
    assert "<link" not in page and "cdn.plot.ly" not in page
    assert "http://" not in page and "https://" not in page
    assert page.count("<style>") == 1 and "border-collapse" in page  # the CSS, inlined


def _headings(text):
    return re.findall(r"<h2>(.*?)</h2>", text)


def _figures(text):
    return len(re.findall(r'<div id="fig\d+"', text))


def _leaves(x, path="context"):
    """(path, value) of every leaf of ``x``; a dict key that is not a string is a leaf too."""
    if isinstance(x, dict):
        for k, v in x.items():
            yield from _leaves(v, f"{path}.{k}") if isinstance(k, str) else [(path, k)]
    elif isinstance(x, list | tuple):
        for i, v in enumerate(x):
            yield from _leaves(v, f"{path}[{i}]")
    else:
        yield path, x


# ---------------------------------------------------------------- the paper's case


def test_paper_report_is_one_offline_document(paper_html):
    _check_document(paper_html)
    assert "are printed in the paper" in paper_html and "(Section IV.B of the paper)" in paper_html
    assert _headings(paper_html) == PAPER_HEADINGS
    # One figure div per joint-curve kind, plus Pareto, convergence and the tool path.
    assert _figures(paper_html) == 7
    # The only scripts are plotly.js in the head and one per figure.
    assert _page(paper_html).count("<script") == 1 + 7


def test_paper_report_numbers(paper_run, paper_html):
    case, result, before, baselines = paper_run
    m = result.evaluation.metrics
    ref = baselines.get("reference_optimum")
    assert f"{m.total_time:.3f} s" in paper_html
    assert f"{result.objective_value:.4f}" in paper_html
    assert f"{ref.objective:.4f}" in paper_html
    assert f"{ref.details['gap_percent']:.3g} %" in paper_html
    # The paper's Table 10: printed total beside the actual sum of its intervals.
    total = checks.table10_total().values
    assert f"printed total {total['printed_total']:.2f}" in paper_html
    assert "19.85" in paper_html and "19.78" in paper_html
    for h in total["intervals"]:
        assert f"<td>{h:.2f}</td>" in paper_html
    # The paper's statements come from jerklib.paper.checks.
    for check in (checks.table10_total(), checks.max_speed_30s(case),
                  checks.max_jerk_after(case), checks.max_jerk_before(case)):
        assert _esc(check.note) in paper_html, check.key
    after = checks.max_jerk_after(case).values
    assert f"<td>{after['printed'][5]:.3f}</td>" in paper_html
    assert f"<td>{after['unoptimized_30s'][5]:.3f}</td>" in paper_html
    assert f"<td>{before.metrics.max_jerk[5]:.3f}</td>" in paper_html
    optimality = checks.table10_optimality(case, reference=ref, front=baselines.front,
                                           weights=result.weights).values
    assert f"{optimality['percent_less_jerk']:.0f} % less" in paper_html
    # Baselines: TOPP-RA marked infeasible with its finite-difference caveat; the other times.
    for key in ("toppra", "ruckig_stops", "min_time"):
        assert f"<td>{baselines.get(key).total_time:.3f}</td>" in paper_html, key
    assert "finite differences" in paper_html and "unbounded" in paper_html
    # TOPP-RA's jerk exceeds the limits: highlighted cells.
    assert '<td class="over">' in paper_html
    # The limits table: limit, max before and after with the ratio, per joint and kind.
    u = result.evaluation.utilization["jerk"][3]
    assert f"<td>{m.max_jerk[3]:.3f} ({100 * u:.1f} %)</td>" in paper_html
    assert f"<td>{case.limits.jerk[3]:g}</td>" in paper_html
    assert '<th colspan="3">jerk (deg/s³)</th>' in paper_html


def test_context_is_plain_data_and_the_template_the_markup(paper_run, paper_html):
    context = report_context(*paper_run)
    assert list(context["sections"]) == list(SECTIONS)
    leaves = list(_leaves(context))
    not_plain = [(p, v) for p, v in leaves
                 if not (v is None or isinstance(v, str | bool | int | float))]
    assert not not_plain, not_plain[:5]
    figures = {k: v for k, v in context["figures"].items() if k != "drawn"}
    assert len(figures) == 7 and all(f.lstrip().startswith("<div") for f in figures.values())
    assert context["figures"]["drawn"] == ["toppra", "ruckig_stops"]
    # the only markup in the context is the figures': every other string is text
    strings = [v for p, v in leaves if isinstance(v, str) and not p.startswith("context.figures")]
    assert len(strings) > 100
    html_like = [s for s in strings if "<" in s or ">" in s or "&" in s]
    assert not html_like, html_like[:5]
    # numbers are the plan's own; the template formats them and maps booleans to badges
    assert context["plan"]["total_time"] == paper_run[1].evaluation.metrics.total_time
    assert [c["feasible"] for c in context["timing"]] == [True, True, True, True]
    assert '<td><span class="badge ok">yes</span></td>' in paper_html
    assert "<td>5.13</td>" in paper_html  # Table 10, formatted by the template
    assert "K<sub>T</sub> = 0.7" in paper_html
    assert '<th><span class="printed">paper, Table 10 (printed in the paper)</span></th>' \
        in paper_html
    assert '<td class="label"><span class="printed">paper Table 10 intervals</span></td>' \
        in paper_html


def test_report_without_baselines(paper_run):
    case, result, before, _ = paper_run
    text = build_report(case, result, before, None)
    _check_document(text)
    assert "--no-baselines" in text
    assert "TOPP-RA, T =" not in text  # no baseline motions plotted
    assert "19.85" in text  # the printed Table 10 still shows for the paper case
    assert _headings(text) == PAPER_HEADINGS
    assert _figures(text) == 6  # no Pareto front


def test_report_without_before_and_robot(paper_run):
    case, result, _, baselines = paper_run
    case2 = replace(case, robot=None, reference_intervals=None)
    text = build_report(case2, result, None, baselines)
    _check_document(text)
    assert not [h for h in _headings(text) if h.startswith("Tool path")]
    assert "unoptimized (T =" not in text
    assert _figures(text) == 6


def test_failed_baselines_are_shown_and_the_rest_renders(paper_run):
    case, result, before, baselines = paper_run
    reason = "RuntimeError: <b>no</b> path & no grid"
    broken = Baselines(
        entries={**baselines.entries, "toppra": BaselineFailure("TOPP-RA", reason)},
        pareto=BaselineFailure("Pareto front", "ValueError: SLSQP failed"),
    )
    assert broken.get("toppra") is None and set(broken.failures) == {"toppra", "pareto_front"}
    text = build_report(case, result, before, broken)
    _check_document(text)
    assert _headings(text) == PAPER_HEADINGS
    escaped = _esc(f"failed: {reason}")
    assert f'<td class="bad span" colspan="10">{escaped}</td>' in text
    assert "<b>no</b>" not in _page(text)
    assert _esc("failed: ValueError: SLSQP failed") in text
    assert "TOPP-RA, T =" not in text  # its motion is absent from the figures
    assert f"<td>{baselines.get('ruckig_stops').total_time:.3f}</td>" in text  # the others remain
    assert _figures(text) == 6  # no Pareto figure
    # A failed reference optimum: no gap, no optimum column, no dotted line.
    no_ref = Baselines(entries={**baselines.entries,
                                "reference_optimum": BaselineFailure("SLSQP", "boom")},
                       pareto=baselines.pareto)
    text = build_report(case, result, before, no_ref)
    _check_document(text)
    assert "not computed: the reference optimum failed: boom" in text
    assert "exact optimum (SLSQP)" not in text


# ---------------------------------------------------------------- other cases


def _small_case(name="two joints <test>"):
    return parse_case({
        "name": name,
        "path": {"via_points": [[0, 0], [20, -10], [35, 5], [50, 0]]},
        "limits": {"velocity": [60, 60], "acceleration": [40, 40], "jerk": [80, 80]},
        "optimizer": {"population": 10, "iterations": 15, "algorithm": "pso"},
    })


@pytest.fixture(scope="module")
def small_run():
    case = _small_case()
    result = plan(case)
    return case, result, run_baselines(case, result)


def test_report_generic_case_ours_vs_reference(small_run):
    case, result, baselines = small_run
    assert "paper_table10" not in baselines.entries
    text = build_report(case, result, None, baselines)
    _check_document(text)
    assert "two joints &lt;test&gt;" in text  # escaped
    assert "printed total" not in text and "paper, Table 10" not in text
    assert "Maxima beside the paper" not in text
    assert "exact optimum (SLSQP)" in text
    assert f"{result.evaluation.metrics.total_time:.3f} s" in text
    # another case's report names none of the paper's tables or figures
    headings = _headings(text)
    assert headings == [v for k, v in SECTIONS.items() if k != "toolpath"]
    assert not [h for h in headings if "Table" in h or "Figure" in h]
    for ref in ("Table 7", "Table 8", "Table 9", "Figures 5", "paper Figures",
                "are printed in the paper", "Section IV.B"):
        assert ref not in _page(text), ref
    assert not [h for h in _headings(text) if h.startswith("Tool path")]
    _check_document(build_report(case, result, None, None))


def test_hostile_name_and_source_are_escaped(small_run):
    _, result, baselines = small_run
    case = replace(_small_case("<script>alert(1)</script>"), source='cases/"<b>.toml')
    result = replace(result, case=case)
    text = build_report(case, result, None, baselines)
    _check_document(text)
    page = _page(text)
    assert "alert(1)" in page
    assert "<script>alert" not in page and "</script>alert" not in page
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in page
    assert '"<b>' not in page and "<b>.toml" not in page
    assert "<code>cases/&#34;&lt;b&gt;.toml</code>" in page
    # No tag beyond the template's own: every <script is plotly.js or a figure.
    assert page.count("<script") == 1 + _figures(text)
    assert len(re.findall(r"<b>", page)) == len(re.findall(r"</b>", page))


def test_report_size_reasonable(paper_html):
    figures = len(paper_html) - len(_plotlyjs())
    assert figures < 2_500_000, f"figure data {figures / 1e6:.1f} MB"


@pytest.mark.parametrize("how", ["duration", "free_states", "slsqp", "polish"])
def test_report_of_each_kind_of_plan(how):
    """The summary and convergence sections of each kind of plan, without baselines."""
    from jerklib.baselines.spline_family import plan_duration

    case = _small_case()
    result = {"duration": lambda: plan_duration(case, 6.0),
              "free_states": lambda: plan(settings_with(case, family="free_states")),
              "slsqp": lambda: plan(settings_with(case, algorithm="slsqp")),
              "polish": lambda: plan(case, polish=True)}[how]()
    text = build_report(case, result, None, None)
    _check_document(text)
    expected = {"duration": ("requested duration", "No metaheuristic ran"),
                "free_states": ("trajectory family", "The free_states family is solved by"),
                "slsqp": ("starts × iterations", "per SLSQP iterate"),
                "polish": ("<td>polish</td>", "per iteration")}[how]
    words = " ".join(text.split())
    for needle in expected:
        assert needle in words, needle
    assert _figures(text) == (4 if how in ("duration", "free_states") else 5)
