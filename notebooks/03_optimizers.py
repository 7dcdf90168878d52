import marimo

__generated_with = "0.26.0"
app = marimo.App(
    width="medium",
    app_title="03 · PSO, WOA, IWOA, IWOA-PSO (Section III)",
    html_head_file="head.html",
)


@app.cell(hide_code=True)
def _():
    import marimo as mo

    from jerklib.experiments import functions
    from jerklib.optimizers import ALGORITHMS
    from jerklib.outputs import plots
    from jerklib.paper import checks

    return ALGORITHMS, checks, functions, mo, plots


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    # The optimizers (Section III)

    ## PSO (Eqs. 6–8)

    $$v_{ij}^{t+1} = w\,v_{ij}^t + c_1 r_1\,(p_{ij}^t - x_{ij}^t) + c_2 r_2\,(p_{gj}^t - x_{ij}^t),\qquad
    x_{ij}^{t+1} = x_{ij}^t + v_{ij}^{t+1},\qquad
    w = w_{\max} - (w_{\max} - w_{\min})\,t/t_{\max}$$

    with $w_{\max} = 0.9$, $w_{\min} = 0.4$, $c_1 = c_2 = 2$. (Eq. 6 misprints $x^{t+1}$ in the
    cognitive term; it is $x^t$.)

    ## WOA (Eqs. 9–17)

    Encircling, $p < 0.5$ and $|A| < 1$: $D = |C X^* - X|$, $X^{t+1} = X^* - A D$, with
    $A = 2 a r - a$, $C = 2 r$, $a = 2 - 2t/t_{\max}$. Spiral, $p \ge 0.5$:
    $X^{t+1} = D' e^{bl}\cos(2\pi l) + X^*$ with $D' = |X^* - X|$. Search, $|A| \ge 1$:
    $X^{t+1} = X_{rand} - A\,|C X_{rand} - X|$. As in Mirjalili's reference code, $r_1, r_2, p, l$
    are drawn once per whale, $b = 1$ and $l \in [a_2, 1]$ (`jerklib.optimizers.woa`).

    ## IWOA (Eqs. 18–20)

    Two changes: an adaptive threshold replaces 0.5, and an inertia weight scales the moves,

    $$p' = 1 - \log_{10}\!\left(1 + 9\,\frac{t}{t_{\max}}\right),\qquad
    w(t) = e^{-(t/t_{\max})^k},\qquad
    X^{t+1} = \begin{cases} X^* - w A D & p < p' \\ w D' e^{bl}\cos(2\pi l) + X^* & p \ge p'\end{cases}$$

    $p'$ falls from 1 to 0, but **not linearly** as the text says: it is concave in $t$ (Figure 1,
    right). Early on almost every whale encircles; late, almost every whale spirals.
    """)
    return


@app.cell(hide_code=True)
def _(mo):
    k_ui = mo.ui.slider(0.05, 3.0, step=0.05, value=0.4, label="k (Eq. 19)", show_value=True)
    k_ui
    return (k_ui,)


@app.cell
def _(checks, k_ui, mo, plots):
    _eq19 = checks.eq19_inertia(k=k_ui.value, t_max=500)
    _lo, _hi = _eq19.values["band_t_over_t_max"]
    mo.vstack([
        mo.hstack([plots.inertia_figure(500, k_ui.value), plots.threshold_figure(500)],
                  widths=[3, 2]),
        mo.md(
            f"With k = {k_ui.value:g}, w runs from 1 to e⁻¹ = {_eq19.values['w_end']:.3f} (every k "
            f"ends at e⁻¹; k only bends the curve). The paper says k = 0.4 keeps w in [0.4, 0.9] — "
            f"w(0) = 1 for every k and w(t_max) = 0.368 for every k, so w lies in [0.4, 0.9] only "
            f"between t/t_max = {_lo:.2g} and {_hi:.2g} (green band)."
        ),
    ])
    return


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    ## The hybrid IWOA-PSO (Section III.D, Figure 2)

    Step through the procedure; the right-hand column says what `jerklib.optimizers.iwoa_pso`
    does where the paper is ambiguous.
    """)
    return


@app.cell(hide_code=True)
def _(mo):
    step_ui = mo.ui.slider(1, 6, step=1, value=1, label="step", show_value=True)
    step_ui
    return (step_ui,)


@app.cell(hide_code=True)
def _(mo, step_ui):
    _steps = [
        ("Initialise the parameters of IWOA and PSO; a random population of N.",
         "Uniform in the box; N must be even (two equal halves)."),
        ("Split the population at random into S1 and S2 of equal size; S1 runs IWOA, S2 runs PSO.",
         "Slots 0..N/2−1 are S1 and the rest S2, fixed for the run (i.i.d. initial points make "
         "that a random split)."),
        ("Update S1 by Eq. (20) and S2 by Eqs. (6)–(8).",
         "The whale leader and the swarm best are both the best point found so far."),
        ("Rank each subpopulation by fitness; the better 50% of each form S3.",
         "The ranking uses each slot's last evaluated fitness, so one evaluation per iteration "
         "keeps the budget equal to the other algorithms'."),
        ("Cross over pairs in S3 (Eq. 21) with probability P_c; children return to their "
         "parents' slots.",
         "S3 is paired by rank (1st with 2nd, ...); one r per pair; P_c = 0.3 (Table 3) or "
         "0.4 (Section IV.B)."),
        ("Evaluate, update the global best; repeat until t_max.",
         "PSO personal bests belong to slots; velocities stay with slots."),
    ]
    _rows = "\n".join(
        f"| {'▶' if i + 1 == step_ui.value else ''} {i + 1} | "
        f"{'**' + s + '**' if i + 1 == step_ui.value else s} | {c} |"
        for i, (s, c) in enumerate(_steps)
    )
    mo.md("| | paper (Section III.D) | jerklib's reading |\n|:---|:---|:---|\n" + _rows)
    return


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    ### The crossover of Eq. (21)

    $x_i(k+1) = r\,y_i(k) + (1-r)\,x_i(k)$, $y_i(k+1) = r\,x_i(k) + (1-r)\,y_i(k)$: both children
    lie on the segment between the parents, symmetric about its midpoint. A pair crosses over when
    a uniform number $u$ is below $P_c$ ("if the random number is greater than $P_c$ the two
    parents pass unchanged").
    """)
    return


@app.cell(hide_code=True)
def _(mo):
    r_ui = mo.ui.slider(0.0, 1.0, step=0.05, value=0.3, label="r", show_value=True)
    u_ui = mo.ui.slider(0.0, 1.0, step=0.05, value=0.2, label="u (random draw)", show_value=True)
    pc_ui = mo.ui.slider(0.0, 1.0, step=0.05, value=0.4, label="P_c", show_value=True)
    mo.hstack([r_ui, u_ui, pc_ui], justify="start", gap=2)
    return pc_ui, r_ui, u_ui


@app.cell
def _(pc_ui, plots, r_ui, u_ui):
    plots.crossover_figure([-2.0, 1.0], [3.0, -1.5], u_ui.value, r_ui.value, pc_ui.value)
    return


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    ## An optimizer, stepped live on a 2-D benchmark

    The population of the chosen algorithm (`jerklib.optimizers.ALGORITHMS[name]`, driven by its
    `ask()` / `tell(f)` interface) after the chosen number of iterations, on a contour map of the
    function. Moving the iteration slider recomputes the run from its seed up to that iteration
    (cheap: 40 iterations of 20 points).
    """)
    return


@app.cell(hide_code=True)
def _(ALGORITHMS, mo):
    algo_ui = mo.ui.dropdown(list(ALGORITHMS), value="iwoa-pso", label="algorithm")
    func_ui = mo.ui.dropdown(
        {"F16 six-hump camel": "F16", "F17 Branin": "F17", "F18 Goldstein-Price": "F18",
         "F14 Shekel's foxholes": "F14"},
        value="F16 six-hump camel", label="function",
    )
    iter_ui = mo.ui.slider(0, 40, step=1, value=10, label="iteration", show_value=True)
    seed_ui = mo.ui.number(0, 1000, value=0, label="seed")
    mo.hstack([algo_ui, func_ui, iter_ui, seed_ui], justify="start", gap=2)
    return algo_ui, func_ui, iter_ui, seed_ui


@app.cell
def _(functions, func_ui):
    bench_fn = functions.get(func_ui.value)
    return (bench_fn,)


@app.cell
def _(ALGORITHMS, algo_ui, bench_fn, iter_ui, seed_ui):
    strategy = ALGORITHMS[algo_ui.value](bench_fn.lower, bench_fn.upper, pop=20, iters=40,
                                         seed=int(seed_ui.value))
    strategy.tell(bench_fn(strategy.ask()))  # the initial population
    while strategy.nit < iter_ui.value and not strategy.done:  # HHO asks hawk by hawk
        strategy.tell(bench_fn(strategy.ask()))
    return (strategy,)


@app.cell
def _(algo_ui, bench_fn, plots, strategy):
    plots.population_figure(
        bench_fn, strategy.population, strategy.best_x,
        title=f"{algo_ui.value} on {bench_fn.name} ({bench_fn.title}), iteration {strategy.nit}: "
              f"best f = {strategy.best_f:.6g} (optimum {bench_fn.optimum:.6g})")
    return


if __name__ == "__main__":
    app.run()
