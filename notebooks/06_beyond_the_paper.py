import marimo

__generated_with = "0.26.0"
app = marimo.App(width="medium", app_title="06 · Beyond the paper: Pareto front, optimizers, inconsistencies")


@app.cell(hide_code=True)
def _():
    import json
    import re

    import marimo as mo
    import numpy as np

    from jerklib import paper
    from jerklib.baselines.spline_family import pareto_front, reference_optimum
    from jerklib.case import load_case
    from jerklib.evaluation import evaluate
    from jerklib.experiments import functions, tables
    from jerklib.experiments.compare import compare
    from jerklib.kinematics import tool_pose
    from jerklib.objective import TimeJerkObjective
    from jerklib.outputs import plots
    from jerklib.outputs.assemble import baselines_for
    from jerklib.planning import plan

    return (
        TimeJerkObjective,
        baselines_for,
        functions,
        compare,
        evaluate,
        tables,
        json,
        load_case,
        mo,
        np,
        paper,
        pareto_front,
        plan,
        plots,
        re,
        reference_optimum,
        tool_pose,
    )


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    # Beyond the paper

    1. the time–jerk **Pareto front** the weighted sum of Eq. (1) picks one point of;
    2. the seven optimizers on the **trajectory problem itself**, against its exact optimum;
    3. the paper's **inconsistencies**, each shown by computation.
    """)
    return


@app.cell(hide_code=True)
def _(evaluate, load_case, mo, paper, plan, reference_optimum):
    case = load_case(mo.notebook_dir().parent / "data" / "paper_case.toml")
    optimum = reference_optimum(case)
    ours = plan(case)
    before = evaluate(case, case.reference_intervals)
    table10 = evaluate(case, paper.TABLE10_AFTER)
    return before, case, optimum, ours, table10


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    ## 1. The Pareto front: total time against mean squared jerk

    `jerklib.baselines.pareto_front` minimises $\sum_j\int\dddot q_j^2\,dt/T$ at fixed $T$ with every
    Table 9 limit held (ε-constraint sweep, SLSQP), from the minimum feasible time to 30 s. Every
    timing of this spline family lies on or above the curve. The exact optimum of Eq. (1) and our
    IWOA-PSO plan sit on it; the paper's Table 10 timing sits above it.
    """)
    return


@app.cell(hide_code=True)
def _(case, pareto_front):
    front = pareto_front(case)
    return (front,)


@app.cell(hide_code=True)
def _(mo):
    ext_button = mo.ui.run_button(label="Add TOPP-RA and Ruckig (≈ 2 s)")
    ext_button
    return (ext_button,)


@app.cell(hide_code=True)
def _(baselines_for, case, ext_button, mo, ours):
    if ext_button.value:
        with mo.status.spinner(title="TOPP-RA, Ruckig ..."):
            external = baselines_for(case, ours)["summary"]
    else:
        external = None
    return (external,)


@app.cell(hide_code=True)
def _(before, external, front, mo, optimum, ours, plots, table10):
    def _mj(ev):
        m = ev.metrics
        return float(m.total_time), float(m.jerk_squared_integral.sum() / m.total_time)

    _points = {
        "exact optimum of Eq. (1)": (optimum["total_time"], optimum["mean_jerk_squared"]),
        "IWOA-PSO (ours, 30 × 100)": _mj(ours.evaluation),
        "paper's Table 10": _mj(table10),
        "unoptimized 30 s": _mj(before),
    }
    if external is not None:
        for _key, _label in (("toppra", "TOPP-RA (v, a only)"), ("ruckig", "Ruckig (stops)")):
            if _key in external:
                _points[_label] = (external[_key]["total_time"],
                                   external[_key]["mean_jerk_squared"])
    mo.vstack([
        plots.pareto_figure(front, _points, title="Time against jerk (all Table 9 limits held on the front)"),
        mo.md(f"Front computed in {front['wall_time_s']:.1f} s: minimum feasible time "
              f"{front['total_time'][0]:.2f} s. "
              + ("TOPP-RA's jerk is a finite-difference estimate of a piecewise-constant "
                 "acceleration, so it is huge: it is the time lower bound for the path, not a "
                 "smooth motion." if external is not None else
                 "*Press the button above to add TOPP-RA and Ruckig.*")),
    ])
    return


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    ## 2. The seven optimizers on the trajectory problem

    `jerklib.experiments.compare.compare`: every algorithm at the case's settings (30 × 100, Section IV.B
    parameters where they apply), over several seeds, against the exact optimum of Eq. (1). The
    5-variable problem is easy for a gradient method with exact maxima (about 0.2 s); the question
    is how close each metaheuristic gets with 3,030 evaluations.
    """)
    return


@app.cell(hide_code=True)
def _(mo):
    runs_ui = mo.ui.slider(2, 20, step=1, value=5, label="seeds per algorithm", show_value=True)
    compare_button = mo.ui.run_button(label="Run the comparison (≈ 2 s for 5 seeds)")
    mo.hstack([runs_ui, compare_button], justify="start", gap=2)
    return compare_button, runs_ui


@app.cell(hide_code=True)
def _(case, compare, compare_button, mo, np, optimum, runs_ui):
    mo.stop(not compare_button.value, mo.md("*Press the button to run the comparison.*"))
    with mo.status.spinner(title="Seven optimizers ..."):
        comparison = compare(case, runs=int(runs_ui.value), reference=optimum)
    _rows = [{"algorithm": r["algorithm"], "mean f": round(r["mean"], 4),
              "best f": round(r["best"], 4), "worst f": round(r["worst"], 4),
              "mean gap (%)": round(r["gap_mean_percent"], 3),
              "best gap (%)": round(r["gap_best_percent"], 3),
              "runs within 0.5%": r["within_0_5_percent"],
              "feasible as found": f"{r['feasible_fraction']:.0%}",
              "mean T (s)": round(float(np.mean(r["total_time"])), 3),
              "wall (s)": round(r["wall_time_s"], 2)} for r in comparison["algorithms"]]
    mo.vstack([
        mo.md(f"Exact optimum f* = {comparison['reference_optimum']['objective']:.4f} "
              f"(T = {comparison['reference_optimum']['total_time']:.3f} s); "
              f"{comparison['runs']} seeds, {comparison['population']} × {comparison['iterations']}."),
        mo.ui.table(_rows, selection=None, pagination=False, show_download=False, show_search=False),
    ])
    return (comparison,)


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    ## 3. The paper's inconsistencies, computed
    """)
    return


@app.cell(hide_code=True)
def _(TimeJerkObjective, case, mo, paper, pareto_front, table10):
    _T = float(paper.TABLE10_AFTER.sum())
    _same_T = pareto_front(case, points=2, t_max=_T)
    _best_J = _same_T["mean_jerk_squared"][-1]
    _m = table10.metrics
    _J = float(_m.jerk_squared_integral.sum() / _m.total_time)
    _f = TimeJerkObjective(case)
    mo.md(f"""
    **(a) Table 10 does not add up.** Its optimized intervals
    `{paper.TABLE10_AFTER.tolist()}` sum to **{_T:.2f} s**; the table prints
    {paper.TABLE10_TOTAL_PRINTED} s (and the text's "10.15 s shorter" uses 19.85).

    **(b) Table 10's intervals are not optimal for Eq. (1).** Evaluated exactly they give
    Σ∫q'''²dt/T = **{_J:.1f}** °²/s⁶ (Eq. (1) = {float(_f(paper.TABLE10_AFTER[None])[0]):.3f} with
    ∂ = 0.3). At the same total time {_same_T['total_time'][-1]:.2f} s the best allocation
    reaches **{_best_J:.1f}** ({100 * (1 - _best_J / _J):.0f}% less jerk), with every limit held:
    the paper's IWOA-PSO result is not the optimum of its own objective, whatever ∂ is (the time
    term is the same at equal T).
    """)
    return


@app.cell(hide_code=True)
def _(before, mo, np, paper, table10):
    _mj30 = before.metrics.max_jerk
    _mj10 = table10.metrics.max_jerk
    _rows = [{"joint": j + 1,
              "paper 'after'": float(paper.MAX_JERK_AFTER_PRINTED[j]),
              "ours, unoptimized 30 s": round(float(_mj30[j]), 3),
              "paper 'before'": float(paper.MAX_JERK_BEFORE_PRINTED[j]),
              "ours, Table 10 timing": round(float(_mj10[j]), 3)} for j in range(6)]
    _d_after = np.abs(paper.MAX_JERK_AFTER_PRINTED - _mj30)
    mo.vstack([
        mo.md(f"""
    **(c) The "after optimization" maximum jerks are those of the unoptimized trajectory.**
    The paper's "after" figures agree with the maxima of the *30 s, unoptimized* spline to
    {_d_after[:5].max():.4f} °/s³ on joints 1–5 (joint 6: {paper.MAX_JERK_AFTER_PRINTED[5]} against
    {_mj30[5]:.3f}). The Table 10 timing, 34% shorter, must have larger jerks — it does.

    **(d) The "before optimization" figures match neither** the 30 s trajectory nor the
    Table 10 timing (largest mismatch
    {np.abs(paper.MAX_JERK_BEFORE_PRINTED - _mj30).max():.1f} and
    {np.abs(paper.MAX_JERK_BEFORE_PRINTED - _mj10).max():.1f} °/s³).
    """),
        mo.ui.table(_rows, selection=None, pagination=False, show_download=False, show_search=False),
    ])
    return


@app.cell(hide_code=True)
def _(case, mo, np, paper, tool_pose):
    eq22 = paper.EQ22_PRINTED  # as printed, metres
    _T = tool_pose(case.robot, case.via_points[-1])
    _R, _Rp = _T[:3, :3], eq22[:3, :3]
    _fixed = _Rp.copy()
    _fixed[1, 1] = 0.2360
    _orth = lambda R: float(np.abs(R @ R.T - np.eye(3)).max())  # noqa: E731
    _dp = _T[:3, 3] - 1000 * eq22[:3, 3]
    mo.md(f"""
    **(e) Eq. (22)'s tool position is 197 mm off forward kinematics in z.** FK of Table 7 at P5
    (Table 8) gives p = `{np.round(_T[:3, 3], 1).tolist()}` mm; Eq. (22) prints
    `{(1000 * eq22[:3, 3]).round(1).tolist()}` mm. x and y agree to {np.abs(_dp[:2]).max():.1f} mm;
    z differs by **{_dp[2]:.1f} mm**, an offset (base or tool frame?) the paper does not give.

    **(f) Eq. (22) entry (2,2) is a typo.** FK gives {_R[1, 1]:.4f}; the paper prints 0.2306.
    With 0.2306 the printed rotation is not orthonormal (max |RRᵀ − I| = {_orth(_Rp):.4f}); with
    0.2360 it is ({_orth(_fixed):.4f}), and it then agrees with FK to {np.abs(_fixed - _R).max():.4f}.
    """)
    return


@app.cell(hide_code=True)
def _(functions, mo, re):
    _doc = functions.__doc__
    _section = _doc.split("Corrections to the paper's Table 2")[1].split("F7 and its noise")[0]
    _section = re.sub(r"^-+\n", "", _section.strip())
    mo.md("**(g) Table 2 has typos and extraction damage.** jerklib follows Mirjalili's reference "
          "code, whose numbers Tables 4–6 follow (from the `jerklib.experiments.functions` docstring):\n\n"
          + _section.replace("``", "`"))
    return


@app.cell(hide_code=True)
def _(tables, json, mo):
    _tables = tables.load_paper_tables()
    _flagged = [(k, v) for k, v in _tables.items() if v["flag"]]
    _kinds = {}
    for (_fn, _stat, _alg), _v in _flagged:
        _kinds.setdefault(_v["flag"], []).append(f"{_fn} {_stat} {tables.LABELS[_alg]}")
    _by_alg = {}
    for (_fn, _stat, _alg), _v in _flagged:
        if _v["flag"] not in ("extraction", "suspect"):
            _by_alg[tables.LABELS[_alg]] = _by_alg.get(tables.LABELS[_alg], 0) + 1
    _lines = "\n".join(f"* **{k}** ({len(v)}): {', '.join(v)}" for k, v in _kinds.items())
    _bench = json.loads((mo.notebook_dir().parent / "data" / "bench" / "bench.json").read_text())
    _fr = _bench["statistics"]["friedman"]
    _ours = sorted(_fr["mean_ranks"], key=_fr["mean_ranks"].get)
    _theirs = sorted(_fr["paper_mean_ranks"], key=_fr["paper_mean_ranks"].get)
    mo.md(f"""
    **(h) Some cells of Tables 4–6 are impossible** (`jerklib/paper/paper_tables.csv`, {len(_flagged)}
    flagged cells; `extraction` and `suspect` are damage or doubt, the others cannot be):

    {_lines}

    Impossible cells by column: {', '.join(f'{a}: {n}' for a, n in sorted(_by_alg.items()))}.

    *What it means for the paper's claims.* A mean below the known minimum, a negative standard
    deviation, or a standard deviation larger than 20 runs at or above the minimum allow cannot
    come from the experiment as described; such cells occur in every column, IWOA-PSO's included.
    The printed tables are therefore no reliable target, and the comparison built on them is not
    supported: by the paper's printed means the Friedman order is
    {" < ".join(tables.LABELS[a] for a in _theirs)}; our rerun of all seven under one
    protocol (notebook 04) gives {" < ".join(tables.LABELS[a] for a in _ours)}. Together with
    (a)–(d), the trajectory results do not show that IWOA-PSO found a better timing than a
    deterministic solver would: the exact optimum of its own objective is lower than Table 10's.
    """)
    return


if __name__ == "__main__":
    app.run()
