"""The self-contained HTML report of ``jerklib plan`` (``report.html``): a model and a template.

``report_model(case, result, before, baselines)`` decides what the page says: sections of
prose, key-value rows, tables and figures, as frozen dataclasses of plain strings (numbers
already formatted) and plotly figure divs. ``render(model)`` turns the model into HTML with the
Jinja2 template ``templates/report.html.j2`` (autoescaped; the CSS is
``templates/report.css.j2``, inlined). ``build_report`` is the two in a row.

The page opens offline: plotly.js is inlined once in the head, every figure is a ``div`` with
its data, and there are no external scripts, stylesheets or fonts. Every number comes from the
arguments (computed by jerklib) or from ``jerklib.paper``, where it is marked "printed" (italic
on the page); what the report says about the paper's own numbers (Table 10's total, the
printed maxima, Table 10 against the optimum) comes from ``jerklib.paper.checks``. Sections
follow the paper's Section IV.B: the case's inputs (Tables 7-9), the interval times (Table
10), the joint curves (Figures 5-12), the limits, the baselines, the Pareto front, the
convergence and the tool path (Figure 4). Every method is drawn in one colour and marker,
``jerklib.outputs.style.METHODS``, as in the notebooks and the recording. Tables are laid out
to fit a 1024 px wide window.

Choices: figures are the only pre-rendered HTML in the model (plotly's ``to_html`` divs, whose
JSON escapes ``<``); every other string, including the case's name and source path, algorithm
names, baseline methods and error messages, is text that the template escapes. Inline meaning
(a bold figure, a number printed in the paper, a subscript, a yes/no badge) is data
(``Styled``, ``bool``) that the template maps to markup.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

import jerklib
from jerklib import paper
from jerklib.baselines import Baselines, BaselineSummary
from jerklib.baselines.summary import BaselineFailure
from jerklib.case import Case
from jerklib.evaluation import Evaluation
from jerklib.limits import KINDS, UNITS
from jerklib.motion import Motion
from jerklib.objective import TimeJerkObjective
from jerklib.outputs.style import METHODS
from jerklib.paper.checks import PaperCheck
from jerklib.planning import PlanResult
from jerklib.urdf import UrdfRobot

__all__ = ["PAPER_REFERENCES", "SECTIONS", "Figure", "Heading", "Items", "KeyValues",
           "Paragraph", "ReportDraft", "ReportModel", "Section", "Styled", "Table",
           "build_report", "comparison_rows", "draft_curves", "draft_report", "drafted_with",
           "finish_report", "render", "report_model", "section_titles", "write_report"]

SECTIONS = {
    "summary": "Summary",
    "inputs": "The case",
    "timing": "Interval times",
    "curves": "Joint curves",
    "limits": "Limit utilization",
    "baselines": "Baselines",
    "pareto": "Pareto front",
    "convergence": "Convergence",
    "toolpath": "Tool path",
}
"""Section key (the page anchor) -> title, in page order (``section_titles``)."""

PAPER_REFERENCES = {"inputs": "Tables 7-9", "timing": "Table 10", "curves": "Figures 5-12",
                    "toolpath": "Figure 4"}
"""The paper's tables and figures each section corresponds to, named on the paper's own case
only: another case's report has no Table 7."""


def section_titles(paper_case: bool) -> dict[str, str]:
    """Section key -> title, with the paper's table and figure numbers when ``paper_case``."""
    return {k: f"{t} ({PAPER_REFERENCES[k]})" if paper_case and k in PAPER_REFERENCES else t
            for k, t in SECTIONS.items()}

TEMPLATE = "report.html.j2"

# ------------------------------------------------------------------------------ the model


@dataclass(frozen=True)
class Styled:
    """Inline text with a meaning the template renders.

    ``style`` is "strong" (the figure that matters in a row), "printed" (a number or label
    printed in the paper), "sub" (a subscript) or "code".
    """

    text: str
    style: str

    STYLES: ClassVar[tuple[str, ...]] = ("strong", "printed", "sub", "code")

    def __post_init__(self):
        if self.style not in self.STYLES:
            raise ValueError(f"style must be one of {', '.join(self.STYLES)}, got {self.style!r}")


# Text of a cell, a value or a label: a str, a bool (a yes/no badge), a Styled, or a tuple of
# those, concatenated.
Text = str | bool | Styled | tuple


@dataclass(frozen=True)
class Paragraph:
    """A paragraph of prose, plain text; ``note`` for the smaller grey kind."""

    text: str
    note: bool = False
    kind: ClassVar[str] = "paragraph"


@dataclass(frozen=True)
class Heading:
    """A sub-heading inside a section."""

    text: str
    kind: ClassVar[str] = "heading"


@dataclass(frozen=True)
class KeyValues:
    """Rows of (key, value) pairs."""

    rows: tuple[tuple[str, Text], ...]
    kind: ClassVar[str] = "keyvalues"


@dataclass(frozen=True)
class Table:
    """A table of plain values.

    Attributes
    ----------
    header : tuple of Text
        Column headings.
    rows : tuple of tuple of Text
        Cells; the first column is a label. A row shorter than ``header`` has its last cell
        spanning the remaining columns (a failed baseline's reason).
    marks : tuple of tuple of str, optional
        Per cell, same shape as ``rows``: "over" (above its limit), "at" (a limit that binds)
        or "".
    groups : tuple of (str, int)
        A heading row above ``header``: (text, number of columns) cells; empty for none.
    """

    header: tuple[Text, ...]
    rows: tuple[tuple[Text, ...], ...]
    marks: tuple[tuple[str, ...], ...] | None = None
    groups: tuple[tuple[str, int], ...] = ()
    kind: ClassVar[str] = "table"


@dataclass(frozen=True)
class Items:
    """A bulleted list of (label, text); an empty label gives a plain item."""

    items: tuple[tuple[Text, str], ...]
    kind: ClassVar[str] = "items"


@dataclass(frozen=True)
class Figure:
    """A plotly figure as its ``div`` (``Figure.to_html`` without plotly.js): the one piece of
    pre-rendered HTML in the model."""

    html: str
    kind: ClassVar[str] = "figure"


Block = Paragraph | Heading | KeyValues | Table | Items | Figure


@dataclass(frozen=True)
class Section:
    key: str
    title: str
    blocks: tuple[Block, ...]


@dataclass(frozen=True)
class ReportModel:
    """Everything the page shows.

    Attributes
    ----------
    title : str
    source : str
        The case file the plan was read from ("" when none).
    version : str
        jerklib's version.
    sections : tuple of Section
        In page order, keys from ``SECTIONS``.
    paper_case : bool
        The paper's own case: the page then marks the paper's printed numbers.
    """

    title: str
    source: str
    version: str
    sections: tuple[Section, ...]
    paper_case: bool = False

    def section(self, key: str) -> Section:
        """The section ``key``; KeyError when the page has none."""
        for s in self.sections:
            if s.key == key:
                return s
        raise KeyError(key)


# ------------------------------------------------------------------------------ helpers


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


def _short(x) -> str:
    """Four significant digits, with a short exponent for large numbers ("1.674e4")."""
    text = _g(x, 4)
    return text.replace("e+0", "e").replace("e+", "e")


def _b(text: str) -> Styled:
    return Styled(text, "strong")


def _printed(text: str) -> Styled:
    return Styled(text, "printed")


def _sub(text: str) -> Styled:
    return Styled(text, "sub")


def _joints(numbers) -> str:
    """"s 1, 2, 4" or " 3" or "s none": the tail of "joint" for a list of joint numbers."""
    return f"{'s' if len(numbers) != 1 else ''} {', '.join(map(str, numbers)) or 'none'}"


class _Figures:
    """Renders figures as divs with ids fig1, fig2, ... (after ``count`` made elsewhere);
    plotly.js goes once into the head."""

    def __init__(self, count: int = 0):
        self.count = count

    def __call__(self, fig) -> Figure:
        """A ``plotly.graph_objects.Figure``, or plotly's plain figure data (a dict, rendered
        as it is)."""
        import plotly.io as pio

        self.count += 1
        return Figure(pio.to_html(fig, validate=False, full_html=False, include_plotlyjs=False,
                                  include_mathjax=False, div_id=f"fig{self.count}",
                                  default_width="100%",
                                  config={"displaylogo": False, "responsive": True}))


def _label_ours(result: PlanResult) -> str:
    T = result.evaluation.metrics.total_time
    return f"optimized ({result.algorithm}, T = {_f(T, 2)} s)"


def _label_before(before: Evaluation) -> str:
    return f"unoptimized (T = {_f(before.metrics.total_time, 2)} s)"


def _failed(entry: BaselineFailure) -> str:
    return f"not computed: {entry.error}" if entry.skipped else f"failed: {entry.error}"


def _entries(baselines: Baselines | None) -> dict:
    return dict(baselines.entries) if baselines is not None else {}


ROLE_COLORS = {"before": METHODS["unoptimized"].color, "ours": METHODS["optimized"].color,
               "toppra": METHODS["toppra"].color,
               "ruckig_stops": METHODS["ruckig_stops"].color}
EXTERNAL_LABELS = {"toppra": "TOPP-RA", "ruckig_stops": "Ruckig (stops at via points)"}
SHOWN_MOTIONS = tuple(EXTERNAL_LABELS)
"""The baselines whose sampled motions the report draws (``Baselines.with_motions``)."""


def _motions(result: PlanResult, before, baselines):
    """Sampled motions for the figures: ``({label: Motion}, hidden labels, {label: colour})``."""
    from jerklib.outputs.plots import motion_samples

    out: dict[str, Motion] = {}
    hidden, colors = [], {}
    if before is not None:
        out[_label_before(before)] = motion_samples(before.trajectory)
        colors[_label_before(before)] = ROLE_COLORS["before"]
    out[_label_ours(result)] = motion_samples(result.evaluation.trajectory)
    colors[_label_ours(result)] = ROLE_COLORS["ours"]
    for key, label in EXTERNAL_LABELS.items():
        s = baselines.get(key) if baselines is not None else None
        if s is not None and s.motion is not None:
            name = f"{label}, T = {_f(s.motion.duration, 2)} s"
            out[name] = s.motion
            hidden.append(name)
            colors[name] = ROLE_COLORS[key]
    return out, hidden, colors


# ------------------------------------------------------------------------------ paper checks


@dataclass(frozen=True)
class _Paper:
    """The checks of the paper's printed numbers that the report shows, each computed by
    ``jerklib.paper.checks`` (the one place that computes them)."""

    total: PaperCheck  # table10_total
    speed: PaperCheck  # max_speed_30s
    jerk_after: PaperCheck  # max_jerk_after
    jerk_before: PaperCheck  # max_jerk_before
    eq22: PaperCheck | None  # eq22_position; with the case's robot only
    optimality: PaperCheck | None  # table10_optimality; with the baselines only


def _paper(case: Case, result: PlanResult, baselines: Baselines | None) -> _Paper | None:
    """The paper checks on the paper's case, None on any other.

    ``table10_optimality`` needs an exact optimum: it reuses the baselines' (under the plan's
    weights) and their Pareto front, and is left out without them (``--no-baselines``
    computes no optimum).
    """
    from jerklib.paper import checks

    if not paper.is_paper_case(case):
        return None
    ref = baselines.get("reference_optimum") if baselines is not None else None
    optimality = None
    if ref is not None:
        optimality = checks.table10_optimality(case, reference=ref, front=baselines.front,
                                               weights=result.weights)
    return _Paper(total=checks.table10_total(), speed=checks.max_speed_30s(case),
                  jerk_after=checks.max_jerk_after(case),
                  jerk_before=checks.max_jerk_before(case),
                  eq22=checks.eq22_position(case) if case.robot is not None else None,
                  optimality=optimality)


# ------------------------------------------------------------------------------ sections


def _summary(case: Case, result: PlanResult, before, baselines) -> tuple[Block, ...]:
    r = result
    m = r.evaluation.metrics
    w = r.weights
    params = ", ".join(f"{k} = {v:g}" for k, v in sorted(r.params.items())) or "none"
    kind, j, u = r.evaluation.binding()
    rows = [
        ("case", case.name or "(unnamed)"),
        ("algorithm", f"{r.algorithm} (parameters: {params})"),
        *([("trajectory family", "free_states: "
             f"{r.free_states.states.pieces} quintic pieces per interval, the via-point "
             "velocities and accelerations free (jerklib.free_states), C2")]
          if r.free_states is not None else []),
        *([("seed", str(r.settings.seed)),
           ("starts × iterations", f"{r.optimizer.params['starts']} starts, "
                                   f"{int(r.optimizer.nit)} SLSQP iterations in all "
                                   f"({int(r.optimizer.nfev)} evaluations with exact "
                                   "gradients)")]
          if r.optimizer is not None and r.optimizer.algorithm == "slsqp" else
          [("seed", str(r.settings.seed)),
           ("population × iterations", f"{r.settings.population} × {r.settings.iterations} "
                                       f"({int(r.optimizer.nfev)} objective evaluations)")]
          if r.optimizer is not None else
          [("requested duration", f"{_f(r.requested_duration, 6)} s (no metaheuristic ran: "
                                  "SLSQP's minimum-jerk timing of that total)")]),
        *([("polish", f"SLSQP with exact gradients from the {r.algorithm} result: objective "
                      f"{_f(r.polish['before']['objective'], 6)} → "
                      f"{_f(r.polish['after']['objective'], 6)}, T "
                      f"{_f(r.polish['before']['total_time'], 4)} → "
                      f"{_f(r.polish['after']['total_time'], 4)} s ("
                      + ("the polished point is kept" if r.polish["improved"]
                         else f"not better: the {r.algorithm} result is kept") + ")")]
          if r.polish is not None else []),
        ("optimizer wall time", f"{_f(r.wall_time_s, 3)} s"),
        ("weights", ("K", _sub("T"), f" = {w.k_t:g}, K", _sub("J"),
                     f" = {w.k_j:g}, elastic ∂ = {w.elastic:g}, penalty a", _sub("1..3"),
                     f" = {', '.join(f'{p:g}' for p in w.penalty)}")),
        ("interval bounds", f"[{w.interval_bounds[0]:g}, {w.interval_bounds[1]:g}] s"),
        ("objective f (Eq. 1)", (_b(_f(r.objective_value, 4)),
                                 f" = time term {_f(r.terms['time'], 4)} + jerk term "
                                 f"{_f(r.terms['jerk'], 4)} + penalty {_g(r.terms['penalty'])}")),
        ("total time T", (_b(f"{_f(m.total_time, 3)} s"),
                          f" (intervals {', '.join(_f(h, 3) for h in r.evaluation.intervals)} s)")),
        ("feasible (exact check of every limit)", r.feasible),
        ("most-utilized limit", f"{kind} of joint {j + 1} at {_f(100 * u, 1)} %"),
        ("repair", "none (the optimizer's best point met every limit)" if r.repair_scale == 1
         else f"stretched uniformly in time by ×{_f(r.repair_scale, 5)} to meet the limits"),
    ]
    ref = _entries(baselines).get("reference_optimum")
    if isinstance(ref, BaselineSummary) and ref.details.get("gap_percent") is None:
        rows.append(("gap to the exact optimum",
                     f"n/a ({ref.details.get('gap_note', 'no finite gap')})"))
    elif isinstance(ref, BaselineSummary):
        rows.append(("gap to the exact optimum",
                     (_b(f"{_g(ref.details['gap_percent'], 3)} %"),
                      f" (SLSQP reference optimum f = {_f(ref.objective, 4)}, "
                      f"T = {_f(ref.total_time, 3)} s)")))
    elif isinstance(ref, BaselineFailure):
        rows.append(("gap to the exact optimum", f"not computed: the reference optimum "
                                                 f"{_failed(ref)}"))
    else:
        rows.append(("gap to the exact optimum", "not computed (run without --no-baselines)"))
    if before is not None:
        rows.append(("unoptimized timing", (f"T = {_f(before.metrics.total_time, 3)} s, "
                                            "feasible ", before.feasible)))
    intro = ("The interval times between the via points are optimised for Eq. (1), the "
             "weighted sum of total time and mean squared jerk with penalties on exceeded "
             "limits, and the resulting quintic B-spline is checked exactly against every "
             "velocity, acceleration and jerk limit.")
    if r.free_states is not None:
        intro = ("The free_states family (quintic pieces through the via points, their "
                 "velocities and accelerations free) is optimised by SLSQP with every limit as a "
                 "constraint, and the result is checked exactly against every limit.")
    return (Paragraph(intro), KeyValues(tuple(rows)))


def _inputs(case: Case, pp) -> tuple[Block, ...]:
    """The case as read: the robot (Table 7), the via points (Table 8), the limits (Table 9)."""
    def ref(table: str) -> str:  # the paper's numbering, on its own case only
        return f" ({table})" if pp is not None else ""

    N = case.n_joints
    blocks: list[Block] = [Paragraph(
        "What the plan was computed from, as read from the case file"
        + (" (the paper's Tables 7-9)." if pp is not None else ".")
        + " Angles in degrees, lengths in millimetres.")]
    if isinstance(case.robot, UrdfRobot):
        r = case.robot
        payload = (f"; payload {r.payload_mass:g} kg at {list(r.payload_com)} mm in the tip "
                   "frame" if r.payload_mass else "")
        blocks += [Heading("Robot: URDF (pinocchio)"),
                   Paragraph(f"{r.name or 'URDF robot'}: {r.urdf}, tool frame {r.tip!r}"
                             + (f", base frame {r.base!r}" if r.base else "") + payload + "."),
                   Table(("joint", "URDF joint"),
                         tuple((f"joint\u00a0{j + 1}", r.joint_names[j]) for j in range(N)))]
    elif case.robot is not None:
        r = case.robot
        offset = r.offset if r.offset is not None else (0.0,) * N
        blocks += [Heading(f"Robot: standard DH parameters{ref('Table 7')}"),
                   Table(("joint", "a (mm)", "α (°)", "d (mm)", "θ offset (°)"),
                         tuple((f"joint\u00a0{j + 1}", f"{r.a[j]:g}", f"{r.alpha[j]:g}",
                                f"{r.d[j]:g}", f"{offset[j]:g}") for j in range(N)))]
    vp = np.asarray(case.via_points, dtype=float)
    blocks += [Heading(f"Via points{ref('Table 8')}, joint angles (°)"),
               Table(("via point", *(f"joint\u00a0{j + 1}" for j in range(N))),
                     tuple((f"P{i}", *(f"{v:g}" for v in vp[i])) for i in range(vp.shape[0])))]
    lim = case.limits
    header = ["joint", *(f"{k} ({UNITS[k]})" for k in KINDS)]
    if lim.position is not None:
        header.append(f"position range ({UNITS['position']})")
    if lim.torque is not None:
        header.append(f"torque ({UNITS['torque']})")
    rows = []
    for j in range(N):
        row = [f"joint\u00a0{j + 1}", *(f"±{lim.of(k)[j]:g}" for k in KINDS)]
        if lim.position is not None:
            row.append(f"[{lim.position[j, 0]:g}, {lim.position[j, 1]:g}]")
        if lim.torque is not None:
            row.append(f"±{lim.torque[j]:g}")
        rows.append(tuple(row))
    blocks += [Heading(f"Limits{ref('Table 9')}"),
               Table(tuple(header), tuple(rows))]
    return tuple(blocks)


def _timing(case: Case, result: PlanResult, before, baselines, pp) -> tuple[Block, ...]:
    n = case.n_intervals
    obj = TimeJerkObjective(case, result.weights)
    cols = []  # (heading, intervals, f, J, feasible)
    if before is not None:
        cols.append(("unoptimized (case reference)", before.intervals,
                     float(obj(before.intervals[None])[0]), before.mean_jerk_squared,
                     before.feasible))
    cols.append((f"ours: {result.algorithm}", result.evaluation.intervals,
                 result.objective_value, result.evaluation.mean_jerk_squared, result.feasible))
    ref = baselines.get("reference_optimum") if baselines is not None else None
    p10 = baselines.get("paper_table10") if baselines is not None else None
    if ref is not None:
        cols.append(("exact optimum (SLSQP)", ref.intervals, ref.objective,
                     ref.mean_jerk_squared, ref.feasible))
    if pp is not None:
        table10 = pp.total.values
        cols.append((_printed("paper, Table 10 (printed in the paper)"), table10["intervals"],
                     p10.objective if p10 else None, p10.mean_jerk_squared if p10 else None,
                     p10.feasible if p10 else None))
    header = ("interval", *(c[0] for c in cols))
    rows = [(("t", _sub(str(i + 1)), " (s)"), *(_f(c[1][i], 2) for c in cols))
            for i in range(n)]
    total = ["total T (s)"] + [_b(_f(np.sum(c[1]), 2)) for c in cols]
    if pp is not None:
        total[-1] = (_b(_f(table10["sum"], 2)), " (sum); ",
                     _printed(f"printed total {table10['printed_total']:.2f}"))
    rows.append(tuple(total))
    na = "n/a"
    rows.append(("f (Eq. 1), evaluated by jerklib",
                 *(_f(c[2], 3) if c[2] is not None else na for c in cols)))
    rows.append(("Σ∫q'''²dt / T (deg²/s⁶)",
                 *(_f(c[3], 2) if c[3] is not None else na for c in cols)))
    rows.append(("feasible", *(bool(c[4]) if c[4] is not None else na for c in cols)))
    blocks = [
        Paragraph("Our interval times beside the case's unoptimized timing and the exact optimum "
                  "of the same objective (multi-start SLSQP with the exact maxima as "
                  "constraints). The rows below the total are jerklib's exact evaluation of each "
                  "column's intervals under the weights of this run."),
        Table(header, tuple(rows)),
    ]
    if pp is not None:
        txt = (f"The paper's optimized intervals sum to {_f(table10['sum'], 2)} s, not the "
               f"{table10['printed_total']:.2f} s printed as their total. {pp.total.note}")
        if pp.optimality is not None:
            v = pp.optimality.values
            txt += (f" Evaluated exactly, the printed intervals give f = {_f(v['objective'], 3)}"
                    f" against the exact optimum's {_f(v['optimum_objective'], 3)} "
                    f"(T = {_f(v['optimum_total_time'], 2)} s) and ours "
                    f"{_f(result.objective_value, 3)}: the paper's IWOA-PSO result is not the "
                    f"optimum of its own objective (with the elastic coefficient "
                    f"∂ = {v['elastic']:g}, which the paper does not give).")
        blocks.append(Paragraph(txt))
    return tuple(blocks)


def _curves(case: Case, result: PlanResult, before, baselines, pp, fig) -> tuple[Block, ...]:
    from jerklib.outputs.plots import KIND_INDEX, KIND_LABELS, KIND_UNITS, joint_derivative_spec

    motions, hidden, colors = _motions(result, before, baselines)
    paper_figs = {"angle": "5 / 9", "velocity": "6 / 10", "acceleration": "7 / 11",
                  "jerk": "8 / 12"}
    overlay = ("here each quantity has one figure with the case's unoptimized timing and ours "
               "overlaid" if before is not None else
               "here each quantity has one figure of our optimized timing (the case has no "
               "unoptimized reference timing)")
    paper_note = ("The paper shows the unoptimized 30 s trajectory in Figures 5-8 and the "
                  f"optimized one in Figures 9-12; {overlay}" if pp is not None else
                  overlay[0].upper() + overlay[1:])
    blocks: list[Block] = [Paragraph(
        f"{paper_note}, one subplot per joint, the via points marked on the angles. "
        "Each subplot is scaled to its curves; its title gives the joint's limit and "
        "the peak's share of it, and the dashed limit lines come into view where the peak "
        "reaches 60 % of the limit. "
        "The jerk is continuous (a quintic B-spline is C⁴), and the velocity and acceleration "
        "take the case's boundary values at both ends (zero in the paper).")]
    notes = []
    if any(n.startswith("TOPP-RA") for n in hidden):
        notes.append("TOPP-RA's jerk (finite differences of a piecewise-constant acceleration) "
                     "is orders of magnitude above the limits and flattens the other curves")
    if any(n.startswith("Ruckig") for n in hidden):
        notes.append("Ruckig's path differs from the spline's because it stops at every via "
                     "point")
    if hidden:
        names = " and ".join(n.split(",")[0].split(" (")[0] for n in hidden)
        blocks.append(Paragraph(
            f"The {names} motion{'s are' if len(hidden) > 1 else ' is'} in the legend but "
            "hidden: click the name to show it. " + "; ".join(notes) + ".", note=True))
    via = {}
    for name, ev in ((_label_ours(result), result.evaluation),
                     *(((_label_before(before), before),) if before is not None else ())):
        knots = np.r_[0.0, np.cumsum(ev.intervals)]
        via[name] = (knots, ev.trajectory(knots))
    for i, kind in enumerate(("angle", "velocity", "acceleration", "jerk")):
        data = {name: (m.t, m.of(KIND_INDEX[kind])) for name, m in motions.items()}
        title = f"{KIND_LABELS[kind]} ({KIND_UNITS[kind]})" \
            + (f", paper Figures {paper_figs[kind]}" if pp is not None else "")
        limits = case.limits.of(kind) if kind in KINDS else None
        blocks.append(Heading(f"{i + 1}. {KIND_LABELS[kind]}"))
        blocks.append(fig(joint_derivative_spec(data, kind, limits=limits, title=title,
                                                hidden=hidden, colors=colors,
                                                via=via if kind == "angle" else None)))
    if getattr(case.robot, "has_dynamics", False):  # a URDF robot: the joint torques too
        from jerklib.dynamics import joint_torques

        data = {name: (m.t, joint_torques(case.robot, m.q, m.dq, m.ddq))
                for name, m in motions.items()}
        blocks.append(Heading(f"5. {KIND_LABELS['torque']}"))
        blocks.append(fig(joint_derivative_spec(
            data, "torque", limits=case.limits.torque, hidden=hidden, colors=colors,
            title=f"{KIND_LABELS['torque']} ({KIND_UNITS['torque']}), inverse dynamics")))
    if pp is not None:
        blocks += _paper_maxima(result, pp)
    return tuple(blocks)


def _paper_maxima(result: PlanResult, pp: _Paper) -> list[Block]:
    """Per-joint maxima of the 30 s trajectory and ours next to the figures printed in the paper
    (``max_speed_30s``, ``max_jerk_after``, ``max_jerk_before``)."""
    speed, after, before = pp.speed.values, pp.jerk_after.values, pp.jerk_before.values
    j30 = np.asarray(after["unoptimized_30s"])
    ours = result.evaluation.metrics.max_jerk
    header = ("joint", "max |q'| (deg/s), 30 s, jerklib",
              _printed("max speed, printed in the paper"),
              "max |q'''| (deg/s³), 30 s, jerklib", "max |q'''|, optimized, jerklib",
              _printed('max jerk "before optimization", printed'),
              _printed('max jerk "after optimization", printed'),
              "max |q'''| at the printed Table 10 intervals, jerklib")
    rows = tuple(
        (f"joint\u00a0{j + 1}", _f(speed["computed"][j], 3), _f(speed["printed"][j], 2),
         _f(j30[j], 3), _f(ours[j], 3), _f(before["printed"][j], 3), _f(after["printed"][j], 3),
         _f(after["table10"][j], 3))
        for j in range(j30.size))
    larger = [j + 1 for j in range(j30.size) if ours[j] > j30[j]]
    text = (f"{pp.speed.note} {pp.jerk_after.note} {pp.jerk_before.note} An optimized "
            f"timing's jerk cannot equal the 30 s trajectory's: ours is larger on "
            f"joint{_joints(larger)}.")
    return [Heading("Maxima beside the paper's printed values"), Paragraph(text),
            Table(header, rows)]


def _limits(case: Case, result: PlanResult, before) -> tuple[Block, ...]:
    N = case.n_joints
    evs = ([("before", before)] if before is not None else []) + [("after", result.evaluation)]
    groups = (("", 1), *((f"{k} ({UNITS[k]})", 1 + len(evs)) for k in KINDS))
    header = ["joint"]
    for _ in KINDS:
        header += ["limit"] + [f"max {name} (% of limit)" for name, _ in evs]
    ranges = case.limits.position
    if ranges is not None:  # utilization as in jerklib.evaluation.position_utilization
        groups += ((f"position ({UNITS['position']})", 1 + len(evs)),)
        header += ["range"] + [f"min to max {name} (% utilization)" for name, _ in evs]
    rows, marks = [], []
    for j in range(N):
        row, mark = [f"joint\u00a0{j + 1}"], [""]
        for k in KINDS:
            row.append(f"{case.limits.of(k)[j]:g}")
            mark.append("")
            for _, ev in evs:
                u = float(ev.utilization[k][j])
                row.append(f"{_f(getattr(ev.metrics, f'max_{k}')[j], 3)} ({_f(100 * u, 1)} %)")
                mark.append("over" if u > 1 + 1e-9 else ("at" if u >= 0.995 else ""))
        if ranges is not None:
            row.append(f"[{ranges[j, 0]:g}, {ranges[j, 1]:g}]")
            mark.append("")
            for _, ev in evs:
                u = float(ev.utilization["position"][j])
                row.append(f"{_f(ev.min_position[j], 3)} to {_f(ev.max_position[j], 3)} "
                           f"({_f(100 * u, 1)} %)")
                mark.append("over" if u > 1 + 1e-9 else ("at" if u >= 0.995 else ""))
        rows.append(tuple(row))
        marks.append(tuple(mark))
    which = ("before (the case's unoptimized timing) and after optimization"
             if before is not None else "of the optimized timing")
    return (
        Paragraph(f"Exact maxima of |q'|, |q''| and |q'''| per joint {which}, over the whole "
                  "trajectory (from the roots of the derivative polynomials, not from samples), "
                  "with their ratio to the limit. Cells above 100 % are red, cells from 99.5 % "
                  "to 100 % (a limit that binds) yellow."
                  + (" Positions: the exact extrema of q (roots of q'); 100 % is q at either "
                     "end of the range, measured from its centre in half-widths."
                     if ranges is not None else "")),
        Table(tuple(header), tuple(rows), tuple(marks), groups),
        *_torque_blocks(case, evs),
    )


def _torque_blocks(case: Case, evs) -> tuple[Block, ...]:
    """Torque against limit per joint, when the robot has dynamics (``jerklib.dynamics``)."""
    if any(ev.max_torque is None for _, ev in evs):
        return ()
    from jerklib.dynamics import GRID, STEPS

    lim = case.limits.torque
    header = ["joint", "limit (N·m)"] + [f"max |τ| {name} (N·m)" + (" (% of limit)" if lim
                                                                     is not None else "")
                                         for name, _ in evs]
    rows, marks = [], []
    for j in range(case.n_joints):
        row = [f"joint\u00a0{j + 1}", f"{lim[j]:g}" if lim is not None else "none"]
        mark = ["", ""]
        for _, ev in evs:
            tau = float(ev.max_torque[j])
            if lim is None:
                row.append(_f(tau, 3))
                mark.append("")
                continue
            u = tau / lim[j]
            row.append(f"{_f(tau, 3)} ({_f(100 * u, 1)} %)")
            mark.append("over" if u > 1 + 1e-9 else ("at" if u >= 0.995 else ""))
        rows.append(tuple(row))
        marks.append(tuple(mark))
    return (Heading("Joint torques (inverse dynamics)"),
            Paragraph("The largest |τ| per joint from pinocchio's RNEA along the trajectory "
                      f"(gravity, the links' inertias and the payload), found on a grid of {GRID} "
                      f"intervals per segment refined by {STEPS} golden-section steps around "
                      "its largest sample (jerklib.dynamics; not exact like the kinematic "
                      "maxima: about 1e-7 relative, measured against a 100x finer grid)."
                      + ("" if lim is not None else " The case sets no torque limit.")),
            Table(tuple(header), tuple(rows), tuple(marks)))


BASELINE_LABELS = {
    "reference_optimum": ("exact optimum of Eq. (1)",
                          "multi-start SLSQP, exact maxima as constraints"),
    "min_time": ("minimum time, this spline family", "SLSQP: min Σtᵢ, every limit held"),
    "toppra": ("TOPP-RA", "time-optimal on the plan's own path, v and a limits only"),
    "toppra_unoptimized_path": ("TOPP-RA, unoptimized path",
                                "time-optimal on the case's reference spline's path, v and a "
                                "limits only"),
    "ruckig_stops": ("Ruckig", "jerk-limited, stops at every via point"),
    "ruckig_via_states": ("Ruckig, plan's via-point states",
                          "jerk-limited through the via points with the plan's velocities and "
                          "accelerations there"),
    "ruckig_via_states_scaled": ("Ruckig, scaled via-point states",
                                 "the same states times the one factor that gives the shortest "
                                 "time"),
    "ruckig_optimized_states": ("Ruckig, optimized via-point states",
                                "every via-point velocity and acceleration searched for the "
                                "shortest time"),
    "free_states_min_time": ("minimum time, free_states family",
                             "SLSQP: min T with the via-point velocities and accelerations "
                             "free, every limit held"),
    "paper_table10": (_printed("paper Table 10 intervals"),
                      "the printed intervals, evaluated by jerklib"),
}
"""Baseline key -> (row label, how it is computed when the summary gives no method)."""


def _method(method: str, label: Text) -> str:
    """A baseline's method without a leading repeat of its row label ("label: how" -> "how")."""
    name = "".join(plain_strings(label)).lower() + ": "
    return method[len(name):] if method.lower().startswith(name) else method


def plain_strings(x: Text):
    """The plain strings of a Text (str, Styled, tuples of them)."""
    if isinstance(x, str):
        yield x
    elif isinstance(x, Styled):
        yield x.text
    elif isinstance(x, tuple):
        for part in x:
            yield from plain_strings(part)


def _baselines(case: Case, result: PlanResult, before, baselines) -> tuple[Block, ...]:
    if baselines is None:
        return (Paragraph("Baselines were skipped (--no-baselines): no reference optimum, "
                          "minimum time, TOPP-RA, Ruckig or Pareto front."),)
    N = case.n_joints
    jl = case.limits.jerk
    header = ("timing", "T (s)", *(f"J{j + 1}" for j in range(N)),
              "Σ∫q'''²dt / T (deg²/s⁶)", "feasible", "wall time (s)")
    groups = (("", 2), ("max |q'''| per joint (deg/s³)", N), ("", 3))
    rows, marks, items = [], [], []

    def add(label, how, total_time, max_jerk, mean_jerk_squared, feasible, wall_time_s):
        mj = np.asarray(max_jerk, dtype=float)
        rows.append((label, _f(total_time, 3), *(_short(x) for x in mj),
                     _short(mean_jerk_squared), bool(feasible),
                     _g(wall_time_s, 3) if wall_time_s else "—"))
        marks.append(("", "", *("over" if x > lim * (1 + 1e-9) else ""
                                for x, lim in zip(mj, jl, strict=True)), "", "", ""))
        items.append((label, how))

    m = result.evaluation.metrics
    add(f"ours: {result.algorithm}", "Eq. (1) with penalties, then the exact check",
        m.total_time, m.max_jerk, result.evaluation.mean_jerk_squared, result.feasible,
        result.wall_time_s)
    if before is not None:
        add("unoptimized (case reference)", "the case's reference_intervals",
            before.metrics.total_time, before.metrics.max_jerk, before.mean_jerk_squared,
            before.feasible, None)
    failed = [(key, e) for key, e in baselines.entries.items() if isinstance(e, BaselineFailure)]
    if isinstance(baselines.pareto, BaselineFailure):
        failed.append(("pareto_front", baselines.pareto))
    for key, (label, how) in BASELINE_LABELS.items():
        e = baselines.entries.get(key)
        if isinstance(e, BaselineSummary):
            add(label, _method(e.method, label) or how, e.total_time, e.max_jerk,
                e.mean_jerk_squared, e.feasible, e.wall_time_s)
    for key, e in failed:
        label = BASELINE_LABELS[key][0] if key in BASELINE_LABELS else "Pareto front"
        rows.append((label, _failed(e)))
        marks.append(("", "bad"))
        items.append((label, f"{e.method}; {_failed(e)}"))
    blocks: list[Block] = [
        Table(header, tuple(rows), tuple(marks), groups),
        Paragraph("Maxima of |q'''| per joint in deg/s³; cells above the joint's jerk limit are "
                  "red. The figures are exact (polynomial roots for the splines, the "
                  "jerk-limited phases for Ruckig) except TOPP-RA's, which come from its "
                  "sampled motion."),
    ]
    notes = [(label, f"{how}.") for label, how in items]
    tp = baselines.get("toppra")
    if tp is not None:
        step = tp.details.get("jerk_fd_step")
        notes.append(("", (
            f"TOPP-RA (T = {_f(tp.total_time, 3)} s) is the time-optimal lower bound along the "
            "unoptimized spline's geometric path under the velocity and acceleration limits; it "
            "has no jerk constraint. Its acceleration is piecewise constant over the path grid, "
            "so its true jerk is unbounded: the jerk figures shown are finite differences"
            + (f" at a {_f(1000 * float(step), 2)} ms step" if step is not None else "")
            + " and grow as the step shrinks.")))
    rk = baselines.get("ruckig_stops")
    if rk is not None:
        notes.append(("", (
            f"Ruckig (community edition, T = {_f(rk.total_time, 3)} s) holds every limit "
            "including jerk but must stop at each via point; passing through them without "
            "stopping needs Ruckig Pro. Its jerk is bang-bang at the limits, so its mean squared "
            "jerk is large.")))
    mt = baselines.get("min_time")
    if mt is not None:
        notes.append(("", f"The minimum time within this spline family with all limits held is "
                          f"{_f(mt.total_time, 3)} s."))
    fm = baselines.get("free_states_min_time")
    if fm is not None:
        notes.append(("", (
            f"The free_states family (jerklib.free_states: "
            f"{fm.details.get('pieces_per_interval', '?')} quintic pieces per interval, the "
            f"via-point velocities and accelerations free, C2) reaches "
            f"{_f(fm.total_time, 3)} s with every limit held, at Σ∫q'''²/T = "
            f"{_short(fm.mean_jerk_squared)}; its jerk may jump at a knot but stays within its "
            "limit.")))
    blocks.append(Items(tuple(notes)))
    return tuple(blocks)


PARETO_LABELS = {"reference_optimum": "exact optimum of Eq. (1)", "min_time": "minimum time",
                 "paper_table10": "paper Table 10 intervals (evaluated)", "ruckig_stops": "Ruckig",
                 "toppra": "TOPP-RA (finite-difference jerk; unbounded in truth)",
                 "toppra_unoptimized_path": "TOPP-RA, unoptimized path (finite-difference jerk)",
                 "ruckig_via_states": "Ruckig, plan's via-point states",
                 "ruckig_via_states_scaled": "Ruckig, scaled via-point states",
                 "ruckig_optimized_states": "Ruckig, optimized via-point states",
                 "free_states_min_time": "free_states minimum time"}
ACTIVE_RTOL = 1e-3
"""A limit is active when its utilization is within this of 1 (``_comparison``)."""


def _active(util: dict) -> str:
    """The limits at their bound (within ``ACTIVE_RTOL``) or beyond, from ``{kind: max
    utilization}``."""
    out = []
    for kind in KINDS:
        u = util.get(kind)
        if u is None:
            continue
        if u > 1 + ACTIVE_RTOL:
            out.append(f"{kind} exceeded (×{_g(u, 3)})")
        elif u >= 1 - ACTIVE_RTOL:
            out.append(kind)
    return ", ".join(out) or "none"


COMPARISON_COLUMNS = ("method", "T (s)", "max jerk utilization", "Σ∫q'''²dt / T (deg²/s⁶)",
                      "active limits")


def comparison_rows(result: PlanResult, baselines) -> list[tuple[str, ...]]:
    """T, max jerk utilization, mean squared jerk and the active limits
    (``COMPARISON_COLUMNS``) of the plan and of every baseline of ``PARETO_LABELS`` that
    ``baselines`` holds, formatted."""
    rows = []
    util = {k: float(np.max(v)) for k, v in result.evaluation.utilization.items()}
    rows.append((f"ours ({result.algorithm}, {result.family})",
                 _f(result.evaluation.metrics.total_time, 3), _f(util["jerk"], 3),
                 _short(result.evaluation.mean_jerk_squared), _active(util)))
    for key, label in PARETO_LABELS.items():
        s = baselines.get(key) if baselines is not None else None
        if s is None:
            continue
        u = {k: s.details.get(f"max_{k}_utilization") for k in KINDS}
        ju = u["jerk"]
        rows.append((label, _f(s.total_time, 3), "—" if ju is None else _g(ju, 4),
                     _short(s.mean_jerk_squared), _active(u)))
    return rows


def _pareto(case: Case, result: PlanResult, before, baselines, pp, fig) -> tuple[Block, ...]:
    if baselines is None:
        return (Paragraph("Not computed (--no-baselines)."),)
    if isinstance(baselines.pareto, BaselineFailure):
        return (Paragraph(f"Not computed: the Pareto front {_failed(baselines.pareto)}"),)
    front = baselines.front
    if front is None:
        return (Paragraph("Not computed."),)
    pts = {"optimized": (float(result.evaluation.metrics.total_time),
                         result.evaluation.mean_jerk_squared)}
    labels = {"optimized": f"ours ({result.algorithm})", **PARETO_LABELS}
    for key in PARETO_LABELS:
        s = baselines.get(key)
        if s is not None:
            pts[key] = (s.total_time, s.mean_jerk_squared)
    if before is not None:
        pts["unoptimized"] = (float(before.metrics.total_time), before.mean_jerk_squared)
        labels["unoptimized"] = _label_before(before)
    text = (f"Each point of the front minimizes the mean squared jerk Σⱼ∫qⱼ'''²dt/T at a fixed "
            f"total time with every limit held ({len(front.total_time)} points, from the "
            f"minimum time {_f(np.min(front.total_time), 2)} s to "
            f"{_f(np.max(front.total_time), 2)} s). Eq. (1) picks one point of it by its "
            f"weights; timings above the front waste jerk for their time.")
    free = baselines.free_front
    if free is not None:
        text += (f" The second front is the free_states family's (via-point velocities and "
                 f"accelerations free, {len(free.total_time)} points from its minimum time "
                 f"{_f(np.min(free.total_time), 2)} s): it reaches times near Ruckig's with "
                 "every limit held and a continuous acceleration, and it meets the C4 "
                 "spline's front at long durations, where no limit is active and the C4 "
                 "spline is the least-jerk interpolant of the via points.")
    tp = baselines.get("toppra")
    if tp is not None:
        step = tp.details.get("jerk_fd_step")
        at = f" ({_f(1000 * float(step), 1)} ms step)" if step is not None else ""
        text += (f" TOPP-RA (T = {_f(tp.total_time, 2)} s) is drawn at its "
                 f"finite-difference Σ∫q'''²/T ≈ {_g(tp.mean_jerk_squared, 3)}{at}: its "
                 f"acceleration jumps at grid points, so the true value is unbounded, and it "
                 f"ignores the jerk limits, so it lies off the front.")
    if pp is not None and pp.optimality is not None:
        v = pp.optimality.values
        text += (f" At the paper's T = {_f(v['total_time'], 2)} s the least Σ∫q'''²/T with every "
                 f"limit held is {_f(v['best_mean_jerk_squared_same_T'], 1)} "
                 f"({v['best_source']}) against {_f(v['mean_jerk_squared'], 1)} for the printed "
                 f"intervals, {_f(v['percent_less_jerk'], 0)} % less. {pp.optimality.note}")
    text += (" Our plan (a star) and the exact optimum (a ring) nearly coincide when the "
             "optimizer converged; the ring is drawn around the star so both stay visible.")
    from jerklib.outputs.plots import fronts_spec

    figure = fronts_spec(front, free, pts, labels=labels)
    return (Paragraph(text), fig(figure),
            Heading("Time, jerk and active limits of every method"),
            Table(COMPARISON_COLUMNS, tuple(comparison_rows(result, baselines))),
            Paragraph(f"A limit is active when its utilization (maximum over joints of max / "
                      f"limit) is within {100 * ACTIVE_RTOL:g} % of 1. TOPP-RA has no jerk "
                      "limit; its jerk utilization is from finite differences.", note=True))


def _convergence(result: PlanResult, baselines, fig) -> tuple[Block, ...]:
    from jerklib.outputs.plots import convergence_spec

    if result.optimizer is None:
        return (Paragraph("No metaheuristic ran: the timing is the minimum-jerk one of the "
                          "requested duration (SLSQP), so there is no convergence curve."),)
    if result.free_states is not None:
        ends = ", ".join("infeasible" if s["cost"] is None else _f(s["cost"], 4)
                         for s in result.free_states.starts)
        return (Paragraph(f"The free_states family is solved by multi-start SLSQP "
                          f"({len(result.free_states.starts)} starts, "
                          f"{result.free_states.iterations} iterations in all); Eq. (1) at "
                          f"each start's end: {ends}."),)
    h = np.asarray(result.optimizer.history, dtype=float)
    ref = baselines.get("reference_optimum") if baselines is not None else None
    f_ref = ref.objective if ref is not None else None
    per = f"SLSQP iterate ({h.size} iterations over all starts" \
        if result.optimizer.algorithm == "slsqp" else \
        f"iteration ({h.size} iterations of {result.settings.population}"
    text = (f"Best penalised objective of the {result.algorithm} search per "
            f"{per}; final "
            f"{_f(h[-1], 4)})." + (f" The dotted line is the exact optimum f = {_f(f_ref, 4)}."
                                    if f_ref is not None else ""))
    return (Paragraph(text),
            fig(convergence_spec({result.algorithm: h}, reference=f_ref)))


def _toolpath(case: Case, result: PlanResult, before, baselines, pp,
              fig) -> tuple[Block, ...]:
    from jerklib.kinematics import tool_pose
    from jerklib.outputs.plots import tool_path_spec

    motions, _, colors = _motions(result, before, baselines)
    q = {name: m.q for name, m in motions.items()}
    end = tool_pose(case.robot, case.via_points[-1])[:3, 3]
    extra = []
    if before is not None:
        extra.append("The optimized and unoptimized splines pass through the same via points but "
                     "differ in between, because the interval times shape the spline.")
    if any(n.startswith("TOPP-RA") for n in q):
        extra.append("TOPP-RA retimes the unoptimized path (same curve).")
    if any(n.startswith("Ruckig") for n in q):
        extra.append("Ruckig takes its own curves between its stops at the via points.")
    how = "pinocchio, from the URDF" if isinstance(case.robot, UrdfRobot) else "standard DH"
    text = (f"The tool position from forward kinematics ({how}) along each motion, "
            "with the via points and the arm at the start and end configurations. "
            + " ".join(extra) + " Final tool position (FK"
            + ("" if isinstance(case.robot, UrdfRobot) or pp is None else " of Table 7")
            + " at the last via point): "
            f"x, y, z = {', '.join(_f(v, 1) for v in end)} mm.")
    blocks: list[Block] = []
    if pp is not None and pp.eq22 is not None:
        p = pp.eq22.values
        printed = ", ".join(_f(v, 1) for v in p["printed_mm"])
        text += (f" Eq. (22) prints the tool position at P5 as x, y, z = {printed} mm: "
                 f"{pp.eq22.note}")
    blocks.append(Paragraph(text))
    blocks.append(fig(tool_path_spec(case.robot, q, via_points=case.via_points,
                                     colors=colors)))
    return tuple(blocks)


def report_model(case: Case, result: PlanResult, before: Evaluation | None,
                 baselines: Baselines | None) -> ReportModel:
    """What the report of ``jerklib plan`` shows, as data.

    Parameters
    ----------
    case : Case
    result : PlanResult
        The plan (``jerklib.planning.plan``).
    before : Evaluation or None
        The case's unoptimized timing (``reference_intervals``), if it has one.
    baselines : Baselines or None
        ``jerklib.baselines.run_baselines``'s return, or None (``--no-baselines``). Failed
        baselines are shown with their reason.

    Returns
    -------
    ReportModel
        Sections in the order of ``SECTIONS``, titled by ``section_titles``; the tool path
        only when the case has a robot.
    """
    fig = _Figures()
    pp = _paper(case, result, baselines)
    return _model(case, result, before, baselines, pp, fig,
                  _curves(case, result, before, baselines, pp, fig))


def _model(case, result, before, baselines, pp, fig, curves) -> ReportModel:
    titles = section_titles(pp is not None)
    body = {
        "summary": _summary(case, result, before, baselines),
        "inputs": _inputs(case, pp),
        "timing": _timing(case, result, before, baselines, pp),
        "curves": curves,
        "limits": _limits(case, result, before),
        "baselines": _baselines(case, result, before, baselines),
        "pareto": _pareto(case, result, before, baselines, pp, fig),
        "convergence": _convergence(result, baselines, fig),
    }
    if case.robot is not None:
        body["toolpath"] = _toolpath(case, result, before, baselines, pp, fig)
    return ReportModel(
        title=f"jerklib plan: {case.name or 'case'}",
        source=str(case.source or ""),
        version=jerklib.__version__,
        sections=tuple(Section(k, titles[k], v) for k, v in body.items()),
        paper_case=pp is not None,
    )


@functools.cache
def _environment():
    """The page's jinja2 environment, made once per process (it caches the compiled
    template)."""
    from jinja2 import Environment, PackageLoader, StrictUndefined

    return Environment(loader=PackageLoader("jerklib.outputs", "templates"), autoescape=True,
                       undefined=StrictUndefined, trim_blocks=True, lstrip_blocks=True,
                       keep_trailing_newline=True)


def render(model: ReportModel) -> str:
    """The HTML page of ``model``: plotly.js inlined once, no external resources.

    Every string of the model is escaped; ``Figure.html`` is inserted as it is.
    """
    from plotly.offline import get_plotlyjs

    return _environment().get_template(TEMPLATE).render(model=model, plotlyjs=get_plotlyjs())


def build_report(case: Case, result: PlanResult, before: Evaluation | None,
                 baselines: Baselines | None) -> str:
    """The report page of ``jerklib plan``: ``render(report_model(...))``.

    Parameters are those of ``report_model``. Returns a complete HTML document.
    """
    return render(report_model(case, result, before, baselines))


@dataclass(frozen=True)
class ReportDraft:
    """``draft_curves``' result: the blocks of the report's joint figures, and how many figures
    they hold."""

    curves: tuple
    figures: int


def draft_curves(case: Case, result: PlanResult, before: Evaluation | None,
                 baselines: Baselines | None) -> ReportDraft:
    """The report's joint figures, its dearest part, which show the plan, the unoptimized
    timing and only the TOPP-RA and Ruckig-stops baselines (``EXTERNAL_LABELS``), from
    ``baselines`` (those known so far, or None); the page template is compiled in this process
    too, so that ``finish_report`` here renders at once. A module-level function, so that
    ``jerklib plan``'s worker can make them."""
    fig = _Figures()
    curves = _curves(case, result, before, baselines, _paper(case, result, baselines), fig)
    _environment().get_template(TEMPLATE)  # compiled now, once per process
    return ReportDraft(curves, fig.count)


def drafted_with(drafted: Baselines | None, final: Baselines | None) -> bool:
    """Whether joint figures drafted with the baselines ``drafted`` are those of ``final``:
    both have the same TOPP-RA and Ruckig-stops entries (the same objects, or both none)."""
    def entry(b, key):
        return b.entries.get(key) if b is not None else None

    return all(entry(final, k) is entry(drafted, k) for k in EXTERNAL_LABELS)


def finish_report(case: Case, result: PlanResult, before: Evaluation | None,
                  baselines: Baselines | None, draft: ReportDraft | None = None) -> str:
    """The report page with every baseline, the same as ``build_report(case, result, before,
    baselines)``, with the joint figures of ``draft`` where given (``draft_curves`` made
    with baselines that ``drafted_with`` finds the same), else drawn now."""
    if draft is None:
        return build_report(case, result, before, baselines)
    return render(_model(case, result, before, baselines, _paper(case, result, baselines),
                         _Figures(draft.figures), draft.curves))


def write_report(path, case: Case, result: PlanResult, before: Evaluation | None,
                 baselines: Baselines | None, draft: ReportDraft | None = None) -> Path:
    """``finish_report``'s page written to ``path`` (UTF-8); a module-level function, so that
    ``jerklib plan``'s worker, which drafted the joint figures, writes the page too."""
    path = Path(path)
    with open(path, "w", encoding="utf-8", newline="") as fh:
        fh.write(finish_report(case, result, before, baselines, draft))
    return path


def draft_report(case: Case, result: PlanResult, before: Evaluation | None,
                 baselines: Baselines | None) -> Callable[[Baselines | None], str]:
    """``build_report`` in two steps, for a caller that has time to spare while the last
    baselines are computed: the joint figures (``draft_curves``) are made now from
    ``baselines`` (those known so far, or None). Returns ``finish(baselines)``, which builds
    the rest with every baseline and returns the page, the same as ``build_report(case,
    result, before, baselines)``; where those baselines' TOPP-RA or Ruckig-stops entries are
    not the ones drafted with (``drafted_with``), ``finish`` draws the joint figures again.
    """
    draft = draft_curves(case, result, before, baselines)

    def finish(final: Baselines | None) -> str:
        return finish_report(case, result, before, final,
                             draft if drafted_with(baselines, final) else None)

    return finish
