import marimo

__generated_with = "0.26.0"
app = marimo.App(
    width="medium",
    app_title="04 · Experiment 1: 23 benchmark functions (Section IV.A)",
    html_head_file="head.html",
)


@app.cell(hide_code=True)
def _():
    import marimo as mo

    from jerklib.experiments import functions, runner, tables
    from jerklib.experiments.config import ALGORITHM_ORDER, BenchConfig
    from jerklib.experiments.results import ExperimentResult
    from jerklib.outputs.plots import experiment_convergence_figure

    return (
        ALGORITHM_ORDER,
        BenchConfig,
        ExperimentResult,
        experiment_convergence_figure,
        functions,
        mo,
        runner,
        tables,
    )


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    # Experiment 1: seven optimizers on 23 benchmark functions (Section IV.A)

    Population 30, 500 iterations, 20 independent runs per (algorithm, function) pair, as in the
    paper. The numbers shown are the cached results of `jerklib bench --out data/bench`
    (`data/bench/bench.json`); the paper's printed Tables 4–6 are in `jerklib/paper/paper_tables.csv`,
    with the impossible cells flagged (⚠). The button at the bottom recomputes a small subset live.
    """)
    return


@app.cell(hide_code=True)
def _(functions, mo):
    def _range(f):
        lo, hi = set(f.lower.tolist()), set(f.upper.tolist())
        if len(lo) == 1 and len(hi) == 1:
            return f"[{f.lower[0]:g}, {f.upper[0]:g}]"
        return " × ".join(f"[{a:g}, {b:g}]" for a, b in zip(f.lower, f.upper, strict=True))

    mo.vstack([
        mo.md("## Table 2: the test functions (`jerklib.experiments.functions`, reference-code definitions)"),
        mo.ui.table(
            [{"function": f.name, "name": f.title, "kind": f.kind, "dim": f.dim,
              "range": _range(f), "min": f"{f.optimum:.6g}"} for f in functions.all_functions()],
            selection=None, pagination=False, show_download=False, show_search=False,
        ),
        mo.md("Where these differ from the printed Table 2 (F5, F6, F8, F13, F14, F17, F19, ...), "
              "Table 2 has typos or extraction damage; notebook 06 lists them."),
    ])
    return


@app.cell
def _(ExperimentResult, mo, tables):
    cached = ExperimentResult.read(mo.notebook_dir().parent / "data" / "bench" / "bench.json")
    paper_tables = tables.load_paper_tables()
    cached_markdown = cached.to_markdown(paper_tables)
    return cached, cached_markdown, paper_tables


@app.cell(hide_code=True)
def _(cached, cached_markdown, mo):
    def sections(markdown):
        """Split ``ExperimentResult.to_markdown`` output at its ### headings."""
        head, *parts = markdown.split("\n### ")
        return head, {p.split("\n", 1)[0]: "### " + p for p in parts}

    _head, _parts = sections(cached_markdown)
    _meta = cached.meta
    mo.vstack([
        mo.md(f"## Tables 4–6, Wilcoxon and Friedman: ours beside the paper's\n\n{_head}\n\n"
              f"Cached run: commit `{_meta.get('git_commit')}`, {_meta.get('wall_s')} s on "
              f"{_meta.get('jobs')} processes (numpy {_meta.get('numpy')}, scipy {_meta.get('scipy')})."),
        mo.ui.tabs({title.split(":")[0].split(",")[0]: mo.md(text) for title, text in _parts.items()}),
    ])
    return (sections,)


@app.cell(hide_code=True)
def _(cached, mo):
    _fr = cached.statistics["friedman"]
    _best = min(_fr["mean_ranks"], key=_fr["mean_ranks"].get)
    _w = cached.statistics["wins"]
    mo.md(f"""
    **What the cached run says.** Friedman χ² = {_fr['statistic']:.2f} (p = {_fr['p_value']:.1e}):
    the algorithms differ. By our mean ranks the best is **{_best}**
    ({_fr['mean_ranks'][_best]:.2f}), IWOA-PSO ranks {_fr['mean_ranks']['iwoa-pso']:.2f};
    by the paper's printed means IWOA-PSO ranks first ({_fr['paper_mean_ranks']['iwoa-pso']:.2f}).
    IWOA-PSO against each peer (Wilcoxon, functions better / equal / worse):
    {", ".join(f"{a}: {v['+']}/{v['=']}/{v['-']}" for a, v in _w.items())}.
    The paper's "0" for IWOA-PSO on F1–F4 is not reproduced (ours reach 1e-14 on F1, but
    stall on F3 and F4).
    """)
    return


@app.cell(hide_code=True)
def _(functions, mo):
    curves_ui = mo.ui.multiselect(functions.NAMES, value=["F1", "F5", "F10", "F21"],
                                  label="Figure 3: functions", max_selections=6)
    curves_ui
    return (curves_ui,)


@app.cell
def _(cached, curves_ui, experiment_convergence_figure):
    experiment_convergence_figure(
        cached, curves_ui.value or ["F1"],
        "Figure 3: mean best-so-far − known minimum (20 runs, cached)",
    )
    return


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    ## Recompute a subset live

    Runs `jerklib.experiments.runner.run_experiment` in this process on the chosen subset, with the same
    per-run seeds as the full experiment (`SeedSequence([seed, a, k, r])`), so with 20 runs and
    500 iterations the cells match the cached ones exactly. Nothing runs until you press the
    button.
    """)
    return


@app.cell(hide_code=True)
def _(ALGORITHM_ORDER, functions, mo):
    live_algos = mo.ui.multiselect(list(ALGORITHM_ORDER), value=["iwoa-pso", "pso"],
                                   label="algorithms")
    live_funcs = mo.ui.multiselect(functions.NAMES, value=["F1", "F9"], label="functions")
    live_runs = mo.ui.slider(2, 20, step=1, value=5, label="runs", show_value=True)
    live_iters = mo.ui.dropdown(["50", "100", "200", "500"], value="500", label="iterations")
    live_button = mo.ui.run_button(label="Run the subset")
    mo.vstack([mo.hstack([live_algos, live_funcs], justify="start", gap=2),
               mo.hstack([live_runs, live_iters, live_button], justify="start", gap=2)])
    return live_algos, live_button, live_funcs, live_iters, live_runs


@app.cell(hide_code=True)
def _(
    BenchConfig,
    experiment_convergence_figure,
    runner,
    live_algos,
    live_button,
    live_funcs,
    live_iters,
    live_runs,
    mo,
    paper_tables,
    sections,
):
    mo.stop(not live_button.value, mo.md("*Press **Run the subset** to compute.*"))
    live_config = BenchConfig(
        algorithms=tuple(live_algos.value), functions=tuple(live_funcs.value),
        runs=int(live_runs.value), iters=int(live_iters.value),
    )
    with mo.status.spinner(title="Running the subset ..."):
        live = runner.run_experiment(live_config, jobs=1, paper=paper_tables)
    live_results = live.records
    live_markdown = live.to_markdown(paper_tables)
    _head, _parts = sections(live_markdown)
    _wall = sum(r.wall_s for r in live_results)
    mo.vstack([
        mo.md(f"Computed in {_wall:.1f} s.\n\n{_head}"),
        mo.ui.tabs({t.split(":")[0].split(",")[0]: mo.md(x) for t, x in _parts.items()}),
        experiment_convergence_figure(live, title="Live: mean best-so-far − known minimum"),
    ])
    return live, live_config, live_markdown, live_results


if __name__ == "__main__":
    app.run()
