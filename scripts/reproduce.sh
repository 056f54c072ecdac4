#!/usr/bin/env bash
# Reproduces paper 1 through the FMUs: builds dist/*.fmu, sets up .venv, then runs
# `python -m flexjoint reproduce` (results in results/: report.md, summary.json, figures, CSVs).
#
# Arguments are passed to the reproduction, e.g.
#   scripts/reproduce.sh --quick            # reduced run (seconds), also FLEXJOINT_QUICK=1
#   scripts/reproduce.sh --out /tmp/r --maxfev 300 --workers 2
#   scripts/reproduce.sh --help
# SKIP_BUILD=1 skips the FMU build (dist/ must then exist).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

if [ "${SKIP_BUILD:-0}" != "1" ]; then
    echo "[reproduce.sh] building the FMUs" >&2
    scripts/build-fmus.sh
fi
for fmu in dist/FlexibleJointPlant.fmu dist/FlexibleJointController.fmu; do
    [ -f "$fmu" ] || { echo "[reproduce.sh] missing $fmu (run scripts/build-fmus.sh)" >&2; exit 1; }
done
echo "[reproduce.sh] Python environment" >&2
bash scripts/setup-venv.sh >&2
exec .venv/bin/python -m flexjoint reproduce "$@"
