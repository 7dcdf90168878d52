import marimo

__generated_with = "0.26.0"
app = marimo.App(
    width="medium",
    app_title="02 · The quintic B-spline (Section II.B)",
    html_head_file="head.html",
)


@app.cell(hide_code=True)
def _():
    import marimo as mo
    import numpy as np
    from scipy.interpolate import make_interp_spline

    from jerklib import paper, uniform_knots
    from jerklib.case import load_case
    from jerklib.evaluation import evaluate
    from jerklib.outputs import plots
    from jerklib.paper import checks

    return checks, evaluate, load_case, make_interp_spline, mo, np, paper, plots, uniform_knots


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    # The quintic B-spline (Section II.B, Eqs. 2–5)

    Each joint angle is a B-spline curve $p(u) = \sum_i V_i\,N_{i,k}(u)$ (Eq. 2) of degree
    $k = 5$, whose basis functions follow the Cox–de Boor recursion (Eq. 3):

    $$
    N_{i,0}(u) = \begin{cases}1 & u_i \le u < u_{i+1}\\ 0 & \text{otherwise}\end{cases},\qquad
    N_{i,k}(u) = \frac{u-u_i}{u_{i+k}-u_i}N_{i,k-1}(u) + \frac{u_{i+k+1}-u}{u_{i+k+1}-u_{i+1}}N_{i+1,k-1}(u),
    \quad \tfrac00 = 0 .
    $$

    The knots are the via-point times $0, t_1, t_1+t_2, \dots, T$, the end knots repeated six
    times. $n+1 = 6$ via points give $n + 5 = 10$ control points ("10 control vertices",
    Section IV.B): $n+1$ interpolation conditions plus zero velocity and acceleration at both ends.
    jerklib builds the identical spline as C⁴ quintic Hermite segments (`jerklib.spline`); below,
    the basis comes from `scipy.interpolate.BSpline.design_matrix` (a library Cox–de Boor), and
    jerklib is checked against scipy and against the paper's own matrices.

    **Move the intervals** (the 30 s trajectory of the paper is 6 s each): the knots, the basis,
    and Figures 5–8 below follow.
    """)
    return


@app.cell(hide_code=True)
def _(mo):
    intervals_ui = mo.ui.array(
        [mo.ui.slider(1.0, 12.0, step=0.25, value=6.0, label=f"t{i + 1} (s)", show_value=True)
         for i in range(5)],
        label="Time intervals",
    )
    intervals_ui
    return (intervals_ui,)


@app.cell(hide_code=True)
def _(load_case, mo):
    case = load_case(mo.notebook_dir().parent / "data" / "paper_case.toml")
    return (case,)


@app.cell
def _(case, evaluate, intervals_ui, make_interp_spline, np):
    h = np.array(intervals_ui.value, dtype=float)
    ev = evaluate(case, h)
    breaks = ev.trajectory.breaks
    _motion = ev.trajectory.sample(20.0)
    t_samples, derivs = _motion.t, _motion.derivatives
    # scipy's clamped quintic interpolant with zero end velocity/acceleration: the same spline
    _zero = np.zeros(case.n_joints)
    scipy_spline = make_interp_spline(
        breaks, case.via_points, k=5, bc_type=([(1, _zero), (2, _zero)], [(1, _zero), (2, _zero)])
    )
    scipy_gap = float(np.max(np.abs(scipy_spline(t_samples) - derivs[0])))
    return breaks, derivs, ev, h, scipy_gap, scipy_spline, t_samples


@app.cell
def _(breaks, mo, np, plots, scipy_gap, scipy_spline):
    _fig = plots.basis_figure(scipy_spline.t, 5, breaks,
                              title="Eq. (3): the 10 quintic basis functions on the via-time knots")
    mo.vstack([
        _fig,
        mo.md(
            f"Knot vector (s): `{np.round(scipy_spline.t, 3).tolist()}` — {scipy_spline.t.size} knots, "
            f"{scipy_spline.c.shape[0]} control points. jerklib's spline and scipy's "
            f"`make_interp_spline(..., k=5, bc_type=zero v, a)` differ by at most "
            f"**{scipy_gap:.1e}°** on this timing."
        ),
    ])
    return


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    ## Eqs. (4) and (5): the paper's uniform-knot construction, checked

    With **equal** intervals the interior knots are uniform and the paper's matrix form applies.
    Eq. (4) is the collocation system for the control points $V_0,\dots,V_{n+4}$: the first and
    last two rows impose zero acceleration and velocity at the ends, the middle rows interpolate
    the via points,

    $$
    \begin{bmatrix}
    1 & 2 & -6 & 2 & 1 \\
    1 & 10 & 0 & -10 & 1 \\
    1 & 26 & 66 & 26 & 1 \\
     & \ddots & \ddots & \ddots & & \ddots \\
     & & 1 & 26 & 66 & 26 & 1\\
     & & 1 & 10 & 0 & -10 & 1\\
     & & 1 & 2 & -6 & 2 & 1
    \end{bmatrix} V = 120\,[0,\,0,\,P_0,\dots,P_n,\,0,\,0]^T ,
    $$

    and Eq. (5) evaluates segment $i$ at the local parameter $u\in[0,1]$:
    $p(u) = \tfrac{1}{120}\,[1\;u\;u^2\;u^3\;u^4\;u^5]\,M\,[V_{i-2},\dots,V_{i+3}]^T$.

    The matrix above is as printed. Three misprints: the velocity rows $[1, 10, 0, -10, 1]$ lost a
    sign (see the check below); the paper's prefactor in Eq. (5) reads $1/120!$ ($\approx 1.5\cdot10^{-199}$, which would
    flatten every trajectory to zero) — it is $1/120$; and the second row of $M$ is printed
    $[-5, 50, 0, 50, 5, 0]$, whose entries do not sum to zero (the derivative of a partition of
    unity must), where the uniform quintic B-spline gives $[-5, -50, 0, 50, 5, 0]$. Below, $M$
    is recomputed from scipy's uniform basis element and both are used on the paper's case.
    """)
    return


@app.cell
def _(case, checks, uniform_knots):
    # Eq. (4) and Eq. (5) as printed against the uniform quintic basis element
    # (jerklib.uniform_knots), each solved and evaluated on the 6 s case (jerklib.paper.checks)
    eq4 = checks.eq4_rows(case)
    eq5 = checks.eq5_matrix(case)
    V4 = uniform_knots.control_points(case.via_points, 6.0)
    return V4, eq4, eq5


@app.cell(hide_code=True)
def _(V4, eq4, eq5, mo, np):
    _eq4_table = "| row | from the basis | printed in the paper |\n|:---|:---|:---|\n" + "\n".join(
        f"| {_k} | {' '.join(f'{_v:g}' for _v in eq4.values['derived'][_k])} | "
        f"*{' '.join(f'{_v:g}' for _v in eq4.values['printed'][_k])}* |"
        for _k in ("value", "velocity", "acceleration"))
    _cells = ", ".join(
        f"({r},{c}): printed {eq5.values['printed'][r - 1][c - 1]:g}, uniform basis "
        f"{eq5.values['derived'][r - 1][c - 1]:g}" for r, c in eq5.values["differing_cells_1based"])
    mo.md(f"""
    * $M$ from scipy's basis element (rounded): `{np.asarray(eq5.values['derived']).astype(int).tolist()}`
      (largest rounding residue {eq5.values['rounding_residue']:.1e}).
      Entries that differ from the printed $M$: {_cells or "none"}.
    * Rows of Eq. (4) from the same basis (value, velocity, acceleration at a knot), beside the
      printed ones:

    {_eq4_table}

      The printed velocity row
      $[1, 10, 0, -10, 1]$ is not antisymmetric — a lost sign: a derivative row of a symmetric
      basis must read $\\pm[-1, -10, 0, 10, 1]$. Solved with the printed row, the end velocity is not
      zero and the spline is off by up to {eq4.values['gap_printed_rows_deg']:.1f}°.
    * Eq. (4) solved for the 10 control points of the paper's case (6 s intervals); first row
      $V_0$ = `{np.round(V4[0], 3).tolist()}`.
    * **Eq. (4) and Eq. (5) with 1/120 and the corrected signs reproduce jerklib's spline**: largest difference
      over all joints and segments **{eq5.values['gap_derived_matrix_deg']:.1e}°**.
    * With the printed $M$ (sign lost in row 2) the curve is off by up to
      {eq5.values['gap_printed_matrix_deg']:.1f}°; with $1/120!$ instead of $1/120$ every angle
      would be about $10^{{-197}}$ of its value.
    """)
    return


@app.cell(hide_code=True)
def _(mo):
    mo.md(r"""
    ## Figures 5–8: angle, velocity, acceleration and jerk

    For the timing set by the sliders above (the paper's figures are the 6 s × 5 = 30 s case,
    the default). Dots mark the via points; dashed lines are the Table 9 limits where a curve
    comes near them.
    """)
    return


@app.cell
def _(case, derivs, h, plots, t_samples):
    _titles = {"angle": "Figure 5: joint angles (°)", "velocity": "Figure 6: joint velocities (°/s)",
               "acceleration": "Figure 7: joint accelerations (°/s²)",
               "jerk": "Figure 8: joint jerks (°/s³)"}
    _limits = case.limits.as_dict()
    _name = f"T = {h.sum():g} s"
    figures = [plots.joint_derivative_figure({_name: (t_samples, derivs[plots.KIND_INDEX[k]])}, k,
                                             _limits.get(k), title=title)
               for k, title in _titles.items()]
    return (figures,)


@app.cell
def _(figures, mo):
    mo.vstack(figures[:2])
    return


@app.cell
def _(figures, mo):
    mo.vstack(figures[2:])
    return


@app.cell
def _(case, checks, evaluate):
    speed_check = checks.max_speed_30s(case)
    uniform_eval = evaluate(case, [6.0] * case.n_intervals)
    return speed_check, uniform_eval


@app.cell(hide_code=True)
def _(ev, h, mo, np, speed_check, uniform_eval):
    _m30, _m = uniform_eval.metrics, ev.metrics
    _rows = []
    for _j in range(6):
        _rows.append({
            "joint": _j + 1,
            "max |q'| 30 s (ours)": round(float(_m30.max_velocity[_j]), 3),
            "max |q'| 30 s (paper)": speed_check.values["printed"][_j],
            "max |q'''| 30 s (ours)": round(float(_m30.max_jerk[_j]), 3),
            "∫q'''² dt 30 s (ours)": round(float(_m30.jerk_squared_integral[_j]), 3),
            "max |q'| slider timing": round(float(_m.max_velocity[_j]), 3),
            "max |q'''| slider timing": round(float(_m.max_jerk[_j]), 3),
        })
    mo.vstack([
        mo.md(f"""
    ### Maxima: ours beside the paper's printed values

    The paper prints the maximum joint speeds of the 30 s trajectory (Section IV.B).
    {speed_check.note} The slider timing is
    `{np.round(h, 2).tolist()}` (T = {h.sum():.2f} s).
    """),
        mo.ui.table(_rows, selection=None, pagination=False, show_download=False, show_search=False),
    ])
    return


if __name__ == "__main__":
    app.run()
