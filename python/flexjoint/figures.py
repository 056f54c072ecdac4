"""PNG figures of the reproduction (matplotlib, Agg backend): paper 1's Figs. 5 and 6, costs, sweep."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .formatting import pick
from .paper import CONTROLLERS, LABEL, PAPER_TABLE


def _decorate(ax, ylabel=None, xlabel=None, title=None, legend=False) -> None:
    """The labels, title, small legend and light grid every axis of these figures gets."""
    if ylabel:
        ax.set_ylabel(ylabel)
    if xlabel:
        ax.set_xlabel(xlabel)
    if title:
        ax.set_title(title)
    if legend:
        ax.legend(fontsize=8)
    ax.grid(alpha=0.3)


def save_png(fig, out: Path, name: str, written: list[str], rect=(0.0, 0.0, 1.0, 1.0)) -> None:
    """Lays the figure out within ``rect`` (figure fractions: left, bottom, right, top), writes it as
    out/name (110 dpi, as every PNG of the reports), closes it and appends its name to ``written``."""
    import matplotlib.pyplot as plt

    fig.tight_layout(rect=rect)
    fig.savefig(out / name, dpi=110)
    plt.close(fig)
    written.append(name)


def write_figures(out: Path, results: list[dict], best_stable) -> list[str]:
    """Writes the figures; `best_stable(rows, experiment, controller)` picks the tuned set to show."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    main = [r for r in results if r["row"]["group"] == "main"]
    by_id = {r["row"]["id"]: r for r in main}
    rows = [r["row"] for r in main]
    written = []

    def sets(kind):
        chosen = []
        for ctl in CONTROLLERS:
            p = pick(rows, kind, ctl, "paper")
            if p:
                chosen.append((f"{LABEL[ctl]}, {PAPER_TABLE[kind]}", by_id[p["id"]]))
            b = best_stable(rows, kind, ctl)
            if b:
                chosen.append((f"{LABEL[ctl]}, tuned ({b['gain_set']})", by_id[b["id"]]))
        return [(label, r) for label, r in chosen if r["columns"]]

    styles = {"NDC": "-", "P-PI": "--"}

    def style(label):
        return styles[label.split(",")[0]]

    def link_angles(ax, chosen, until=np.inf):
        """The reference (of the first run) and every run's link angle, up to t = until."""
        c0 = chosen[0][1]["columns"]
        sel = c0["t"] <= until
        ax.plot(c0["t"][sel], c0["theta_ref"][sel], "k:", lw=1, label="reference")
        for label, r in chosen:
            c = r["columns"]
            sel = c["t"] <= until
            ax.plot(c["t"][sel], c["theta_l"][sel], style(label), lw=1.2, label=label)

    # Fig. 5: step response and Γ(e)
    step = sets("step")
    if step:
        fig, (ax1, ax3, ax2) = plt.subplots(3, 1, figsize=(8, 10))
        link_angles(ax1, step)
        link_angles(ax3, step, until=min(0.3, step[0][1]["columns"]["t"][-1]))
        for label, r in step:
            c = r["columns"]
            if "gamma" in c:
                ax2.plot(c["t"], c["gamma"], lw=1.2, label=label)
        _decorate(ax1, ylabel="link angle θ_l [rad]", title="Step response (cf. paper 1, Fig. 5a)", legend=True)
        _decorate(ax3, ylabel="link angle θ_l [rad]", xlabel="time [s]", title="The first 0.3 s")
        _decorate(
            ax2,
            ylabel="Γ(e) = 1 + tanh(−βe²)",
            xlabel="time [s]",
            title="Nonlinear damping function over time (cf. Fig. 5b)",
            legend=True,
        )
        save_png(fig, out, "fig5_step.png", written)
    # Fig. 6: sine response and error
    sine = sets("sine")
    if sine:
        fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
        link_angles(ax1, sine)
        for label, r in sine:
            c = r["columns"]
            ax2.plot(c["t"], c["e"], style(label), lw=1.2, label=label)
        _decorate(ax1, ylabel="link angle θ_l [rad]", title="Sinusoidal response (cf. paper 1, Fig. 6a)", legend=True)
        _decorate(
            ax2,
            ylabel="error e = θ_ref − θ_l [rad]",
            xlabel="time [s]",
            title="Tracking error (cf. Fig. 6b)",
            legend=True,
        )
        save_png(fig, out, "fig6_sine.png", written)
    # cost versus evaluation
    tuned = [r for r in main if r["tuning"]]
    if tuned:
        fig, axes = plt.subplots(2, 2, figsize=(10, 7))
        for i, kind in enumerate(("step", "sine")):
            for j, ctl in enumerate(CONTROLLERS):
                ax = axes[i][j]
                mine = [r for r in tuned if r["row"]["experiment"] == kind and r["row"]["controller"] == ctl]
                tops = []
                for r in mine:
                    best = np.array(r["tuning"]["best_history"], dtype=float)
                    ax.plot(np.arange(1, len(best) + 1), best, lw=1.2, label=r["row"]["gain_set"])
                    feasible = best[best < 1e3 * max(best.min(), 1e-12)]
                    tops.append(feasible[0] if feasible.size else best[-1])
                lows = [np.min(r["tuning"]["best_history"]) for r in mine]
                if lows:
                    ax.set_ylim(0.9 * min(lows), 1.2 * max(tops))
                ax.set_yscale("log")
                ax.set_title(f"{LABEL[ctl]}, {kind}")
                ax.set_xlabel("evaluation")
                ax.set_ylabel("best SSE so far")
                ax.grid(alpha=0.3, which="both")
                ax.legend(fontsize=7)
        save_png(fig, out, "cost_vs_evaluation.png", written)
    # damping sweep of the paper's gains
    sweep = [r["row"] for r in results if r["row"]["group"] == "sweep-C"]
    if sweep:
        fig, axes = plt.subplots(1, 2, figsize=(10, 4))
        for ax, kind, key, ylabel in (
            (axes[0], "step", "overshoot_pct", "overshoot [%]"),
            (axes[1], "sine", "sse", "SSE"),
        ):
            for ctl in CONTROLLERS:
                pts = sorted(
                    (r["settings"]["C"], r[key], r["stable"])
                    for r in sweep
                    if r["experiment"] == kind and r["controller"] == ctl and r[key] is not None
                )
                if not pts:
                    continue
                cs = np.array([p[0] for p in pts])
                vs = np.array([p[1] for p in pts])
                line = ax.plot(cs, vs, "-", label=f"{LABEL[ctl]} ({PAPER_TABLE[kind]})")[0]
                for c, v, st in pts:
                    ax.plot(c, v, "o", color=line.get_color(), mfc=line.get_color() if st else "white")
            ax.set_xscale("symlog", linthresh=1e-3)
            _decorate(
                ax,
                ylabel=ylabel,
                xlabel="shaft damping C [N·m·s/rad]",
                title=f"{kind}: paper's gains vs damping (filled = stable)",
                legend=True,
            )
        save_png(fig, out, "sweep_damping.png", written)
    return written
