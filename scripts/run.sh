#!/usr/bin/env bash
# The main job on a fresh machine: build and package the FMUs, set up the Python tools, and
# reproduce paper 1's experiments through the FMUs (co-simulation, tuning, stability,
# report and figures under results/). Extra arguments go to `python -m flexjoint reproduce`.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build-fmus.sh
bash scripts/setup-venv.sh
.venv/bin/python -m flexjoint reproduce "$@"
