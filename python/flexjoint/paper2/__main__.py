"""python -m flexjoint.paper2: paper 2's study on its own (``python -m flexjoint reproduce`` runs it too)."""

from __future__ import annotations

import argparse

from ..paths import RESULTS
from . import __doc__ as DOC
from .study import run


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m flexjoint.paper2", description=DOC.split("\n\n")[0])
    parser.add_argument("--out", default=str(RESULTS / "sliding_study"), help="output folder")
    parser.add_argument("--quick", action="store_true", help="fewer runs (for tests)")
    args = parser.parse_args(argv)
    res = run(args.out, quick=args.quick)
    print(
        f"wrote {args.out}/sliding_study.md, sliding_study.json and {len(res['plots'])} plots "
        f"in {res['runtime_s']:.1f} s"
    )
    for k, v in res["findings"].items():
        print(f"  {k}: {v}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
