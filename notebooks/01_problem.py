import marimo

__generated_with = "0.26.0"
app = marimo.App(
    width="medium",
    app_title="01 · The time-jerk problem (Section II.A)",
    html_head_file="head.html",
)


@app.cell(hide_code=True)
def _():
    from dataclasses import replace

    import marimo as mo

    from jerklib import paper
    from jerklib.baselines.spline_family import reference_optimum
    from jerklib.case import load_case
    from jerklib.evaluation import evaluate
    from jerklib.objective import TimeJerkObjective
    from jerklib.outputs import plots
    from jerklib.paper import checks
    from jerklib.planning import plan, settings_with

    return (
        TimeJerkObjective,
        checks,
        evaluate,
        load_case,
        mo,
        paper,
        plan,
        plots,
        reference_optimum,
        replace,
        settings_with,
    )


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    # The time-jerk objective (Section II.A, Eq. 1)

    The manipulator passes through $n+1$ via points (Table 8). The decision variables are the
    $n = 5$ **time intervals** $t_i$ between consecutive via points; the joint trajectories are the
    quintic B-spline through the via points at the cumulative times (notebook 02). The paper's
    objective, as jerklib reads it (angles in degrees, times in seconds, $N = 6$ joints):

    $$
    \min f = K_T\,N\sum_{i=1}^{n} t_i
      \;+\; \partial\,K_J \sum_{j=1}^{N} \frac{1}{T}\int_0^T \dddot q_j(t)^2\,dt
      \;+\; a_1\sum V_c + a_2 \sum A_c + a_3 \sum J_c ,
    \qquad K_T + K_J = 1,
    $$

    subject to $|\dot q_j| \le V_{jm}$, $|\ddot q_j| \le A_{jm}$, $|\dddot q_j| \le J_{jm}$
    (the extraction prints $\ddot q$ for the last two; they are acceleration and jerk).
    $V_c, A_c, J_c$ are the amounts by which the *exact* maxima exceed the limits, so the last
    three terms are penalties that vanish on feasible timings.
    """)
    return


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    ## Table 1: the symbols

    | symbol | meaning | here |
    |:---|:---|:---|
    | $N$ | number of robot joints | 6 |
    | $n$ | number of intervals (the paper: "via points") | 5 (6 via points) |
    | $K_T$ | time weighting coefficient | slider below (paper: 0.7) |
    | $t_i$ | time interval between two via points | the decision variables, s |
    | $K_J$ | jerk weighting coefficient | $1 - K_T$ (paper: 0.3) |
    | $T$ | total travelling time $\sum t_i$ | s |
    | $\dot q_j, \ddot q_j, \dddot q_j$ | velocity, acceleration, jerk of joint $j$ | °/s, °/s², °/s³ |
    | $V_{jm}, A_{jm}, J_{jm}$ | limits of joint $j$ | Table 9 (below) |
    | $V_c, A_c, J_c$ | exceeded values of the limits | penalty terms |
    | $\partial$ | "elastic coefficient" balancing the orders of magnitude | **not given** by the paper; 0.3 by default |

    The paper never states $\partial$. With $K_T = 0.7$, $\partial = 0.3$ puts the exact optimum at
    $T \approx 19.89$ s, the closest round value to the paper's 19.85 s; the sweep at the bottom
    shows how strongly $T$ depends on it.
    """)
    return


@app.cell
def _(load_case, mo):
    case = load_case(mo.notebook_dir().parent / "data" / "paper_case.toml")
    return (case,)


@app.cell(hide_code=True)
def _(case, mo):
    _lim = case.limits
    mo.vstack([
        mo.md("## Table 9: the limits (from `data/paper_case.toml`)"),
        mo.ui.table(
            [
                {"joint": j + 1, "velocity (°/s)": float(_lim.velocity[j]),
                 "acceleration (°/s²)": float(_lim.acceleration[j]),
                 "jerk (°/s³)": float(_lim.jerk[j])}
                for j in range(case.n_joints)
            ],
            selection=None, pagination=False, show_download=False, show_search=False,
        ),
    ])
    return


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    ## Move the weights

    * **$K_T$** trades total time against mean squared jerk ($K_J = 1 - K_T$ follows).
    * **$\partial$** rescales the jerk term only, so it acts like $K_J$ but without touching the time term.
    * **Penalty weight** $a_1 = a_2 = a_3$ (per unit of excess). The *exact* optimum below is computed
      with the limits as hard constraints (SLSQP on the exact maxima,
      `jerklib.baselines.reference_optimum`), so it does not depend on the penalty. The penalty
      matters to a metaheuristic, which only sees $f$: the IWOA-PSO run next to it
      (`jerklib.planning.plan`, 30 × 100) shows its raw best point. With a small weight the
      optimizer happily trades limit violations for time.
    """)
    return


@app.cell(hide_code=True)
def _(mo):
    k_t = mo.ui.slider(0.05, 0.95, step=0.05, value=0.7, label="K_T", show_value=True)
    elastic = mo.ui.slider(
        steps=[0.01, 0.03, 0.1, 0.2, 0.3, 0.5, 1.0, 3.0, 10.0], value=0.3,
        label="∂ (elastic)", show_value=True,
    )
    penalty = mo.ui.slider(
        steps=[0.0, 0.1, 1.0, 10.0, 100.0, 1000.0, 10000.0], value=1000.0,
        label="penalty weight a₁ = a₂ = a₃", show_value=True,
    )
    mo.hstack([k_t, elastic, penalty], justify="start", gap=2)
    return elastic, k_t, penalty


@app.cell
def _(
    TimeJerkObjective,
    case,
    elastic,
    evaluate,
    k_t,
    penalty,
    plan,
    reference_optimum,
    replace,
    settings_with,
):
    weights = replace(
        case.objective.with_k_t(k_t.value), elastic=float(elastic.value),
        penalty=(float(penalty.value),) * 3,
    )
    weighted = replace(case, objective=weights)
    optimum = reference_optimum(weighted, weights)
    optimum_eval = evaluate(case, optimum.intervals)
    objective = TimeJerkObjective(weighted)
    optimum_terms = objective.terms(optimum_eval.intervals[None])
    run = plan(settings_with(weighted))
    raw_x = run.optimizer.x
    raw_terms = objective.terms(raw_x[None])
    raw_eval = evaluate(case, raw_x)
    return (
        optimum,
        optimum_eval,
        optimum_terms,
        raw_eval,
        raw_terms,
        raw_x,
        run,
        weights,
    )


@app.cell(hide_code=True)
def _(mo, optimum, optimum_terms, raw_eval, raw_terms, raw_x, run, weights):
    def _row(label, h, terms, feasible):
        return {
            "timing": label,
            **{f"t{i + 1} (s)": round(float(x), 3) for i, x in enumerate(h)},
            "T (s)": round(float(sum(h)), 3),
            "time term": round(float(terms.time[0]), 3),
            "jerk term": round(float(terms.jerk[0]), 3),
            "penalty": round(float(terms.penalty[0]), 3),
            "f": round(float(terms.total[0]), 3),
            "within limits": feasible,
        }

    _binding = raw_eval.binding()
    mo.vstack([
        mo.md(
            f"**K_T = {weights.k_t:.2f}, K_J = 1 − K_T = {weights.k_j:.2f}**, ∂ = {weights.elastic:g}, "
            f"a = {weights.penalty[0]:g}. Exact optimum: T = **{optimum.total_time:.3f} s**, "
            f"jerk term = **{float(optimum_terms.jerk[0]):.3f}** "
            f"(mean squared jerk Σ∫q'''²dt/T = {optimum.mean_jerk_squared:.2f} °²/s⁶)."
        ),
        mo.ui.table(
            [
                _row("exact optimum (SLSQP)", optimum.intervals, optimum_terms, optimum.feasible),
                _row("IWOA-PSO raw best (penalised)", raw_x, raw_terms, raw_eval.feasible),
            ],
            selection=None, pagination=False, show_download=False, show_search=False,
        ),
        mo.md(
            f"IWOA-PSO raw best: most used limit = {_binding[0]} of joint {_binding[1] + 1} at "
            f"{_binding[2]:.1%} of its limit. `plan` then stretches it uniformly to feasibility "
            f"(scale {run.repair_scale:.4f}, T = {run.evaluation.metrics.total_time:.3f} s)."
        ),
    ])
    return


@app.cell
def _(optimum_eval, plots, raw_eval):
    plots.utilization_figure(
        {"reference_optimum": optimum_eval.utilization, "optimized": raw_eval.utilization},
        title="Utilisation of the limits: exact maximum / limit per joint",
        labels={"reference_optimum": "exact optimum", "optimized": "IWOA-PSO raw best"})
    return


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    ## How strongly does $T$ depend on $\partial$?

    The exact optimum at $K_T = 0.7$ for a range of $\partial$ (computed once, independent of the
    sliders). The paper's $T = 19.85$ s is marked.
    """)
    return


@app.cell
def _(case, checks):
    sweep = checks.elastic_sweep(case, elastic=[0.03, 0.1, 0.2, 0.3, 0.5, 1.0, 3.0])
    return (sweep,)


@app.cell(hide_code=True)
def _(mo, paper, plots, sweep):
    mo.vstack([
        plots.elastic_sweep_figure(sweep.values["elastic"], sweep.values["total_time"],
                                   printed=paper.TABLE10_TOTAL_PRINTED,
                                   title=f"Optimal total time against ∂ (K_T = {sweep.values['k_t']:g})"),
        mo.md(sweep.note),
    ])
    return


if __name__ == "__main__":
    app.run()
