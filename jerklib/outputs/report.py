"""The self-contained HTML report of ``jerklib plan`` (``report.html``).

One static page that opens offline: plotly.js is inlined once in the head, every figure is a
``div`` with its data, and there are no external scripts, stylesheets or fonts. Every number
comes from the arguments (computed by jerklib) or from ``jerklib.paper``, where it is labelled
"printed in the paper". Sections follow the paper's Section IV.B: the interval times (Table 10),
the joint curves (Figures 5-12), the limits, the baselines, the Pareto front, the convergence
and the tool path (Figure 4).
"""

from __future__ import annotations

import html

import numpy as np

import jerklib
from jerklib import paper
from jerklib.case import Case
from jerklib.evaluation import KINDS, Evaluation
from jerklib.objective import TimeJerkObjective
from jerklib.planning import PlanResult

__all__ = ["SECTIONS", "build_report", "html_table"]

SECTIONS = {
    "summary": "Summary",
    "timing": "Interval times (Table 10)",
    "curves": "Joint curves (Figures 5-12)",
    "limits": "Limit utilization",
    "baselines": "Baselines",
    "pareto": "Pareto front",
    "convergence": "Convergence",
    "toolpath": "Tool path (Figure 4)",
}

CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; margin: 0;
       color: #222; background: #fafafa; line-height: 1.45; }
main { max-width: 1280px; margin: 0 auto; padding: 16px 28px 60px; background: #fff; }
h1 { font-size: 1.6em; margin: 0.4em 0 0.2em; }
h2 { font-size: 1.3em; border-bottom: 2px solid #ddd; padding-bottom: 4px; margin-top: 2em; }
h3 { font-size: 1.05em; margin-top: 1.4em; }
nav { font-size: 0.92em; margin: 0.6em 0 1em; }
nav a { margin-right: 1em; color: #1f5fa8; text-decoration: none; }
p, li { max-width: 980px; }
table { border-collapse: collapse; margin: 0.6em 0 1em; font-size: 0.9em; }
th, td { border: 1px solid #d4d4d4; padding: 3px 8px; text-align: right; white-space: nowrap; }
th { background: #f0f0f0; font-weight: 600; white-space: normal; vertical-align: bottom; }
td.wrap { white-space: normal; text-align: left; min-width: 220px; font-size: 0.92em; }
td.label, th.label { text-align: left; }
td.over { background: #f8c9c9; color: #8b0000; font-weight: 600; }
td.at { background: #fff0c2; }
td.bad { color: #8b0000; font-weight: 600; }
td.good { color: #1d6b1d; }
.note { color: #555; font-size: 0.9em; }
.printed { font-style: italic; }
.kv td:first-child { text-align: left; color: #444; }
.kv td:last-child { text-align: left; }
.scroll { overflow-x: auto; }
.badge { display: inline-block; padding: 1px 8px; border-radius: 10px; font-weight: 600; }
.badge.ok { background: #d6f0d6; color: #1d6b1d; }
.badge.no { background: #f8c9c9; color: #8b0000; }
"""


def _e(text) -> str:
    return html.escape(str(text), quote=True)


def _f(x, digits: int = 3) -> str:
    """A number with ``digits`` decimals; non-finite values spelled out."""
    x = float(x)
    if not np.isfinite(x):
        return "∞" if x > 0 else ("−∞" if x < 0 else "n/a")
    return f"{x:.{digits}f}"


def _g(x, digits: int = 4) -> str:
    """A number with ``digits`` significant digits."""
    x = float(x)
    if not np.isfinite(x):
        return "∞" if x > 0 else ("−∞" if x < 0 else "n/a")
    return f"{x:.{digits}g}"


def _yes(flag: bool) -> str:
    return '<span class="badge ok">yes</span>' if flag else '<span class="badge no">no</span>'


def html_table(header, rows, classes=None, header_rows=None, table_class: str = "") -> str:
    """An HTML table; cell contents are inserted as given (escape them first).

    Parameters
    ----------
    header : sequence of str
        Column headings (HTML).
    rows : sequence of sequence of str
        Cells (HTML); the first column is left-aligned.
    classes : sequence of sequence of str, optional
        CSS class per cell, same shape as ``rows`` ("over", "at", "bad", "good", "").
    header_rows : sequence of sequence of (str, int), optional
        Extra heading rows above ``header``: (HTML, colspan) cells.
    table_class : str
        CSS class of the table.

    Returns
    -------
    str
    """
    out = [f'<div class="scroll"><table class="{_e(table_class)}">', "<thead>"]
    for hr in header_rows or ():
        out.append("<tr>" + "".join(f'<th colspan="{span}">{c}</th>' for c, span in hr) + "</tr>")
    out.append("<tr>" + "".join(
        f'<th class="{"label" if i == 0 else ""}">{h}</th>' for i, h in enumerate(header)
    ) + "</tr></thead><tbody>")
    for r, row in enumerate(rows):
        cells = []
        for c, cell in enumerate(row):
            cls = ["label"] if c == 0 else []
            if classes is not None and classes[r][c]:
                cls.append(classes[r][c])
            cells.append(f'<td class="{" ".join(cls)}">{cell}</td>')
        out.append("<tr>" + "".join(cells) + "</tr>")
    out.append("</tbody></table></div>")
    return "\n".join(out)


def _kv_table(pairs) -> str:
    return html_table(["", ""], [[_e(k), v] for k, v in pairs], table_class="kv")


class _Figures:
    """Renders figures as divs; plotly.js itself goes once into the page head."""

    def __init__(self):
        self.count = 0

    def __call__(self, fig) -> str:
        self.count += 1
        return fig.to_html(full_html=False, include_plotlyjs=False, include_mathjax=False,
                           div_id=f"fig{self.count}", default_width="100%",
                           config={"displaylogo": False, "responsive": True})


def _label_ours(result: PlanResult) -> str:
    T = result.evaluation.metrics.total_time
    return f"optimized ({result.settings.algorithm}, T = {_f(T, 2)} s)"


def _label_before(before: Evaluation) -> str:
    return f"unoptimized (T = {_f(before.metrics.total_time, 2)} s)"


# --------------------------------------------------------------------------- sections


def _summary(case: Case, result: PlanResult, before, baselines) -> str:
    r = result
    m = r.evaluation.metrics
    w = r.weights
    params = ", ".join(f"{k} = {v:g}" for k, v in sorted(r.params.items())) or "none"
    kind, j, u = r.evaluation.binding()
    pairs = [
        ("case", _e(case.name or "(unnamed)")),
        ("algorithm", f"{_e(r.settings.algorithm)} (parameters: {_e(params)})"),
        ("seed", str(r.settings.seed)),
        ("population × iterations", f"{r.settings.population} × {r.settings.iterations} "
                                    f"({int(r.optimizer.nfev)} objective evaluations)"),
        ("optimizer wall time", f"{_f(r.wall_time_s, 3)} s"),
        ("weights", f"K<sub>T</sub> = {w.k_t:g}, K<sub>J</sub> = {w.k_j:g}, elastic ∂ = "
                    f"{w.elastic:g}, penalty a<sub>1..3</sub> = "
                    f"{', '.join(f'{p:g}' for p in w.penalty)}"),
        ("interval bounds", f"[{w.interval_bounds[0]:g}, {w.interval_bounds[1]:g}] s"),
        ("objective f (Eq. 1)", f"<b>{_f(r.objective_value, 4)}</b> = time term "
                                f"{_f(r.terms['time'], 4)} + jerk term {_f(r.terms['jerk'], 4)}"
                                f" + penalty {_g(r.terms['penalty'])}"),
        ("total time T", f"<b>{_f(m.total_time, 3)} s</b> (intervals "
                         f"{', '.join(_f(h, 3) for h in r.evaluation.intervals)} s)"),
        ("feasible (exact check of every limit)", _yes(r.feasible)),
        ("most-utilized limit", f"{kind} of joint {j + 1} at {_f(100 * u, 1)} %"),
        ("repair", "none (the optimizer's best point met every limit)" if r.repair_scale == 1
         else f"stretched uniformly in time by ×{_f(r.repair_scale, 5)} to meet the limits"),
    ]
    if baselines is not None:
        ref = baselines["summary"]["reference_optimum"]
        pairs.append(("gap to the exact optimum",
                      f"<b>{_g(ref['gap_percent'], 3)} %</b> (SLSQP reference optimum f = "
                      f"{_f(ref['objective'], 4)}, T = {_f(ref['total_time'], 3)} s)"))
    else:
        pairs.append(("gap to the exact optimum", "not computed (run without --no-baselines)"))
    if before is not None:
        pairs.append(("unoptimized timing", f"T = {_f(before.metrics.total_time, 3)} s, "
                                            f"feasible {_yes(before.feasible)}"))
    return (
        "<p>The interval times between the via points are optimised for Eq. (1), the weighted "
        "sum of total time and mean squared jerk with penalties on exceeded limits, and the "
        "resulting quintic B-spline is checked exactly against every velocity, acceleration and "
        "jerk limit.</p>" + _kv_table(pairs)
    )


def _timing(case: Case, result: PlanResult, before, baselines) -> str:
    n = case.n_intervals
    obj = TimeJerkObjective(case, result.weights)
    is_paper = paper.is_paper_case(case)
    s = baselines["summary"] if baselines is not None else {}
    cols = []  # (heading, intervals, f, J, feasible)
    if before is not None:
        cols.append(("unoptimized (case reference)", before.intervals,
                     float(obj(before.intervals[None])[0]), before.mean_jerk_squared,
                     before.feasible))
    cols.append((f"ours: {_e(result.settings.algorithm)}", result.evaluation.intervals,
                 result.objective_value, result.evaluation.mean_jerk_squared, result.feasible))
    if "reference_optimum" in s:
        ref = s["reference_optimum"]
        cols.append(("exact optimum (SLSQP)", np.asarray(ref["intervals"]), ref["objective"],
                     ref["mean_jerk_squared"], ref["feasible"]))
    paper_col = None
    if is_paper:
        p10 = s.get("paper_table10")
        paper_col = ('<span class="printed">paper, Table 10 (printed in the paper)</span>',
                     paper.TABLE10_AFTER,
                     p10["objective"] if p10 else None,
                     p10["mean_jerk_squared"] if p10 else None,
                     p10["feasible"] if p10 else None)
        cols.append(paper_col)
    header = ["interval"] + [c[0] for c in cols]
    rows = [[f"t<sub>{i + 1}</sub> (s)"] + [_f(c[1][i], 2) for c in cols] for i in range(n)]
    total = ["total T (s)"] + [f"<b>{_f(np.sum(c[1]), 2)}</b>" for c in cols]
    if is_paper:
        printed = f"{paper.TABLE10_TOTAL_PRINTED:.2f}"
        total[-1] = (f"<b>{_f(np.sum(paper.TABLE10_AFTER), 2)}</b> (sum); "
                     f'<span class="printed">printed total {printed}</span>')
    rows.append(total)
    na = "n/a"
    rows.append(["f (Eq. 1), evaluated by jerklib"]
                + [_f(c[2], 3) if c[2] is not None else na for c in cols])
    rows.append(["Σ∫q'''²dt / T (deg²/s⁶)"]
                + [_f(c[3], 2) if c[3] is not None else na for c in cols])
    rows.append(["feasible"] + [_yes(c[4]) if c[4] is not None else na for c in cols])
    parts = [
        "<p>Our interval times beside the case's unoptimized timing and the exact optimum of the "
        "same objective (multi-start SLSQP with the exact maxima as constraints). The rows "
        "below the total are jerklib's exact evaluation of each column's intervals under the "
        "weights of this run.</p>",
        html_table(header, rows),
    ]
    if is_paper:
        paper_sum = float(np.sum(paper.TABLE10_AFTER))
        txt = (f"<p>The paper's optimized intervals sum to {_f(paper_sum, 2)} s, not the "
               f"{paper.TABLE10_TOTAL_PRINTED:.2f} s printed as their total (and quoted in the "
               f"text as {_f(np.sum(paper.TABLE10_BEFORE) - paper.TABLE10_TOTAL_PRINTED, 2)} s "
               f"shorter than the 30 s before).")
        if "paper_table10" in s and "reference_optimum" in s:
            p10, ref = s["paper_table10"], s["reference_optimum"]
            txt += (f" Evaluated exactly, the printed intervals give f = {_f(p10['objective'], 3)}"
                    f" against the exact optimum's {_f(ref['objective'], 3)} "
                    f"(T = {_f(ref['total_time'], 2)} s) and ours {_f(result.objective_value, 3)}"
                    f": the paper's IWOA-PSO result is not the optimum of its own objective "
                    f"(with the elastic coefficient ∂ = {result.weights.elastic:g}, which the "
                    f"paper does not give).")
        parts.append(txt + "</p>")
    return "\n".join(parts)


ROLE_COLORS = {"before": "#1f77b4", "ours": "#d62728", "toppra": "#2ca02c", "ruckig": "#9467bd"}


def _motions(result: PlanResult, before, baselines):
    """Sampled motions for the figures.

    Returns ``({label: (t (M,), derivatives (4, M, N))}, hidden labels, {label: colour})``.
    """
    from jerklib.outputs.plots import motion_samples

    out, hidden, colors = {}, [], {}
    if before is not None:
        m = motion_samples(before.trajectory)
        out[_label_before(before)] = (m.t, m.derivatives)
        colors[_label_before(before)] = ROLE_COLORS["before"]
    m = motion_samples(result.evaluation.trajectory)
    out[_label_ours(result)] = (m.t, m.derivatives)
    colors[_label_ours(result)] = ROLE_COLORS["ours"]
    if baselines is not None:
        for key, label in (("toppra", "TOPP-RA"), ("ruckig", "Ruckig (stops at via points)")):
            m = baselines["motions"].get(key)
            if m is not None:
                name = f"{label}, T = {_f(m.duration, 2)} s"
                out[name] = (m.t, np.stack([m.q, m.dq, m.ddq, m.dddq]))
                hidden.append(name)
                colors[name] = ROLE_COLORS[key]
    return out, hidden, colors


def _curves(case: Case, result: PlanResult, before, baselines, fig) -> str:
    from jerklib.outputs.plots import joint_derivative_figure

    motions, hidden, colors = _motions(result, before, baselines)
    limits = {"velocity": case.limits.velocity, "acceleration": case.limits.acceleration,
              "jerk": case.limits.jerk}
    paper_figs = {"angle": "5 / 9", "velocity": "6 / 10", "acceleration": "7 / 11",
                  "jerk": "8 / 12"}
    overlay = ("here each quantity has one figure with the case's unoptimized timing and ours "
               "overlaid" if before is not None else
               "here each quantity has one figure of our optimized timing (the case has no "
               "unoptimized reference timing)")
    parts = [
        "<p>The paper shows the unoptimized 30 s trajectory in Figures 5-8 and the optimized one "
        f"in Figures 9-12; {overlay}, one subplot per joint, and the limits as dashed lines. "
        "The jerk is continuous (a quintic B-spline is C⁴), and the velocity and acceleration "
        "take the case's boundary values at both ends (zero in the paper).</p>"
    ]
    notes = []
    if any(n.startswith("TOPP-RA") for n in hidden):
        notes.append("TOPP-RA's jerk (finite differences of a piecewise-constant acceleration) "
                     "is orders of magnitude above the limits and flattens the other curves")
    if any(n.startswith("Ruckig") for n in hidden):
        notes.append("Ruckig's path differs from the spline's because it stops at every via "
                     "point")
    if hidden:
        names = " and ".join(n.split(",")[0].split(" (")[0] for n in hidden)
        parts.append(f'<p class="note">The {names} motion{"s are" if len(hidden) > 1 else " is"}'
                     " in the legend but hidden: click the name to show it. "
                     + "; ".join(notes) + ".</p>")
    for i, (kind, idx) in enumerate((("angle", 0), ("velocity", 1), ("acceleration", 2),
                                     ("jerk", 3))):
        from jerklib.outputs.plots import KIND_LABELS, KIND_UNITS

        data = {name: (t, d[idx]) for name, (t, d) in motions.items()}
        title = (f"{KIND_LABELS[kind]} ({KIND_UNITS[kind]}), paper Figures {paper_figs[kind]}")
        parts.append(f"<h3>{i + 1}. {KIND_LABELS[kind]}</h3>")
        parts.append(fig(joint_derivative_figure(data, kind, limits=limits.get(kind),
                                                 title=title, hidden=hidden,
                                                 colors=colors)))
    if paper.is_paper_case(case) and before is not None and np.isclose(
            before.metrics.total_time, 30.0):
        parts.append(_paper_maxima(case, result, before, baselines))
    return "\n".join(parts)


def _paper_maxima(case: Case, result: PlanResult, before: Evaluation, baselines) -> str:
    """Per-joint maxima of the 30 s trajectory and ours next to the figures printed in the paper."""
    N = case.n_joints
    mb, ma = before.metrics, result.evaluation.metrics
    p10 = baselines["summary"].get("paper_table10") if baselines is not None else None
    header = ["joint", "max |q'| (deg/s), 30 s, jerklib",
              '<span class="printed">max speed, printed in the paper</span>',
              "max |q'''| (deg/s³), 30 s, jerklib", "max |q'''|, optimized, jerklib",
              '<span class="printed">max jerk "before optimization", printed</span>',
              '<span class="printed">max jerk "after optimization", printed</span>']
    if p10 is not None:
        header.append("max |q'''| at the printed Table 10 intervals, jerklib")
    rows = []
    for j in range(N):
        row = [f"joint {j + 1}", _f(mb.max_velocity[j], 3), _f(paper.MAX_SPEED_30S[j], 2),
               _f(mb.max_jerk[j], 3), _f(ma.max_jerk[j], 3),
               _f(paper.MAX_JERK_BEFORE_PRINTED[j], 3), _f(paper.MAX_JERK_AFTER_PRINTED[j], 3)]
        if p10 is not None:
            row.append(_f(p10["max_jerk"][j], 3))
        rows.append(row)
    dv = np.abs(mb.max_velocity - paper.MAX_SPEED_30S)
    da = np.abs(mb.max_jerk - paper.MAX_JERK_AFTER_PRINTED)
    same = [j + 1 for j in range(N) if da[j] < 5e-4]
    larger = [j + 1 for j in range(N) if ma.max_jerk[j] > mb.max_jerk[j]]
    text = (f"<p>Maximum joint speeds of the 30 s trajectory agree with the paper's printed "
            f"values to within {_f(dv.max(), 3)} °/s. The paper's \"maximum jerk after "
            f"optimization\" figures coincide with jerklib's <em>unoptimized</em> 30 s trajectory"
            f" on joint{'s' if len(same) != 1 else ''} {', '.join(map(str, same)) or 'none'} "
            f"(to three decimals; largest difference {_f(da.max(), 3)} °/s³), and its \"before\" "
            f"figures match neither timing. An optimized timing's jerk cannot equal the 30 s "
            f"trajectory's: ours is larger on joint{'s' if len(larger) != 1 else ''} "
            f"{', '.join(map(str, larger)) or 'none'}.</p>")
    return "<h3>Maxima beside the paper's printed values</h3>" + text + html_table(header, rows)


def _limits(case: Case, result: PlanResult, before) -> str:
    N = case.n_joints
    evs = ([("before", before)] if before is not None else []) + [("after", result.evaluation)]
    maxima = {"velocity": "max_velocity", "acceleration": "max_acceleration", "jerk": "max_jerk"}
    units = {"velocity": "deg/s", "acceleration": "deg/s²", "jerk": "deg/s³"}
    header_rows = [[("", 1)] + [(f"{k} ({units[k]})", 1 + len(evs)) for k in KINDS]]
    header = ["joint"]
    for _ in KINDS:
        header += ["limit"] + [f"max {name} (% of limit)" for name, _ in evs]
    rows, classes = [], []
    for j in range(N):
        row, cls = [f"joint {j + 1}"], [""]
        for k in KINDS:
            row.append(f"{getattr(case.limits, k)[j]:g}")
            cls.append("")
            for _, ev in evs:
                u = float(ev.utilization[k][j])
                row.append(f"{_f(getattr(ev.metrics, maxima[k])[j], 3)} ({_f(100 * u, 1)} %)")
                cls.append("over" if u > 1 + 1e-9 else ("at" if u >= 0.995 else ""))
        rows.append(row)
        classes.append(cls)
    which = ("before (the case's unoptimized timing) and after optimization"
             if before is not None else "of the optimized timing")
    return (
        f"<p>Exact maxima of |q'|, |q''| and |q'''| per joint {which}, over the whole "
        "trajectory (from the roots of the derivative polynomials, not from samples), with their "
        "ratio to the limit. Cells above 100 % are red, cells from 99.5 % to 100 % (a limit "
        "that binds) yellow.</p>"
        + html_table(header, rows, classes, header_rows=header_rows)
    )


def _baselines(case: Case, result: PlanResult, before, baselines) -> str:
    if baselines is None:
        return ("<p>Baselines were skipped (<code>--no-baselines</code>): no reference optimum, "
                "minimum time, TOPP-RA, Ruckig or Pareto front.</p>")
    s = baselines["summary"]
    N = case.n_joints
    m = result.evaluation.metrics
    entries = [(f"ours: {_e(result.settings.algorithm)}", {
        "total_time": float(m.total_time), "max_jerk": m.max_jerk.tolist(),
        "mean_jerk_squared": result.evaluation.mean_jerk_squared, "feasible": result.feasible,
        "wall_time_s": result.wall_time_s}, "Eq. (1) with penalties, then the exact check")]
    if before is not None:
        entries.append(("unoptimized (case reference)", {
            "total_time": float(before.metrics.total_time),
            "max_jerk": before.metrics.max_jerk.tolist(),
            "mean_jerk_squared": before.mean_jerk_squared, "feasible": before.feasible,
            "wall_time_s": None}, "the case's reference_intervals"))
    described = {
        "reference_optimum": ("exact optimum of Eq. (1)",
                              "multi-start SLSQP, exact maxima as constraints"),
        "min_time": ("minimum time, this spline family", "SLSQP: min Σt<sub>i</sub>, every "
                                                         "limit held"),
        "toppra": ("TOPP-RA", "time-optimal on the 30 s spline's path, v and a limits only"),
        "ruckig": ("Ruckig", "jerk-limited, stops at every via point"),
        "paper_table10": ('<span class="printed">paper Table 10 intervals</span>',
                          "the printed intervals, evaluated by jerklib"),
    }
    for key, (label, how) in described.items():
        if key in s:
            method = s[key].get("method")
            entries.append((label, s[key], _e(method) if method else how))
    header = (["timing", "T (s)"] + [f"max|q'''| J{j + 1}" for j in range(N)]
              + ["Σ∫q'''²dt / T (deg²/s⁶)", "feasible", "wall time (s)"])
    rows, classes = [], []
    jl = case.limits.jerk
    for label, e, _how in entries:
        mj = np.asarray(e["max_jerk"], dtype=float)
        row = [label, _f(e["total_time"], 3)] + [_g(x, 4) for x in mj]
        cls = ["", ""] + ["over" if x > lim * (1 + 1e-9) else "" for x, lim in zip(mj, jl,
                                                                                   strict=True)]
        row += [_g(e["mean_jerk_squared"], 4), _yes(e["feasible"]),
                _g(e["wall_time_s"], 3) if e["wall_time_s"] else "—"]
        cls += ["", "", ""]
        rows.append(row)
        classes.append(cls)
    notes = ["<p>Maxima of |q'''| per joint in deg/s³; cells above the joint's jerk limit are "
             "red. The figures are exact (polynomial roots for the splines, the jerk-limited "
             "phases for Ruckig) except TOPP-RA's, which come from its sampled motion.</p>",
             "<ul>"]
    notes += [f"<li><b>{label}</b>: {how}.</li>" for label, _, how in entries]
    if "toppra" in s:
        tp = s["toppra"]
        step = tp.get("jerk_fd_step")
        notes.append(
            f"<li>TOPP-RA (T = {_f(tp['total_time'], 3)} s) is the time-optimal lower bound along "
            "the unoptimized spline's geometric path under the velocity and acceleration limits; "
            "it has no jerk constraint. Its acceleration is piecewise constant over the path "
            "grid, so its true jerk is unbounded: the jerk figures shown are finite differences"
            + (f" at a {_f(1000 * float(step), 2)} ms step" if step is not None else "")
            + " and grow as the step shrinks.</li>")
    if "ruckig" in s:
        notes.append(
            f"<li>Ruckig (community edition, T = {_f(s['ruckig']['total_time'], 3)} s) holds every"
            " limit including jerk but must stop at each via point; passing through them without "
            "stopping needs Ruckig Pro. Its jerk is bang-bang at the limits, so its mean squared "
            "jerk is large.</li>")
    if "min_time" in s:
        notes.append(
            f"<li>The minimum time within this spline family with all limits held is "
            f"{_f(s['min_time']['total_time'], 3)} s.</li>")
    notes.append("</ul>")
    return html_table(header, rows, classes) + "\n".join(notes)


def _pareto(case: Case, result: PlanResult, before, baselines, fig) -> str:
    from jerklib.outputs.plots import pareto_figure

    if baselines is None:
        return "<p>Not computed (<code>--no-baselines</code>).</p>"
    s = baselines["summary"]
    pts = {f"ours ({result.settings.algorithm})": (float(result.evaluation.metrics.total_time),
                                                   result.evaluation.mean_jerk_squared)}
    labels = {"reference_optimum": "exact optimum of Eq. (1)", "min_time": "minimum time",
              "paper_table10": "paper Table 10 intervals (evaluated)", "ruckig": "Ruckig",
              "toppra": "TOPP-RA (finite-difference jerk; unbounded in truth)"}
    for key, label in labels.items():
        if key in s:
            pts[label] = (s[key]["total_time"], s[key]["mean_jerk_squared"])
    if before is not None:
        pts["unoptimized"] = (float(before.metrics.total_time), before.mean_jerk_squared)
    front = s["pareto_front"]
    text = (f"<p>Each point of the front minimizes the mean squared jerk Σⱼ∫qⱼ'''²dt/T at a fixed "
            f"total time with every limit held ({len(front['total_time'])} points, from the "
            f"minimum time {_f(min(front['total_time']), 2)} s to "
            f"{_f(max(front['total_time']), 2)} s). Eq. (1) picks one point of it by its "
            f"weights; timings above the front waste jerk for their time.")
    if "toppra" in s:
        text += (f" TOPP-RA (T = {_f(s['toppra']['total_time'], 2)} s) is drawn at its "
                 f"finite-difference Σ∫q'''²/T ≈ {_g(s['toppra']['mean_jerk_squared'], 3)} "
                 f"(1.5 ms step): its acceleration jumps at grid points, so the true value is "
                 f"unbounded, and it ignores the jerk limits, so it lies off the front.")
    if "paper_table10" in s:
        p10 = s["paper_table10"]
        T10 = p10["total_time"]
        fT = np.asarray(front["total_time"])
        fJ = np.asarray(front["mean_jerk_squared"])
        if fT.min() <= T10 <= fT.max():
            J_front = float(np.interp(T10, fT, fJ))
            text += (f" At the paper's T = {_f(T10, 2)} s the front reaches "
                     f"≈ {_f(J_front, 1)} (linear interpolation between front points) against "
                     f"{_f(p10['mean_jerk_squared'], 1)} for the printed intervals, "
                     f"{_f(100 * (1 - J_front / p10['mean_jerk_squared']), 0)} % less.")
    return text + "</p>" + fig(pareto_figure(front, pts))


def _convergence(result: PlanResult, baselines, fig) -> str:
    from jerklib.outputs.plots import convergence_figure

    h = np.asarray(result.optimizer.history, dtype=float)
    ref = baselines["summary"]["reference_optimum"]["objective"] if baselines is not None else None
    text = (f"<p>Best penalised objective of the {_e(result.settings.algorithm)} population per "
            f"iteration ({h.size} iterations of {result.settings.population}; final "
            f"{_f(h[-1], 4)})." + (f" The dotted line is the exact optimum f = {_f(ref, 4)}."
                                    if ref is not None else "") + "</p>")
    return text + fig(convergence_figure({result.settings.algorithm: h}, reference=ref))


def _toolpath(case: Case, result: PlanResult, before, baselines, fig) -> str:
    from jerklib.kinematics import tool_pose
    from jerklib.outputs.plots import tool_path_figure

    if case.robot is None:
        return "<p>The case has no robot, so there is no tool path.</p>"
    motions, _, colors = _motions(result, before, baselines)
    q = {name: d[0] for name, (_, d) in motions.items()}
    end = tool_pose(case.robot, case.via_points[-1])[:3, 3]
    extra = []
    if before is not None:
        extra.append("The optimized and unoptimized splines pass through the same via points but "
                     "differ in between, because the interval times shape the spline.")
    if any(n.startswith("TOPP-RA") for n in q):
        extra.append("TOPP-RA retimes the unoptimized path (same curve).")
    if any(n.startswith("Ruckig") for n in q):
        extra.append("Ruckig takes its own curves between its stops at the via points.")
    text = ("<p>The tool position from forward kinematics (standard DH) along each motion, "
            "with the via points and the arm at the start and end configurations. "
            + " ".join(extra) + " Final tool position: x, y, z = "
            f"{', '.join(_f(v, 1) for v in end)} mm.</p>")
    return text + fig(tool_path_figure(case.robot, q, via_points=case.via_points,
                                       colors=colors))


def build_report(case: Case, result: PlanResult, before: Evaluation | None,
                 baselines: dict | None) -> str:
    """The report page of ``jerklib plan``.

    Parameters
    ----------
    case : Case
    result : PlanResult
        The plan (``jerklib.planning.plan``).
    before : Evaluation or None
        The case's unoptimized timing (``reference_intervals``), if it has one.
    baselines : dict or None
        ``jerklib.outputs.baselines_for``'s return, or None (``--no-baselines``).

    Returns
    -------
    str
        A complete HTML document with plotly.js inlined once and no external resources.
    """
    from plotly.offline import get_plotlyjs

    fig = _Figures()
    body = {
        "summary": _summary(case, result, before, baselines),
        "timing": _timing(case, result, before, baselines),
        "curves": _curves(case, result, before, baselines, fig),
        "limits": _limits(case, result, before),
        "baselines": _baselines(case, result, before, baselines),
        "pareto": _pareto(case, result, before, baselines, fig),
        "convergence": _convergence(result, baselines, fig),
    }
    if case.robot is not None:
        body["toolpath"] = _toolpath(case, result, before, baselines, fig)
    title = f"jerklib plan: {case.name or 'case'}"
    nav = " ".join(f'<a href="#{k}">{_e(SECTIONS[k])}</a>' for k in body)
    sections = "\n".join(f'<section id="{k}"><h2>{_e(SECTIONS[k])}</h2>\n{v}\n</section>'
                         for k, v in body.items())
    source = f" from <code>{_e(case.source)}</code>" if case.source else ""
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{_e(title)}</title>
<style>{CSS}</style>
<script type="text/javascript">{get_plotlyjs()}</script>
</head>
<body>
<main>
<h1>{_e(title)}</h1>
<p class="note">Time-jerk optimal interval times for a quintic B-spline through the via points
(Section IV.B of the paper), computed by jerklib {_e(jerklib.__version__)}{source}. Numbers in
<span class="printed">italic headings</span> are printed in the paper; everything else is
jerklib's own computation. Units: degrees, seconds, millimetres.</p>
<nav>{nav}</nav>
{sections}
</main>
</body>
</html>
"""
