"""CSV and PNG of a run of an SSP package."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .run import Result


def write_outputs(result: Result, package: Path, out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    stem = f"{Path(package).stem}-{result.parameter_set}-{result.coupling}"
    names = sorted(result.columns)
    csv = out / f"{stem}.csv"
    data = np.column_stack([result.t, *(result.columns[n] for n in names)])
    np.savetxt(csv, data, delimiter=",", header=",".join(["time", *names]), comments="", fmt="%.17g")
    angles = [n for n in names if n.split(".")[1] in ("theta_l", "q1", "q2", "theta_ref")]
    torques = [n for n in names if n.split(".")[1].startswith("tau_m")]
    fig, ax = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    for n in angles:
        ax[0].plot(result.t, result.columns[n], label=n)
    for n in torques:
        ax[1].plot(result.t, result.columns[n], label=n)
    ax[0].set_ylabel("rad")
    ax[1].set_ylabel("N.m")
    ax[1].set_xlabel("t (s)")
    ax[0].legend()
    ax[1].legend()
    ax[0].set_title(f"{Path(package).name}: {result.parameter_set} ({result.coupling}, h = {result.h:g} s)")
    png = out / f"{stem}.png"
    fig.savefig(png, dpi=100)
    plt.close(fig)
    return [csv, png]
