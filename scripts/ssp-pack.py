#!/usr/bin/env python3
"""Writes dist/ssp/*.ssp from dist/*.fmu (scripts/build-fmus.sh calls it; docs/ssp.md).

The tuned-* parameter sets come from results/summary.json when the reproduction has written it
(``python -m flexjoint``), the tuned-robust-* sets from results/robust/certificate.json when the
robust study has; run this script again afterwards to add them."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "python"))

from flexjoint.ssp.__main__ import main  # noqa: E402

if __name__ == "__main__":
    raise SystemExit(main(["pack", *sys.argv[1:]]))
