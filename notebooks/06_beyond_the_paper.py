import marimo

__generated_with = "0.26.0"
app = marimo.App(
    width="medium",
    app_title="06 · Beyond the paper: Pareto front, optimizers, inconsistencies",
    html_head_file="head.html",
)


@app.cell(hide_code=True)
def _():
    import json

    import marimo as mo
    import numpy as np

    from jerklib.baselines import run_baselines
    from jerklib.baselines.spline_family import pareto_front, reference_optimum
    from jerklib.case import load_case
    from jerklib.evaluation import evaluate
    from jerklib.experiments import tables
    from jerklib.experiments.compare import compare
    from jerklib.outputs import plots, report
    from jerklib.paper import checks
    from jerklib.planning import plan

    return (
        checks,
        compare,
        evaluate,
        json,
        load_case,
        mo,
        np,
        pareto_front,
        plan,
        plots,
        reference_optimum,
        report,
        run_baselines,
        tables,
    )


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    # Beyond the paper

    1. the time–jerk **Pareto front** the weighted sum of Eq. (1) picks one point of;
    2. the seven optimizers on the **trajectory problem itself**, against its exact optimum;
    3. the paper's **inconsistencies**, each shown by computation (`jerklib.paper.checks`).
    """)
    return


@app.cell
def _(evaluate, load_case, mo, plan, reference_optimum):
    case = load_case(mo.notebook_dir().parent / "data" / "paper_case.toml")
    optimum = reference_optimum(case)
    ours = plan(case)
    before = evaluate(case, case.reference_intervals)
    return before, case, optimum, ours


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    ## 1. The Pareto front: total time against mean squared jerk

    `jerklib.baselines.spline_family.pareto_front` minimises $\sum_j\int\dddot q_j^2\,dt/T$ at
    fixed $T$ with every Table 9 limit held (ε-constraint sweep, SLSQP), from the minimum feasible
    time to 30 s. Every timing of this spline family lies on or above the curve. The exact optimum
    of Eq. (1) and our IWOA-PSO plan sit on it; the paper's Table 10 timing sits above it.
    """)
    return


@app.cell
def _(case, pareto_front):
    front = pareto_front(case)
    return (front,)


@app.cell
def _(case, checks, front, optimum, ours):
    # every check of the paper's numbers shown below, computed once by the library
    paper_checks = {c.key: c for c in [
        checks.table10_total(),
        checks.table10_optimality(case, reference=optimum, front=front),
        checks.iwoa_pso_result(case, result=ours, reference=optimum),
        checks.max_speed_30s(case),
        checks.max_jerk_after(case),
        checks.max_jerk_before(case),
        checks.eq22_position(case),
        checks.eq22_rotation(case),
        checks.eq4_rows(case),
        checks.eq5_matrix(case),
        checks.eq19_inertia(),
        checks.elastic_sweep(case, known={case.objective.elastic: optimum}),
        checks.table2_corrections(),
        checks.tables_flagged(),
    ]}
    return (paper_checks,)


@app.cell(hide_code=True)
def _(mo):
    ext_button = mo.ui.run_button(label="Add TOPP-RA, Ruckig and the free_states family (≈ 8 s)")
    ext_button
    return (ext_button,)


@app.cell
def _(case, ext_button, mo, ours, run_baselines):
    if ext_button.value:
        with mo.status.spinner(title="TOPP-RA, Ruckig ..."):
            external = run_baselines(case, ours)
    else:
        external = None
    return (external,)


@app.cell
def _(before, external, front, mo, optimum, ours, paper_checks, plots, report):
    # keyed by method: each point has the marker and colour it has in the report and notebook 05
    _t10 = paper_checks["table10_optimality"].values
    _points = {
        "reference_optimum": (optimum.total_time, optimum.mean_jerk_squared),
        "optimized": (ours.evaluation.metrics.total_time, ours.evaluation.mean_jerk_squared),
        "paper_table10": (_t10["total_time"], _t10["mean_jerk_squared"]),
        "unoptimized": (before.metrics.total_time, before.mean_jerk_squared),
    }
    if external is not None:
        for _key in report.PARETO_LABELS:  # both TOPP-RA paths, four Ruckig variants, free_states
            _b = external.get(_key)
            if _b is not None:
                _points[_key] = (_b.total_time, _b.mean_jerk_squared)
    mo.vstack([
        plots.pareto_figure(front, _points,
                            title="Time against jerk (all Table 9 limits held on the fronts)",
                            labels={"optimized": "ours: IWOA-PSO (30 × 100)"},
                            free_front=external.free_front if external is not None else None),
        mo.ui.table([dict(zip(report.COMPARISON_COLUMNS, _r, strict=True))
                     for _r in report.comparison_rows(ours, external)], selection=None)
        if external is not None else mo.md(""),
        mo.md(f"Front computed in {front.wall_time_s:.1f} s: minimum feasible time "
              f"{front.total_time[0]:.2f} s. "
              + ("TOPP-RA's jerk is a finite-difference estimate of a piecewise-constant "
                 "acceleration, so it is huge: it is the time lower bound for the path, not a "
                 "smooth motion. The dotted front is the free_states family's (via-point "
                 "velocities and accelerations free, `jerklib.free_states`): it starts near "
                 "Ruckig's time and meets the C4 spline's front at long durations."
                 if external is not None else
                 "*Press the button above to add TOPP-RA, Ruckig and the free_states family.*")),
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


@app.cell
def _(case, compare, compare_button, mo, optimum, runs_ui):
    if compare_button.value:
        with mo.status.spinner(title="Seven optimizers ..."):
            comparison = compare(case, runs=int(runs_ui.value), reference=optimum)
    else:
        comparison = None
    return (comparison,)


@app.cell(hide_code=True)
def _(comparison, mo, np):
    mo.stop(comparison is None, mo.md("*Press the button to run the comparison.*"))
    _rows = [{"algorithm": r.algorithm, "mean f": round(r.mean, 4),
              "best f": round(r.best, 4), "worst f": round(r.worst, 4),
              "mean gap (%)": round(r.gap_mean_percent, 3),
              "best gap (%)": round(r.gap_best_percent, 3),
              "runs within 0.5%": r.within_0_5_percent,
              "feasible as found": f"{r.feasible_fraction:.0%}",
              "mean T (s)": round(float(np.mean(r.total_time)), 3),
              "wall (s)": round(r.wall_time_s, 2)} for r in comparison.records]
    _ref = comparison.reference_optimum
    mo.vstack([
        mo.md(f"Exact optimum f* = {_ref.objective:.4f} (T = {_ref.total_time:.3f} s); "
              f"{comparison.runs} seeds, {comparison.population} × {comparison.iterations}."),
        mo.ui.table(_rows, selection=None, pagination=False, show_download=False, show_search=False),
    ])
    return


@app.cell(hide_code=True)
def _(checks, mo, paper_checks):
    mo.md(f"""
    ## 3. The paper's inconsistencies, computed

    Each row is one check of `jerklib.paper.checks` (the same records the HTML report and
    `docs/findings.md` show); the details follow.

    {checks.to_markdown(paper_checks.values())}
    """)
    return


@app.cell(hide_code=True)
def _(mo, paper_checks):
    _total = paper_checks["table10_total"].values
    _opt = paper_checks["table10_optimality"].values
    mo.md(f"""
    **(a) Table 10 does not add up.** Its optimized intervals
    `{_total['intervals']}` sum to **{_total['sum']:.2f} s**; the table prints
    {_total['printed_total']} s (and the text's "10.15 s shorter" uses 19.85).

    **(b) Table 10's intervals are not optimal for Eq. (1).** Evaluated exactly they give
    Σ∫q'''²dt/T = **{_opt['mean_jerk_squared']:.1f}** °²/s⁶ (Eq. (1) = {_opt['objective']:.3f}
    with ∂ = {_opt['elastic']:g}). At the same total time {_opt['total_time']:.2f} s the best
    allocation reaches **{_opt['best_mean_jerk_squared_same_T']:.1f}**
    ({_opt['percent_less_jerk']:.0f}% less jerk), with every limit held: the paper's IWOA-PSO
    result is not the optimum of its own objective, whatever ∂ is (the time term is the same at
    equal T). The exact optimum is f = {_opt['optimum_objective']:.3f} at
    T = {_opt['optimum_total_time']:.3f} s.
    """)
    return


@app.cell(hide_code=True)
def _(mo, paper_checks):
    _after = paper_checks["max_jerk_after"]
    _before = paper_checks["max_jerk_before"]
    _a, _b = _after.values, _before.values
    _rows = [{"joint": j + 1,
              "paper 'after'": _a["printed"][j],
              "ours, unoptimized 30 s": round(_a["unoptimized_30s"][j], 3),
              "paper 'before'": _b["printed"][j],
              "ours, Table 10 timing": round(_a["table10"][j], 3)}
             for j in range(len(_a["printed"]))]
    mo.vstack([
        mo.md(f"""
    **(c) The "after optimization" maximum jerks are those of the unoptimized trajectory.**
    {_after.note} The Table 10 timing, 34% shorter, must have larger jerks — it does.

    **(d) The "before optimization" figures match neither** the 30 s trajectory nor the
    Table 10 timing (largest mismatch {_b['max_abs_difference_unoptimized']:.1f} and
    {_b['max_abs_difference_table10']:.1f} °/s³).
    """),
        mo.ui.table(_rows, selection=None, pagination=False, show_download=False, show_search=False),
    ])
    return


@app.cell(hide_code=True)
def _(mo, np, paper_checks):
    _pos = paper_checks["eq22_position"]
    _rot = paper_checks["eq22_rotation"]
    _p = _pos.values
    mo.md(f"""
    **(e) Eq. (22)'s tool position is {_p['z_offset_mm']:.0f} mm off forward kinematics in z.**
    FK of Table 7 at P5 (Table 8) gives p = `{np.round(_p['fk_mm'], 1).tolist()}` mm; Eq. (22)
    prints `{np.round(_p['printed_mm'], 1).tolist()}` mm. {_pos.note}

    **(f) Eq. (22) entry (2,2) is a typo.** FK gives {_rot.values['entry_fk']:.4f}; the paper
    prints {_rot.values['entry_printed']}. {_rot.note}
    """)
    return


@app.cell(hide_code=True)
def _(mo, paper_checks):
    _c = paper_checks["table2_corrections"]
    mo.md("**(g) Table 2 has typos and extraction damage.** jerklib follows Mirjalili's reference "
          "code, whose numbers Tables 4–6 follow (`jerklib.paper.TABLE2_CORRECTIONS`):\n\n"
          + "\n".join(f"- **{x['function']}**: {x['correction']}"
                      for x in _c.values["corrections"]))
    return


@app.cell(hide_code=True)
def _(tables, json, mo):
    _why = {"below_optimum": "mean below the known minimum",
            "negative_mean": "negative mean of a non-negative function",
            "negative_std": "negative standard deviation",
            "std_exceeds_bound": "standard deviation larger than 20 runs allow",
            "std_equals_mean": "standard deviation equal to the mean",
            "extraction": "damaged in extraction", "suspect": "doubtful"}
    _tables = tables.load_paper_tables()
    _flagged = [(k, v) for k, v in _tables.items() if v["flag"]]
    _kinds = {}
    for (_fn, _stat, _alg), _v in _flagged:
        _label = " and ".join(_why.get(f, f) for f in _v["flag"].split(";"))
        _kinds.setdefault(_label, []).append(f"{_fn} {_stat} {tables.LABELS[_alg]}")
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
    flagged cells; those damaged in extraction or doubtful aside, none of them can be):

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
