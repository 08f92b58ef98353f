"""`coaxrotor design CASE.toml`: multi-point optimisation of a coaxial proprotor blade.

The case file is a `coaxrotor run` case plus a [design] table and one [[design.condition]] table
per flight condition, parsed by :func:`coaxrotor.io.design_case.load_design_case` (see its
:data:`~coaxrotor.io.design_case.TEMPLATE`, written by ``coaxrotor design --init PATH``). The command

* builds the starting design (default: the paper's hybrid blade for the case's planform),
* runs the optimiser (:func:`coaxrotor.design.optimize.optimise`) with a progress bar,
* prints the start and optimum at every condition and the gains,
* writes into the output folder: ``designed.toml`` (the optimum as a case file for `coaxrotor run`,
  trimmed at the first condition) and ``designed_<condition>.toml`` for every condition,
  ``blade.csv`` (twist and chord of both rotors), ``comparison.csv``, ``design_geometry.png``
  (pitch, chord and lift coefficient against the start) and ``design_history.png``.

An infeasible request (thrust beyond stall, no torque balance, bounds that exclude every design)
writes the best (or least infeasible) design found and ends with one line saying why, exit status 1.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from .common import UserError, output_folder


def add_parser(subparsers):
    """Register the ``design`` subcommand.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The subparsers of the ``coaxrotor`` parser.

    Returns
    -------
    argparse.ArgumentParser
        The subcommand's parser.
    """
    p = subparsers.add_parser("design", help="multi-point optimisation of twist and chord of a coaxial proprotor")
    p.add_argument("case", nargs="?", help="design case file (TOML); see --init")
    p.add_argument("--out", help="output folder (default: the case file's name without .toml, plus _design)")
    p.add_argument("--init", metavar="PATH", help="write an annotated example design case (the MTR) and stop")
    p.add_argument("--force", action="store_true", help="with --init: overwrite an existing file")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_design)
    return p


def _figures(case, res, start_design, outputs):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    import numpy as np

    from ..io.writers import figure_png
    from ..plotting.design import design_comparison
    from ..trim import trim_coaxial

    c0 = case.conditions[0]
    st = case.settings
    R = res.coaxial.radius
    rows = []
    designs = []
    for label, co, style in (("start", start_design, dict(ls="--")), ("optimum", res.coaxial, dict())):
        tr = trim_coaxial(co.with_wake_contraction(c0.wake_contraction), c0.operating, c0.CT, "torque-balance", st)
        r = tr.upper.r
        designs.append({"label": label, "style": style, "pitch_upper": tr.upper.pitch, "pitch_lower": tr.lower.pitch,
                        "chord_upper": co.upper.blade.chord_at(r) / R, "chord_lower": co.lower.blade.chord_at(r) / R,
                        "cl_upper": tr.upper.cl, "cl_lower": tr.lower.cl})
        for j in range(r.size):
            rows.append([label, float(r[j]), math.degrees(tr.upper.pitch[j]), math.degrees(tr.lower.pitch[j]),
                         float(co.upper.blade.chord_at(r[j:j + 1])[0]), float(co.lower.blade.chord_at(r[j:j + 1])[0]),
                         float(tr.upper.cl[j]), float(tr.lower.cl[j])])
    sec = case.template.upper.blade.section
    lim = []
    if getattr(sec, "cl_max", None) is not None and sec.cl_max < 5:
        lim = [(sec.cl_max, f"Cl_max = {sec.cl_max:g}"), (sec.cl_max - case.cl_margin, "limit used")]
    fig = design_comparison(r, designs, lim, f"{case.name}: start vs optimum (pitch and cl at {c0.name})", c0.name)
    outputs.add_bytes("design_geometry.png", figure_png(fig))
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    if res.history:
        h = np.array(res.history)
        ax.plot(np.arange(1, len(h) + 1), h[:, 0], color="tab:blue", label="objective")
        ax2 = ax.twinx()
        ax2.semilogy(np.arange(1, len(h) + 1), np.maximum(h[:, 1], 1e-16), color="tab:red", label="violation")
        ax2.set_ylabel("largest scaled constraint violation", color="tab:red")
    ax.axhline(res.start_objective, color="grey", ls=":", lw=0.8)
    ax.set_xlabel("SLSQP iteration")
    ax.set_ylabel("objective (weighted metric)", color="tab:blue")
    ax.set_title(f"{case.name}: optimiser history", fontsize=10)
    ax.grid(True, alpha=0.3)
    outputs.add_bytes("design_history.png", figure_png(fig))
    plt.close(fig)
    return rows


def cmd_design(args) -> int:
    """`coaxrotor design`: optimise a design case and write the designed case files, tables and figures
    (module docstring); with ``--init``, write the annotated MTR example design case instead.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options: ``case``, ``out``, ``init``, ``force`` and ``no_progress``.

    Returns
    -------
    int
        Exit status: 0, or 1 when no feasible design was found (the least infeasible one is written).
        Errors the user can fix raise (UserError, CaseError, ...) and :func:`coaxrotor.cli.main.main` turns them into exit status 2.
    """
    from ..io.design_case import TEMPLATE, designed_case_text, load_design_case
    from ..io.writers import atomic_write_text, provenance_lines

    if args.init:
        p = Path(args.init)
        if p.exists() and not args.force:
            raise UserError(f"{p}: exists already (use --force to overwrite)")
        atomic_write_text(p, TEMPLATE)
        print(f"wrote {p}: the MTR two-point design case; run it with `coaxrotor design {p}`")
        return 0
    if not args.case:
        raise UserError("give a design case file (or --init PATH to write an example)")
    from ..design.optimize import optimise, starting_design
    from ..io.writers import OutputSet, csv_text

    case = load_design_case(args.case)
    out = output_folder(args.out, Path(case.path), "_design")
    print(f"{case.name}: starting design '{case.start}'", flush=True)
    start = starting_design(case.template, case.conditions, case.settings, case.start, case.hybrid_weight)
    bar = None
    if not args.no_progress:
        try:
            from tqdm import tqdm

            bar = tqdm(total=case.max_iterations, desc="SLSQP", file=sys.stderr, leave=False)
        except ImportError:  # pragma: no cover
            bar = None

    def progress(i, obj, viol):
        if bar is not None:
            bar.update(1)
            bar.set_postfix(objective=f"{obj:.5f}", violation=f"{viol:.1e}")

    try:
        res = optimise(case.template, case.conditions, start, case.settings, case.parameterisation,
                       solidity=case.solidity, cl_max=case.cl_max, cl_margin=case.cl_margin,
                       max_iterations=case.max_iterations, require_improvement=case.require_improvement,
                       progress=progress)
    finally:
        if bar is not None:
            bar.close()
    # table
    print(f"{'condition':>10s} {'metric':>9s} {'start':>9s} {'optimum':>9s} {'gain':>9s}  {'FM30':>7s} {'eta':>7s} "
          f"{'eta_c':>7s} {'stall margin [deg] start/opt':>28s}")
    crow = []
    for c, ps, po in zip(case.conditions, res.start_performance, res.performance):
        fm = f"{po.FM:7.4f}" if po.FM == po.FM else f"{'-':>7s}"
        print(f"{c.name:>10s} {c.metric:>9s} {ps.value:9.4f} {po.value:9.4f} {po.value - ps.value:+9.4f}  "
              f"{fm} {po.eta:7.4f} {po.eta_composite:7.4f} "
              f"{math.degrees(ps.min_stall_margin):13.2f} / {math.degrees(po.min_stall_margin):6.2f}")
        for label, p in (("start", ps), ("optimum", po)):
            crow.append([c.name, label, c.metric, p.value, p.CT, p.CT_upper, p.CT_lower, p.CP, p.torque_imbalance,
                         p.FM, p.eta, p.eta_composite, math.degrees(p.collective_upper),
                         math.degrees(p.collective_lower), math.degrees(p.min_stall_margin), p.converged, p.message])
    print(f"objective {res.start_objective:.5f} -> {res.objective:.5f} ({res.n_iterations} iterations, "
          f"{res.n_evaluations} evaluations, {res.wall_time:.1f} s); solidity upper {res.coaxial.upper.solidity:.4f}, "
          f"lower {res.coaxial.lower.solidity:.4f}")
    case_text = Path(case.path).read_text(encoding="utf-8")
    prov = provenance_lines(case_text, extra={"result": res.message})
    with OutputSet(out, "design", {"case": str(case.path), "result": res.message}) as outputs:
        outputs.add_text("comparison.csv", csv_text(
            ["condition", "design", "metric", "value", "CT", "CT_upper", "CT_lower", "CP", "torque_imbalance_rel",
             "FM30", "eta", "eta_composite", "collective_upper_deg", "collective_lower_deg", "min_stall_margin_deg",
             "converged", "message"], crow, prov))
        geo_rows = _figures(case, res, start, outputs)
        outputs.add_text("blade.csv", csv_text(
            ["design", "r", f"pitch_upper_deg_at_{case.conditions[0].name}",
             f"pitch_lower_deg_at_{case.conditions[0].name}", "chord_upper_m", "chord_lower_m", "cl_upper",
             "cl_lower"], geo_rows, prov))
        for i, c in enumerate(case.conditions):
            text = designed_case_text(case, res, i)
            outputs.add_text(f"designed_{c.name}.toml", text)
            if i == 0:
                outputs.add_text("designed.toml", text)
        outputs.commit()
    print(f"wrote {out}/designed.toml (run it with `coaxrotor run`), designed_<condition>.toml, blade.csv, "
          "comparison.csv, design_geometry.png, design_history.png")
    if not res.feasible:
        print(f"coaxrotor design: {res.message}; the least infeasible design was written to {out}", file=sys.stderr)
        return 1
    if not res.converged:
        print(f"coaxrotor design: {res.message}", file=sys.stderr)
    return 0
