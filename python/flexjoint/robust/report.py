"""results/robust/: report.md, box plots, stability maps, and every evaluation as CSV and JSON.

The data files (evaluations.csv, evaluations.json, summary.json, tuning.json) hold only what the
study computed from its inputs, so two runs with the same inputs write them byte for byte alike,
whatever executor ran them; where and how fast it ran is in run.json.
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import numpy as np

from ..figures import save_png
from ..formatting import fmt, json_clean, markdown_table
from . import linear
from .evaluation import RECORD_KEYS


def _cell(x) -> str:
    if x is None:
        return ""
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, float):
        return repr(x)  # shortest text that reads back as the same double
    return str(x)


def evaluations_csv(records: list[dict], plants: list) -> str:
    names = [n for n, _ in plants[0].values] if plants else []
    by_index = {p.index: p for p in plants}
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(list(RECORD_KEYS[:5]) + names + ["J_l"] + list(RECORD_KEYS[5:]))
    for r in records:
        p = by_index[r["plant"]]
        w.writerow(
            [_cell(r[k]) for k in RECORD_KEYS[:5]]
            + [_cell(v) for _, v in p.values]
            + [_cell(p.value("J_l"))]
            + [_cell(r[k]) for k in RECORD_KEYS[5:]]
        )
    return buf.getvalue()


def _dump(obj) -> str:
    return json.dumps(json_clean(obj), indent=1, allow_nan=False)


def _sse_text(x) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "∞ (diverged)" if x is not None else "—"
    return fmt(x, 4)


def _label(case_or_summary) -> str:
    return f"{case_or_summary['gain_set']} · {linear.LABEL[case_or_summary['controller']]}"


def write_figures(out: Path, uset, cases, records: list[dict], summaries: list[dict], plants: list) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import SymLogNorm

    written = []
    # Box plots of the SSE over the set (log scale; diverged runs counted under the box).
    fig, ax = plt.subplots(figsize=(max(6.0, 1.1 * len(cases) + 2), 4.8))
    data, labels = [], []
    for s in summaries:
        v = np.array([r["sse"] for r in records if r["case"] == s["case"] and r["plant_kind"] != "nominal"], float)
        data.append(v[np.isfinite(v)])
        bad = int(np.sum(~np.isfinite(v)))
        labels.append(_label(s).replace(" · ", "\n") + (f"\n({bad} diverged)" if bad else ""))
    ax.boxplot([d if d.size else [np.nan] for d in data], whis=(0, 100))
    ax.set_xticks(range(1, len(labels) + 1), labels, fontsize=7)
    ax.set_yscale("log")
    ax.set_ylabel("SSE over the set (eq. 8), whiskers: min–max")
    for i, s in enumerate(summaries, 1):
        if s["nominal_sse"] is not None and math.isfinite(s["nominal_sse"]):
            ax.plot(i, s["nominal_sse"], "r*", ms=8, label="nominal plant" if i == 1 else None)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    ax.set_title(f"SSE over {summaries[0]['plants'] if summaries else 0} plants of the uncertainty set")
    save_png(fig, out, "sse_boxplot.png", written)

    # Stability maps over two parameters (m_link and K by default): the linear verdict's ρ on a grid
    # (the other parameters at their nominal values), and the evaluated plants on top.
    names = uset.names
    axes_names = ("m_link", "K") if {"m_link", "K"} <= set(names) else tuple(names[:2])
    if len(axes_names) == 2 and cases:
        px, py = (uset.parameter(n) for n in axes_names)
        gx, gy = np.linspace(px.low, px.high, 31), np.linspace(py.low, py.high, 31)
        exp = uset.experiment
        nominal = {p.name: p.nominal for p in uset.parameters}
        cols = min(3, len(cases))
        rows = int(math.ceil(len(cases) / cols))
        fig, axs = plt.subplots(rows, cols, figsize=(4.3 * cols, 3.6 * rows), squeeze=False)
        by_plant = {}
        for r in records:
            by_plant.setdefault(r["case"], []).append(r)
        plants = {q.index: q for q in plants}
        for k, case in enumerate(cases):
            ax = axs[k // cols][k % cols]
            rate = np.empty((gy.size, gx.size))
            for i, y in enumerate(gy):
                for j, x in enumerate(gx):
                    plant = uset.plant_parameters({**nominal, axes_names[0]: x, axes_names[1]: y})
                    v = linear.verdict(
                        case.controller, case.gains_dict, plant, exp.theta_eq, exp.h, exp.velocity_feedback
                    )
                    rate[i, j] = math.log(v["rho"]) / exp.h if math.isfinite(v["rho"]) and v["rho"] > 0 else 50.0
            lim = max(1e-2, float(np.nanmax(np.abs(np.clip(rate, -50, 50)))))
            norm = SymLogNorm(linthresh=min(0.05, lim / 2), vmin=-lim, vmax=lim)
            im = ax.pcolormesh(gx, gy, np.clip(rate, -lim, lim), cmap="coolwarm", norm=norm, shading="nearest")
            ax.contour(gx, gy, rate, levels=[0.0], colors="k", linewidths=1.0)
            pts = [
                (plants[r["plant"]].value(axes_names[0]), plants[r["plant"]].value(axes_names[1]), r["stable"])
                for r in by_plant.get(case.index, [])
            ]
            st = np.array([(x, y) for x, y, s in pts if s])
            un = np.array([(x, y) for x, y, s in pts if not s])
            if st.size:
                ax.plot(st[:, 0], st[:, 1], "o", ms=2.5, mfc="none", mec="k", mew=0.6, label="stable")
            if un.size:
                ax.plot(un[:, 0], un[:, 1], "x", ms=3.5, color="k", mew=0.8, label="not stable")
            ax.set_title(_label({"gain_set": case.gain_set, "controller": case.controller}), fontsize=9)
            ax.set_xlabel(axes_names[0])
            ax.set_ylabel(axes_names[1])
            fig.colorbar(im, ax=ax, label="ln ρ / h [1/s] (< 0 stable)")
            if k == 0:
                ax.legend(fontsize=7, loc="upper right")
        for k in range(len(cases), rows * cols):
            axs[k // cols][k % cols].axis("off")
        fig.suptitle(
            f"Stability over ({axes_names[0]}, {axes_names[1]}): sampled loop at h = {exp.h:g} s "
            f"(map: other parameters nominal; markers: the evaluated plants)",
            fontsize=9,
        )
        save_png(fig, out, "stability_map.png", written)
    return written


def _summary_table(summaries: list[dict]) -> str:
    head = [
        "gain set",
        "controller",
        "nominal SSE",
        "worst SSE",
        "95th pct SSE",
        "mean SSE",
        "CVaR 95 %",
        "fraction stable",
        "worst overshoot %",
        "not settled (2 %)",
        "max peak torque [N·m]",
        "max ρ",
        "certified over the box",
    ]
    body = []
    for s in summaries:
        body.append(
            [
                s["gain_set"],
                linear.LABEL[s["controller"]],
                _sse_text(s["nominal_sse"]),
                _sse_text(s["worst_sse"]),
                _sse_text(s["p95_sse"]),
                _sse_text(s["mean_sse"]),
                _sse_text(s["cvar95_sse"]),
                f"{100 * s['fraction_stable']:.1f} % ({s['plants'] - s['unstable']}/{s['plants']})",
                fmt(s["worst_overshoot_pct"], 3),
                f"{s['not_settled']}/{s['plants']}",
                fmt(s["max_peak_torque"], 4),
                fmt(s["max_rho"], 8),
                _CERTIFIED_TEXT.get(s.get("certificate"), "not run"),
            ]
        )
    return markdown_table(head, body, escape=False)


_CERTIFIED_TEXT = {"certified": "**yes**", "counterexample": "no (counterexample)", "undecided": "undecided"}


def certificate_figure(out: Path, certificates: list[dict], written: list[str]) -> None:
    """The box partition per gain set, projected on the plane of the box's first two parameters
    (m_link and K by default): a point is red where a cell over it holds a plant with ρ ≥ 1, grey
    where one is open, green where every cell over it is certified."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection
    from matplotlib.patches import Patch, Rectangle

    if not certificates:
        return
    names = list(certificates[0]["box"])
    axes_names = ("m_link", "K") if {"m_link", "K"} <= set(names) else tuple(names[:2])
    if len(axes_names) < 2:
        return
    ix, iy = names.index(axes_names[0]), names.index(axes_names[1])
    colour = {"certified": "#4caf50", "open": "#b0b0b0", "counterexample": "#e53935"}
    cols = min(3, len(certificates))
    rows = int(math.ceil(len(certificates) / cols))
    fig, axs = plt.subplots(rows, cols, figsize=(4.0 * cols, 3.4 * rows), squeeze=False)
    for k, c in enumerate(certificates):
        ax = axs[k // cols][k % cols]
        (x0, x1), (y0, y1) = c["box"][axes_names[0]], c["box"][axes_names[1]]
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, facecolor="white", edgecolor="k", lw=0.8))
        for status in ("certified", "open", "counterexample"):  # later ones on top
            # one collection per status: thousands of cells drawn as one artist, not one each
            cells = [
                ((lo[ix], lo[iy]), (hi[ix], lo[iy]), (hi[ix], hi[iy]), (lo[ix], hi[iy]))
                for lo, hi, st in c["partition"]
                if st == status
            ]
            if cells:
                ax.add_collection(PolyCollection(cells, facecolors=colour[status], edgecolors="k", linewidths=0.15))
        if c["counterexample"]:
            ax.plot(c["counterexample"][axes_names[0]], c["counterexample"][axes_names[1]], "k*", ms=9)
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_xlabel(axes_names[0])
        ax.set_ylabel(axes_names[1])
        ax.set_title(f"{_label(c)}\n{_verdict_text(c)} ({c['cells_evaluated']} cells)", fontsize=8)
    for k in range(len(certificates), rows * cols):
        axs[k // cols][k % cols].axis("off")
    fig.legend(
        handles=[Patch(color=v, label=n) for n, v in colour.items()]
        + [plt.Line2D([], [], color="k", marker="*", ls="", label="counterexample plant")],
        loc="lower center",
        ncol=4,
        fontsize=8,
    )
    fig.suptitle(f"Box partition of the certifier, projected on ({axes_names[0]}, {axes_names[1]})", fontsize=9)
    save_png(fig, out, "certificate_partition.png", written, rect=(0, 0.05, 1, 0.96))


def _verdict_text(c: dict) -> str:
    if c["verdict"] == "counterexample":
        return f"counterexample, ρ = {c['counterexample_rho']:.5g}"
    if c["verdict"] == "undecided":
        return f"undecided, {100 * c['undecided_volume_fraction']:.2g} % open"
    return c["verdict"]


def _tuning_table(tunings, summaries: list[dict]) -> str:
    by = {(s["gain_set"], s["controller"]): s for s in summaries}
    head = [
        "robust set",
        "controller",
        "start",
        "worst SSE, tuning set: start → robust",
        "nominal SSE: start → robust",
        "worst SSE, evaluation set: start → robust",
        "mean SSE, evaluation set: start → robust",
        "fraction stable: start → robust",
        "evaluations (simulated)",
    ]
    body = []
    for t in tunings:
        a, b = by.get((t.start_name, t.controller)), by.get((t.name, t.controller))
        start_worst = (
            _sse_text(t.start_worst_sse)
            if t.start_worst_sse is not None
            else "penalised (outside the margin σ at some plant, or a run failed)"
        )

        def pair(key, f=_sse_text, a=a, b=b):  # this row's a and b
            return f"{f(a[key]) if a else '—'} → {f(b[key]) if b else '—'}"

        body.append(
            [
                t.name,
                linear.LABEL[t.controller],
                t.start_name,
                f"{start_worst} → {_sse_text(t.worst_sse) if t.feasible else 'no feasible gain set found'}",
                pair("nominal_sse"),
                pair("worst_sse"),
                pair("mean_sse"),
                pair("fraction_stable", lambda x: f"{100 * x:.1f} %"),
                f"{t.nfev} ({t.simulated})",
            ]
        )
    return markdown_table(head, body, escape=False)


def _gains_table(cases) -> str:
    modes = []
    for c in cases:
        if c.controller not in modes:
            modes.append(c.controller)
    parts = []
    for m in modes:
        mine = [c for c in cases if c.controller == m]
        names = linear.ALL_GAINS[m]
        body = [[c.gain_set, *(fmt(c.gains_dict[n], 5) for n in names)] for c in mine]
        parts.append(f"**{linear.LABEL[m]}**\n\n" + markdown_table(["gain set", *names], body, escape=False))
    return "\n\n".join(parts)


def _certificate_section(certificates: list[dict], timing: dict) -> list[str]:
    if not certificates:
        return []
    head = [
        "gain set",
        "controller",
        "verdict",
        "counterexample plant (ρ)",
        "open share of the box",
        "cells",
        "wall [s]",
    ]
    body = []
    for c in certificates:
        cex = (
            ", ".join(f"{k} = {fmt(c['counterexample'][k], 5)}" for k in c["box"])
            + f" (ρ = {fmt(c['counterexample_rho'], 7)})"
            if c["counterexample"]
            else "—"
        )
        body.append(
            [
                c["gain_set"],
                linear.LABEL[c["controller"]],
                c["verdict"],
                cex,
                f"{100 * c['undecided_volume_fraction']:.3g} %" if c["verdict"] == "undecided" else "—",
                str(c["cells_evaluated"]),
                f"{c['wall_s']:.1f}",
            ]
        )
    lines = [
        "## Certified over the box",
        "",
        "The linear verdict above holds at the evaluated plants only. The certifier decides it for every plant of the "
        "box at once (docs/certificate.md): branch and bound over sub-boxes, with a rigorous bound of how far the "
        "sampled loop matrix moves inside each one (interval arithmetic) and a bound of its spectral radius. "
        "`certified`: ρ < 1 at every plant of the box; `counterexample`: a plant of the box with ρ ≥ 1; "
        "`undecided`: neither within the budget of cells, with the share of the box left open.",
        "",
        markdown_table(head, body, escape=False),
        "",
        f"Certifier: {timing.get('certify_s', 0.0):.1f} s for {len(certificates)} gain sets.",
        "",
    ]
    for c in certificates:
        if c.get("limitation"):
            lines += [f"> {_label(c)}: {c['limitation']}", ""]
    return lines


def certificate_markdown(certificates: list[dict], timing: dict, figures: list[str]) -> str:
    """certificate.md of ``robust certify``: the section of the study's report, on its own."""
    lines = ["# Robust stability certified over the uncertainty box", "", *_certificate_section(certificates, timing)]
    if "certificate_partition.png" in figures:
        lines += ["![certificate partitions](certificate_partition.png)", ""]
    return "\n".join(lines)


def _markdown(p: dict, cases, summaries, tunings, info, timing, o, figures: list[str], certificates=()) -> str:
    uset = p["set"]
    exp = uset.experiment
    plants = p["plants"]
    counts = {k: sum(pl.kind == k for pl in plants) for k in ("nominal", "corner", "sample")}
    par_lines = ["| parameter | range | nominal | distribution |", "|---|---|---|---|"]
    for q in uset.parameters:
        dist = q.distribution + (f", σ = {fmt(q.std, 4)}" if q.std else "")
        par_lines.append(f"| `{q.name}` | [{fmt(q.low, 5)}, {fmt(q.high, 5)}] | {fmt(q.nominal, 5)} | {dist} |")
    fixed = ", ".join(f"`{k}` = {fmt(v, 5)}" for k, v in uset.fixed) or "none"
    inertia = (
        f"the link inertia follows the payload as a point mass at the centre of mass, "
        f"**J_l = J_l0 + m_link·(d_link/2)²**, J_l0 = {fmt(uset.J_l0, 5)} kg·m² (Table 1)"
        if uset.payload_inertia == "point-mass"
        else "the link inertia does not follow the payload"
    )
    exp_text = (
        f"a step of {fmt(exp.amplitude, 3)} rad"
        if exp.kind == "step"
        else f"a sine of {fmt(exp.amplitude, 3)} rad at {fmt(exp.frequency, 3)} Hz"
    )
    lines = [
        "# Robust gains over plant uncertainty",
        "",
        f"Uncertainty set `{Path(uset.source).name}`: {exp_text}, horizon {fmt(exp.horizon, 4)} s, communication "
        f"step h = {exp.h:g} s, gravity on; {inertia}. Fixed: {fixed}.",
        "",
        *par_lines,
        "",
        f"Plants: the nominal one, {counts['corner']} corners of the box and a "
        f"{'Latin-hypercube' if uset.sampling.method == 'lhs' else 'uniform random'} sample of "
        f"{counts['sample']} (seed {uset.sampling.seed}), {len(plants)} in all"
        + (" — the **full** study." if o.full else " — the reduced study (`--full` for the full one)."),
        "Every plant is one closed-loop co-simulation through the FMUs per gain set. `stable` = the loop linearised "
        "about its equilibrium is stable, continuous (max Re λ < 0) and sampled at h (spectral radius ρ < 1, as in "
        "the reproduction), and the run completed with finite values. The statistics are over the corners and the "
        "sample; the nominal SSE is at the nominal plant.",
        "",
        f"Executed on {info['executor']} ({info['workers']} worker{'s' if info['workers'] != 1 else ''}"
        + (f", {info['address']}" if info.get("address") else "")
        + f", engine {', '.join(timing.get('engines', []))}): "
        f"{timing['evaluations']} evaluations in {timing['tasks']} tasks, {timing['evaluate_s']:.1f} s "
        f"({timing['evaluations_per_s']:.0f} evaluations/s)"
        + (f"; robust tuning {timing['tune_s']:.1f} s" if "tune_s" in timing else "")
        + f"; total {timing['total_s']:.1f} s.",
        "",
    ]
    for note in p["notes"]:
        lines += [f"> Note: {note}", ""]
    lines += ["## Gain sets over the set", "", _summary_table(summaries), ""]
    if tunings:
        budget = tunings[0]
        lines += [
            "## Robust tuning",
            "",
            f"Nelder-Mead on the **worst-case SSE** over a tuning set of {budget.tuning_plants} plants (the "
            f"{counts['corner']} corners and a fixed sample with seed {uset.sampling.seed + 1}, out of the evaluation "
            f"sample), with **stability required at every plant** of it: a gain set whose linearised loop does not "
            f"decay at least as exp(−σt), σ = {budget.min_decay:g} 1/s, continuous and sampled at h, at any of them "
            "is charged a penalty above any feasible cost and not simulated. Worst case rather than CVaR: the set is "
            "a specification, and a gain set is signed off on its worst plant there (a CVaR would let the worst "
            "payloads perform arbitrarily badly); the maximum sits on or near a corner, which the tuning set holds. "
            "The mean over the set is shown beside it: what the worst case costs in typical performance.",
            "",
            _tuning_table(tunings, summaries),
            "",
        ]
        for t in tunings:
            if not t.feasible:
                lines += [
                    f"> {t.name} ({linear.LABEL[t.controller]}): no gain set stable at every tuning plant was "
                    f"found within {t.nfev} evaluations; the best penalised one is reported.",
                    "",
                ]
    lines += _certificate_section(list(certificates), timing)
    lines += ["## Gains", "", _gains_table(cases), ""]
    if figures:
        lines += ["## Figures", ""]
        if "sse_boxplot.png" in figures:
            lines += [
                "SSE over the set, per gain set (log scale; the red star is the nominal plant):",
                "",
                "![SSE box plots](sse_boxplot.png)",
                "",
            ]
        if "stability_map.png" in figures:
            lines += [
                "Stability map per gain set: ln ρ / h of the sampled loop over the plane of the first two "
                "uncertain parameters (the others nominal; black line: the stability boundary), with the evaluated "
                "plants (circles stable, crosses not):",
                "",
                "![stability maps](stability_map.png)",
                "",
            ]
        if "certificate_partition.png" in figures:
            lines += [
                "The certifier's partition of the box per gain set, projected on the same plane (green certified, "
                "grey open, red a cell whose centre has ρ ≥ 1; the star: the counterexample given):",
                "",
                "![certificate partitions](certificate_partition.png)",
                "",
            ]
    lines += [
        "## Files",
        "",
        "- `evaluations.csv`, `evaluations.json`: every evaluation (gain set × plant): the plant's parameters, SSE, "
        "overshoot, 2 % settling time (empty: not settled), peak torque, steady-state error, max Re λ, ρ, the "
        "equilibrium error e*, the verdict, the FMI error of a failed run;",
        "- `summary.json`: the table above; `tuning.json`: the robust tunings with their cost histories;",
        "- `certificate.json`: the certifier's record per gain set (verdict, box, counterexample, open share, method, "
        "cells and their partition, wall time);",
        "- `run.json`: executor, workers, engines and times (with the wall times in `certificate.json`, all that "
        "depends on where the study ran).",
        "",
    ]
    return "\n".join(lines)


def write_certificates(out: Path, certificates: list[dict], figures: bool) -> list[str]:
    """certificate.json and, with ``figures``, the partition figure; the figures written."""
    (out / "certificate.json").write_text(_dump(certificates))
    written: list[str] = []
    if figures:
        certificate_figure(out, certificates, written)
    return written


def write(out: Path, p: dict, cases, records, summaries, tunings, info, timing, o, certificates=()) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    uset = p["set"]
    plants = p["plants"]
    (out / "evaluations.csv").write_text(evaluations_csv(records, plants))
    (out / "evaluations.json").write_text(
        _dump(
            {
                "set": uset.describe(),
                "plants": [{"index": q.index, "kind": q.kind, **q.fmu_parameters} for q in plants],
                "cases": [
                    {"case": c.index, "gain_set": c.gain_set, "controller": c.controller, "gains": c.gains_dict}
                    for c in cases
                ],
                "records": records,
            }
        )
    )
    (out / "summary.json").write_text(_dump(summaries))
    if tunings:
        (out / "tuning.json").write_text(
            _dump([{k: v for k, v in t.to_dict(history=True).items() if k != "elapsed_s"} for t in tunings])
        )
    run_info = {
        "executor": info,
        "timing": timing,
        "tuning_elapsed_s": {f"{t.name}/{linear.SHORT[t.controller]}": t.elapsed_s for t in tunings},
        "options": {k: v for k, v in o.__dict__.items() if k != "on_batch"},
    }
    (out / "run.json").write_text(_dump(run_info))
    figures = write_figures(out, uset, cases, records, summaries, plants) if o.figures else []
    if certificates:
        figures += write_certificates(out, list(certificates), o.figures)
    (out / "report.md").write_text(_markdown(p, cases, summaries, tunings, info, timing, o, figures, certificates))
    return {"report": str(out / "report.md"), "dir": str(out), "figures": figures}


__all__ = [
    "certificate_figure",
    "certificate_markdown",
    "evaluations_csv",
    "write",
    "write_certificates",
    "write_figures",
]
