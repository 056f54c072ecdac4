"""Writes results/: summary.json, sweeps, tuning histories, trajectories (CSV), figures, report.md."""

from __future__ import annotations

import itertools
import json
import math
import time
from pathlib import Path

import numpy as np

from .figures import write_figures
from .formatting import fmt, json_clean, markdown_table, pick
from .paper import ALL_GAIN_NAMES, CONTROLLERS, GAIN_SETS, LABEL, NDC, PAPER_TABLE, PLANT, PPI

SUMMARY_KEYS = (
    "controller",
    "experiment",
    "gains",
    "h",
    "sse",
    "overshoot_pct",
    "settling_time_s",
    "max_real_eig",
    "routh",
    "sampled_spectral_radius",
    "stable",
)
CLAIM_OVERSHOOT_POINTS = 11.4


# ---- small helpers ---------------------------------------------------------------------------


def fmt_margin(rho: float) -> str:
    """1 − ρ of the sampled loop (positive: stable), readable where ρ prints as 1.000000."""
    return fmt(1.0 - rho, 3)


def _routh_marks(routh: dict | None) -> str:
    if not routh:
        return "—"
    return " ".join(f"{k}{'✓' if v else '✗'}" for k, v in routh.items())


# ---- outputs ---------------------------------------------------------------------------------


def write_csvs(out: Path, results: list[dict]) -> int:
    folder = out / "trajectories"
    folder.mkdir(parents=True, exist_ok=True)
    count = 0
    for r in results:
        cols = r["columns"]
        if not cols:
            continue
        names = list(cols)
        data = np.column_stack([cols[n] for n in names])
        np.savetxt(
            folder / f"{r['row']['id']}.csv", data, delimiter=",", header=",".join(names), comments="", fmt="%.10g"
        )
        count += 1
    return count


def best_stable(rows: list[dict], experiment: str, controller: str, exclude=("paper", "nm-paper-stable-kvff")):
    cands = [
        r
        for r in rows
        if r["experiment"] == experiment
        and r["controller"] == controller
        and r["gain_set"] not in exclude
        and r["stable"]
        and r["sse"] is not None
        and math.isfinite(r["sse"])
    ]
    return min(cands, key=lambda r: r["sse"]) if cands else None


def summary_rows(results: list[dict]) -> list[dict]:
    """The rows of summary.json: the required keys first, then the details."""
    rows = []
    for r in results:
        row = r["row"]
        if row["group"] != "main":
            continue
        rows.append(
            {
                **{k: row[k] for k in SUMMARY_KEYS},
                "gain_set": row["gain_set"],
                "id": row["id"],
                **{k: v for k, v in row.items() if k not in SUMMARY_KEYS and k not in ("gain_set", "id")},
            }
        )
    return json_clean(rows)


# ---- report.md -------------------------------------------------------------------------------


def _gains_table(rows: list[dict], kind: str, ctl: str) -> str:
    mine = [r for r in rows if r["experiment"] == kind and r["controller"] == ctl]
    header = ["Parameter"] + [r["gain_set"] for r in mine]
    body = [[n] + [fmt(r["gains"][n], 5) for r in mine] for n in ALL_GAIN_NAMES[ctl]]
    return markdown_table(header, body)


def _performance_table(rows: list[dict], kind: str) -> str:
    header = [
        "controller",
        "gain set",
        "SSE",
        "overshoot %",
        "rise 10–90 % [ms]",
        "settling 2 % [ms]",
        "steady-state error [rad]",
        "peak |τ_m| [N·m]",
        "max Re λ [1/s]",
        "1 − ρ sampled",
        "Routh C1–C4",
        "long run",
        "stable",
    ]
    body = []
    for r in rows:
        if r["experiment"] != kind:
            continue
        lr = r["stability"]["long_run"] or {}
        long_text = (
            "—"
            if not lr
            else f"{'settles' if lr['ok'] else 'does not settle'} (max|e| {fmt(lr.get('final_abs_error'), 2)})"
        )
        body.append(
            [
                LABEL[r["controller"]],
                r["gain_set"],
                fmt(r["sse"], 5),
                fmt(r["overshoot_pct"], 3),
                fmt(r["rise_time_s"], 3, 1e3),
                fmt(r["settling_time_s"], 4, 1e3) if r["settling_time_s"] is not None else "not settled",
                fmt(r["steady_state_error"], 2),
                fmt(r["peak_torque"], 3),
                fmt(r["max_real_eig"], 3),
                fmt_margin(r["sampled_spectral_radius"]),
                _routh_marks(r["routh"]),
                long_text,
                "**yes**" if r["stable"] else "**no**",
            ]
        )
    return markdown_table(header, body)


def _routh_table(rows: list[dict]) -> str:
    header = [
        "experiment",
        "gain set",
        "C1 = K_i",
        "C2 = D",
        "C3",
        "C4",
        "Routh verdict",
        "eigenvalue verdict",
        "slowest mode τ [s]",
    ]
    body = []
    for r in rows:
        if r["controller"] != NDC:
            continue
        v = r["stability"]["routh_values"]
        st = r["stability"]
        body.append(
            [r["experiment"], r["gain_set"]]
            + [fmt(v[k], 3) for k in ("C1", "C2", "C3", "C4")]
            + [
                "stable" if st["routh_stable"] else "unstable",
                "stable" if st["max_real_eig"] < 0 else "unstable",
                fmt(st["slowest_time_constant_s"], 3),
            ]
        )
    return markdown_table(header, body)


def _sweep_table(sweep: list[dict], kind: str, key: str, label: str) -> str:
    cs = sorted({r["settings"]["C"] for r in sweep})
    header = (
        ["C [N·m·s/rad]"] + [f"{LABEL[c]} {label}" for c in CONTROLLERS] + [f"{LABEL[c]} stable" for c in CONTROLLERS]
    )
    body = []
    for c in cs:
        line = [fmt(c, 3)]
        cells = {}
        for ctl in CONTROLLERS:
            r = next(
                (x for x in sweep if x["settings"]["C"] == c and x["controller"] == ctl and x["experiment"] == kind),
                None,
            )
            cells[ctl] = r
            line.append(fmt(r[key], 4) if r else "—")
        line += [("yes" if cells[ctl]["stable"] else "no") if cells[ctl] else "—" for ctl in CONTROLLERS]
        body.append(line)
    return markdown_table(header, body)


def _h_table(sweep: list[dict]) -> str:
    header = ["experiment", "controller", "h [ms]", "1 − ρ sampled", "sampled loop", "SSE"]
    body = []
    for r in sorted(sweep, key=lambda r: (r["experiment"], r["controller"], -r["h"])):
        body.append(
            [
                r["experiment"],
                LABEL[r["controller"]],
                fmt(r["h"], 3, 1e3),
                fmt_margin(r["sampled_spectral_radius"]),
                "stable" if r["sampled_spectral_radius"] < 1 else "unstable",
                fmt(r["sse"], 5),
            ]
        )
    return markdown_table(header, body)


def _rest_table(rest: list[dict]) -> str:
    header = [
        "controller",
        "h [ms]",
        "1 − ρ sampled",
        "max |e| over the second half [rad]",
        "mean |e| over the last 10 % [rad]",
    ]
    body = [
        [
            LABEL[r["controller"]],
            fmt(r["h"], 3, 1e3),
            fmt_margin(r["sampled_spectral_radius"]),
            fmt(r["max_abs_error_late"], 3),
            fmt(r["steady_state_error"], 3),
        ]
        for r in sorted(rest, key=lambda r: (r["controller"], -r["h"]))
    ]
    return markdown_table(header, body)


def _margin_sentence(row: dict | None) -> str:
    """Why a sampled loop can fail where the continuous one holds: its slowest modes."""
    if not row or row["max_real_eig"] >= 0:
        return ""
    eig = row["stability"]["eigenvalues"]
    modes = ", ".join(
        f"{fmt(re, 3)} {'±' if im else ''}{fmt(abs(im), 3) + 'j' if im else ''}".strip()
        for re, im in eig[:4]
        if im >= 0
    )
    return (
        f"The continuous loop's slowest modes are {modes} 1/s: a lightly damped resonant pair that "
        "the extra phase lag of the zero-order hold and of the forward-Euler integrator (about half a step) "
        "can push across the unit circle when h is too large."
    )


def _claims(rows: list[dict], sweep_c: list[dict], sweep_h: list[dict], rest: list[dict] = ()) -> str:
    text = []
    # -- overshoot
    n_p, p_p = pick(rows, "step", NDC, "paper"), pick(rows, "step", PPI, "paper")
    text.append("### “The overshoot for the nonlinear damping control is decreased by 11.4 percent”\n")
    if n_p and p_p and n_p["overshoot_pct"] is not None and p_p["overshoot_pct"] is not None:
        d = p_p["overshoot_pct"] - n_p["overshoot_pct"]
        text.append(
            f"With Table 2's gains at our defaults the NDC overshoots {fmt(n_p['overshoot_pct'], 3)} % and the P-PI "
            f"{fmt(p_p['overshoot_pct'], 3)} %: the NDC's overshoot is {'lower' if d > 0 else 'higher'} by "
            f"{fmt(abs(d), 3)} percentage points ({fmt(abs(d) / p_p['overshoot_pct'] * 100, 3)} % relative). "
            + ("**The claim holds here.**" if d > 0 else "**The claim does not hold under our reading.**")
            + (
                " The NDC with these gains is not stable (see below): its response does not settle."
                if not n_p["stable"]
                else ""
            )
        )
    ndc_b, ppi_b = best_stable(rows, "step", NDC), best_stable(rows, "step", PPI)
    if ndc_b and ppi_b:
        d = ppi_b["overshoot_pct"] - ndc_b["overshoot_pct"]
        text.append(
            f"\n\nWith the best *stable* tuned gains (lowest SSE among the verified-stable tunings) the NDC "
            f"({ndc_b['gain_set']}, SSE {fmt(ndc_b['sse'], 5)}) overshoots {fmt(ndc_b['overshoot_pct'], 3)} % and the "
            f"P-PI ({ppi_b['gain_set']}, SSE {fmt(ppi_b['sse'], 5)}) {fmt(ppi_b['overshoot_pct'], 3)} %: a difference of "
            f"{fmt(d, 3)} points in the NDC's {'favour' if d > 0 else 'disfavour'} "
            f"({fmt(abs(d) / ppi_b['overshoot_pct'] * 100, 3)} % relative). "
            + (
                "Qualitatively the claim (NDC overshoots less) holds for tuned, stable gains; the figure 11.4 is not "
                "reproduced exactly."
                if d > 0
                else "The claim does not hold for tuned gains either."
            )
        )
    steps = [r for r in sweep_c if r["experiment"] == "step"]
    pairs = []
    for c in sorted({r["settings"]["C"] for r in steps}):
        a = next((r for r in steps if r["settings"]["C"] == c and r["controller"] == NDC), None)
        b = next((r for r in steps if r["settings"]["C"] == c and r["controller"] == PPI), None)
        if a and b and a["overshoot_pct"] is not None and b["overshoot_pct"] is not None:
            pairs.append((c, b["overshoot_pct"] - a["overshoot_pct"], a["stable"]))
    if pairs:
        holds = [p for p in pairs if p[1] > 0]
        listing = ", ".join(
            f"C = {fmt(c, 3)}: {fmt(d, 3)} points ({'stable' if st else 'NDC not stable'})" for c, d, st in pairs
        )
        crossings = [
            f"{fmt(c0, 3)} and {fmt(c1, 3)}"
            for (c0, d0, _), (c1, d1, _) in itertools.pairwise(pairs)
            if (d0 - CLAIM_OVERSHOOT_POINTS) * (d1 - CLAIM_OVERSHOOT_POINTS) <= 0
        ]
        text.append(
            f"\n\nDamping sweep with Table 2's gains (P-PI overshoot minus NDC overshoot): {listing}. "
            + (
                f"The NDC's overshoot is the lower one for C ∈ {{{', '.join(fmt(p[0], 3) for p in holds)}}} N·m·s/rad"
                + (
                    f"; the difference passes through 11.4 points for C between {' and between '.join(crossings)} "
                    "N·m·s/rad"
                    if crossings
                    else ""
                )
                + "; "
                + (
                    "but in none of these settings is the NDC with Table 2's gains stable: the damping "
                    "turns the divergence into a bounded oscillation (a limit cycle where Γ(e) rises), it "
                    "does not remove it."
                    if not any(p[2] for p in holds)
                    else "and some of these settings are stable."
                )
                if holds
                else "No damping in the sweep makes the NDC's overshoot lower."
            )
        )
    # -- stability conditions
    text.append("\n\n### “The controller gains also satisfy the stability conditions 15–18”\n")
    for kind in ("step", "sine"):
        r = pick(rows, kind, NDC, "paper")
        if not r:
            continue
        v = r["stability"]["routh_values"]
        failed = [k for k, ok in r["routh"].items() if not ok]
        text.append(
            f"- {PAPER_TABLE[kind]} ({kind}) NDC: C1 = {fmt(v['C1'], 3)}, C2 = {fmt(v['C2'], 3)}, "
            f"C3 = {fmt(v['C3'], 3)}, C4 = {fmt(v['C4'], 3)} → "
            + (f"**{', '.join(failed)} violated**" if failed else "all four satisfied")
            + f"; max Re λ = {fmt(r['max_real_eig'], 3)} 1/s; sampled at h = {fmt(r['h'] * 1e3, 3)} ms, "
            f"1 − ρ = {fmt_margin(r['sampled_spectral_radius'])} ({'stable' if r['sampled_spectral_radius'] < 1 else 'unstable'}). "
            + (
                "The claim fails for these gains."
                if failed
                else (
                    "The continuous-time claim holds"
                    + (", but the sampled loop at this h does not." if r["sampled_spectral_radius"] >= 1 else ".")
                )
            )
            + "\n"
        )
    t3 = [r for r in sweep_h if r["experiment"] == "sine" and r["controller"] == NDC]
    if t3:
        ok = sorted(r["h"] for r in t3 if r["sampled_spectral_radius"] < 1)
        bad = sorted(r["h"] for r in t3 if r["sampled_spectral_radius"] >= 1)
        text.append(
            f"\nStep-size sweep, Table 3 NDC: sampled loop stable at h ∈ {{{', '.join(fmt(h * 1e3, 3) for h in ok)}}} ms, "
            f"unstable at h ∈ {{{', '.join(fmt(h * 1e3, 3) for h in bad)}}} ms. "
            + _margin_sentence(pick(rows, "sine", NDC, "paper"))
        )
        near = {r["h"]: r for r in rest if r["controller"] == NDC}
        if near:
            a = next(iter(near.values()))["settings"]["amplitude"]
            text.append(
                " Near rest (a "
                + fmt(a, 3)
                + " rad step) Table 3's NDC ends with max |e| over the second half of "
                + ", ".join(
                    f"{fmt(r['max_abs_error_late'], 3)} rad at h = {fmt(h * 1e3, 3)} ms"
                    for h, r in sorted(near.items(), reverse=True)
                )
                + ": where the sampled loop is unstable the error grows until Γ(e) > 1 supplies enough "
                "damping (a limit cycle); along the 1 rad sine the error never stays near 0, which is why "
                "the sine runs stay bounded."
            )
        text.append("\n")
    text.append(
        "\nIn our reading C3 reads J_m K_i + D (K − K_p) > 0: with motor-velocity damping and link-position "
        "feedback, K_p above the shaft stiffness K = 10.658 N·m/rad needs a *small* damping "
        "D < J_m K_i/(K_p − K). Table 2 has K_p = 11.237 > K and D = 0.031, hence C3 fails.\n"
    )
    # -- sine tracking
    text.append("\n### “Superior sinusoidal tracking of the NDC”\n")
    n_s, p_s = pick(rows, "sine", NDC, "paper"), pick(rows, "sine", PPI, "paper")
    if n_s and p_s:
        text.append(
            f"With Table 3's gains: NDC SSE {fmt(n_s['sse'], 5)} vs P-PI SSE {fmt(p_s['sse'], 5)} "
            f"(late max |e| {fmt(n_s['max_abs_error_late'], 3)} vs {fmt(p_s['max_abs_error_late'], 3)} rad): "
            + ("the NDC tracks better, as claimed" if n_s["sse"] < p_s["sse"] else "the P-PI tracks better")
            + (", although Table 3's NDC is not stable by our verdict" if not n_s["stable"] else "")
            + ". "
        )
    nb, pb = best_stable(rows, "sine", NDC), best_stable(rows, "sine", PPI)
    if nb and pb:
        text.append(
            f"Best stable tuned gains: NDC SSE {fmt(nb['sse'], 5)} ({nb['gain_set']}) vs P-PI SSE "
            f"{fmt(pb['sse'], 5)} ({pb['gain_set']}): "
            + ("the NDC is better" if nb["sse"] < pb["sse"] else "the P-PI is better")
            + ". "
        )
    kv = pick(rows, "sine", PPI, "nm-paper-stable-kvff")
    if kv and nb:
        ndc_wins = pb is not None and nb["sse"] < pb["sse"]
        text.append(
            f"Letting the P-PI use its velocity feedforward (k_vff tuned too, stability-aware) gives SSE "
            f"{fmt(kv['sse'], 5)} (k_vff = {fmt(kv['gains']['kvff'], 4)}), "
            + ("better than the NDC" if kv["sse"] < nb["sse"] else "still worse than the NDC")
            + (
                ": the NDC's advantage holds only with the P-PI's feedforward switched off (Table 3 has "
                "k_vff = 0), and the NDC has no use for ω_ref at all."
                if ndc_wins and kv["sse"] < nb["sse"]
                else "."
            )
        )
    # -- the finite-horizon trap
    plain = [r for r in rows if r["gain_set"] in ("nm-paper", "nm-generic")]
    unstable = [r for r in plain if not r["stable"]]
    if plain:
        text.append(
            f"\n\n### SSE-only tuning and stability\n\n{len(unstable)} of the {len(plain)} plain SSE tunings "
            "ended at gain sets that are not stable"
            + (
                ": "
                + "; ".join(
                    f"{LABEL[r['controller']]} {r['experiment']} {r['gain_set']} (max Re λ = {fmt(r['max_real_eig'], 3)} 1/s, "
                    f"1 − ρ = {fmt_margin(r['sampled_spectral_radius'])}, long run {'settles' if (r['stability']['long_run'] or {}).get('ok') else 'does not settle'})"
                    for r in unstable
                )
                if unstable
                else ""
            )
            + ". The SSE over the window cannot see a slow divergence (typically a slightly negative integral "
            "gain); the stability-aware variant rejects any gain set whose linearised loop, continuous or "
            "sampled, decays slower than the margin σ, before simulating it."
        )
    return "".join(text)


def write_report(s, results: list[dict], timing: dict, t0: float) -> None:
    out = Path(s.out)
    out.mkdir(parents=True, exist_ok=True)
    summary = summary_rows(results)
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    sweeps = {
        g: json_clean([r["row"] for r in results if r["row"]["group"] == g]) for g in ("sweep-C", "sweep-h", "rest")
    }
    (out / "sweeps.json").write_text(json.dumps(sweeps, indent=1))
    tunings = json_clean([{**r["tuning"], "id": r["row"]["id"]} for r in results if r["tuning"]])
    (out / "tunings.json").write_text(json.dumps(tunings))
    n_csv = write_csvs(out, results)
    figures = write_figures(out, results, best_stable) if s.figures else []
    tuned = [t for t in tunings]
    evals = [t["nfev"] for t in tuned]
    per_kind = {}
    for t in tuned:
        if t["ms_per_evaluation"]:
            per_kind.setdefault(t["experiment"]["kind"], (t["experiment"]["horizon"], []))[1].append(
                t["ms_per_evaluation"]
            )
    timing.update(
        evaluations_per_tuning={
            "min": min(evals) if evals else 0,
            "max": max(evals) if evals else 0,
            "mean": float(np.mean(evals)) if evals else 0,
            "total": int(sum(evals)),
        },
        ms_per_evaluation_in_tunings={
            kind: {"horizon_s": hz, "median": float(np.median(v)), "min": min(v), "max": max(v)}
            for kind, (hz, v) in per_kind.items()
        },
        csv_files=n_csv,
        figures=figures,
    )
    timing["wall_before_report_s"] = time.perf_counter() - t0
    (out / "timing.json").write_text(json.dumps(json_clean(timing), indent=1))
    (out / "report.md").write_text(_markdown(s, summary, sweeps, tunings, timing))


def _markdown(s, rows: list[dict], sweeps: dict, tunings: list[dict], timing: dict) -> str:
    b = timing["benchmark"]
    e = timing["evaluations_per_tuning"]
    plant = {**PLANT, "C": s.C, "m_link": s.m_link}
    parts = [
        "# Reproduction of paper 1 through the FMUs",
        "",
        "Paper 1: an optimised nonlinear damping controller (NDC) for a flexible-joint arm, benchmarked against a "
        "cascaded P-PI, both tuned by Nelder-Mead on the SSE (eq. 8). Every number below comes from closed-loop "
        "co-simulation of `dist/FlexibleJointPlant.fmu` and `dist/FlexibleJointController.fmu` through fmpy "
        "(Gauss-Seidel, docs/model.md §3), except the eigenvalues and spectral radii, which come from the linearised loop.",
        "",
        "## Settings",
        "",
        f"- Plant: J_m = {plant['J_m']}, J_l = {plant['J_l']}, K = {plant['K']}, C = {plant['C']}, "
        f"m_link = {plant['m_link']} (d_link = {plant['d_link']}, g = {plant['g']}).",
        f"- Step: θ_ref = {s.amplitude} rad, {s.step_horizon} s. Sine: θ_ref = {s.amplitude} sin 2π·{s.frequency}·t, "
        f"ω_ref its derivative, {s.sine_horizon} s. Communication step h = {s.h * 1e3:g} ms; SSE on T_s = 1 ms.",
        f"- Nelder-Mead (scipy), at most {s.maxfev} evaluations per tuning; initial simplex edges 10 % of each gain "
        "(with a floor per gain). Generic start: NDC K_p = 2, K_i = 0.5, K_d = K_n = 0.05, β = −10; P-PI k_pp = 10, "
        "k_vp = 0.05, k_vi = 0.1. P-PI's k_vff is held at 0 as in the paper, except in `nm-paper-stable-kvff`.",
        f"- Stability-aware variant: a gain set whose linearised loop decays slower than σ = {s.min_decay} 1/s "
        "(continuous max Re λ > −σ, or sampled ρ > e^(−σh)) is charged a penalty above any feasible SSE, without "
        "being simulated.",
        f"- Verdict `stable` = continuous linearised loop Hurwitz **and** sampled loop ρ < 1 at h **and** a run "
        f"{s.long_factor:g}× longer than the horizon through the FMUs still settling (deviation from the constant or "
        "periodic steady state shrinking, error not growing). The linearisation is about the regulated equilibrium "
        "(e = 0, θ_l = A for the step, 0 for the sine), where Γ = 1 and the NDC's damping is D = K_d + K_n. "
        "Routh conditions C1–C4 are docs/model.md §2's (eqs. 15–18, valid for C = 0).",
        "- Gain sets: " + "; ".join(f"`{k}` = {v}" for k, v in GAIN_SETS.items()) + ".",
        "",
        "## Speed",
        "",
        f"- One 2 s closed-loop evaluation at h = {b['h'] * 1e3:g} ms (2001 communication points, NDC step, "
        f"{b.get('engine', 'python')} co-simulation loop): "
        f"**{b['ms_per_run_state']:.2f} ms** restoring a saved FMU state, {b['ms_per_run_reset']:.2f} ms with "
        f"fmi2Reset + re-initialisation (medians of {b['reps']} interleaved runs; fastest runs "
        f"{b['ms_per_run_state_min']:.2f} and {b['ms_per_run_reset_min']:.2f} ms).",
        f"- Bringing both FMUs back to t = 0 alone: fmi2SetFMUstate ×2 = {b['us_restore_state']:.1f} µs, "
        f"fmi2Reset + setup/enter/exit initialisation ×2 = {b['us_reset_initialize']:.1f} µs: "
        f"**{'restoring the state' if b['faster'] == 'state' else 'resetting'} is faster**, by "
        f"{abs(b['us_reset_initialize'] - b['us_restore_state']):.1f} µs per run — under 1 % of a run either way.",
        f"- In the tunings ({timing['workers']} processes in parallel), ms per simulated evaluation: "
        + "; ".join(
            f"{kind} ({fmt(v['horizon_s'], 3)} s) median {fmt(v['median'], 3)}, range {fmt(v['min'], 3)}–"
            f"{fmt(v['max'], 3)}"
            for kind, v in timing["ms_per_evaluation_in_tunings"].items()
        )
        + f". Evaluations per tuning {e['min']}–{e['max']} (mean {fmt(e['mean'], 4)}, total {e['total']}).",
        f"- Wall time of the whole reproduction on {timing['workers']} worker processes ({timing['cpu_count']} CPUs): "
        f"**{timing['wall_before_report_s']:.1f} s** up to writing this file (jobs: {timing['jobs_wall_s']:.1f} s).",
        "",
    ]
    for kind in ("step", "sine"):
        if not any(r["experiment"] == kind for r in rows):
            continue
        table = "Table 2" if kind == "step" else "Table 3"
        parts += [f"## {kind.capitalize()} experiment (in the form of the paper's {table})", ""]
        for ctl in CONTROLLERS:
            parts += [f"Gains, {LABEL[ctl]}:", "", _gains_table(rows, kind, ctl), ""]
        parts += ["Performance and stability:", "", _performance_table(rows, kind), ""]
    parts += [
        "## Routh conditions of the NDC gain sets (C1–C4, docs/model.md §2)",
        "",
        _routh_table(rows),
        "",
        "The Routh verdict (all of C1–C4 positive) and the eigenvalue verdict (max Re λ < 0) agree wherever "
        "C = 0, as they must: C1–C4 are the signs of the first column of the Routh array of the characteristic "
        "polynomial."
        + (
            f" Here C = {s.C}: the C1–C4 formulas (derived for C = 0) do not apply, and the eigenvalues decide."
            if s.C != 0
            else ""
        ),
        "",
    ]
    parts += [
        "## Do the paper's claims hold?",
        "",
        _claims(rows, sweeps["sweep-C"], sweeps["sweep-h"], sweeps["rest"]),
        "",
    ]
    if sweeps["sweep-C"]:
        parts += [
            "## Damping sweep with the paper's gains",
            "",
            "Step (Table 2 gains), overshoot:",
            "",
            _sweep_table(sweeps["sweep-C"], "step", "overshoot_pct", "overshoot %"),
            "",
            "Sine (Table 3 gains), SSE:",
            "",
            _sweep_table(sweeps["sweep-C"], "sine", "sse", "SSE"),
            "",
        ]
    if sweeps["sweep-h"]:
        parts += ["## Communication step sweep with the paper's gains", "", _h_table(sweeps["sweep-h"]), ""]
    if sweeps["rest"]:
        r0 = sweeps["rest"][0]["settings"]
        parts += [
            f"## Table 3's gains near rest ({fmt(r0['amplitude'], 3)} rad step, {fmt(r0['horizon'], 3)} s)",
            "",
            _rest_table(sweeps["rest"]),
            "",
        ]
    parts += [
        "## Files",
        "",
        "- `summary.json`: one object per (experiment, gain set): controller, experiment, gains, h, sse, "
        "overshoot_pct, settling_time_s, max_real_eig, routh (C1..C4, NDC only), sampled_spectral_radius, stable, "
        "then details (rise time, steady-state error, peak torque, eigenvalues, long run, tuning statistics).",
        "- `sweeps.json`: the damping and step-size sweeps; `tunings.json`: every tuning with its cost history; "
        "`timing.json`: the speed figures.",
        f"- `trajectories/*.csv`: every simulated trajectory ({timing['csv_files']} files; t, references, "
        "plant states, τ_m, e, and Γ(e) for the NDC).",
        "- Figures: " + ", ".join(f"`{f}`" for f in timing["figures"]) + ".",
        "",
        "Regenerate with `scripts/run.sh` (or `python -m flexjoint reproduce --help` for the options).",
        "",
    ]
    return "\n".join(parts)
