"""``python -m flexjoint.ssp pack`` writes dist/ssp/*.ssp; ``... simulate PACKAGE`` runs one (CSV + PNG)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .fmu_info import SspError

ROOT = Path(__file__).resolve().parents[3]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m flexjoint.ssp", description=__doc__)
    sub = ap.add_subparsers(dest="command", required=True)
    p = sub.add_parser("pack", help="write the SSP packages from dist/*.fmu")
    p.add_argument("--fmu-dir", type=Path, default=ROOT / "dist")
    p.add_argument("--out", type=Path, default=ROOT / "dist" / "ssp")
    p.add_argument("--summary", type=Path, default=ROOT / "results" / "summary.json",
                   help="the reproduction's results, for the tuned-* parameter sets (skipped if missing)")  # fmt: skip
    p.add_argument("--certificates", type=Path, default=ROOT / "results" / "robust" / "certificate.json",
                   help="the robust study's certificates, for tuned-robust-* (skipped if missing)")  # fmt: skip
    s = sub.add_parser("simulate", help="run a package's system with the project's master")
    s.add_argument("package", type=Path)
    s.add_argument("--parameter-set", default=None, help="default: the set the SSD binds")
    s.add_argument("--coupling", default="gauss-seidel", choices=["gauss-seidel", "jacobi", "jacobi-zero"])
    s.add_argument("--step-size", type=float, default=None)
    s.add_argument("--stop-time", type=float, default=None)
    s.add_argument("--out", type=Path, default=ROOT / "results" / "ssp")
    a = ap.parse_args(argv)
    try:
        if a.command == "pack":
            from .write import build_all

            for path in build_all(a.fmu_dir, a.out, a.summary, a.certificates):
                print(f"[ssp-pack] {path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}", file=sys.stderr)
        else:
            from .output import write_outputs
            from .run import simulate

            result = simulate(a.package, a.parameter_set, a.coupling, a.step_size, a.stop_time)
            for path in write_outputs(result, a.package, a.out):
                print(path)
    except SspError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
