#!/usr/bin/env bash
# The main job on a fresh machine: build and package the FMUs, set up the Python tools, and
# reproduce the papers through the FMUs (paper 1: co-simulation, Nelder-Mead tuning, stability
# verdicts; paper 2: the sliding-mode study), writing results/report.md, summary.json, figures
# and trajectory CSVs; then the robust study over plant uncertainty (results/robust/, see ROBUST
# below). About a minute on 2 cores once the FMUs are built.
#
# Arguments go to `python -m flexjoint reproduce`, e.g.
#   scripts/run.sh --quick            # reduced run (seconds), also FLEXJOINT_QUICK=1
#   scripts/run.sh --out /tmp/r --maxfev 300 --workers 2
#   scripts/run.sh --help
# SKIP_BUILD=1 skips the FMU build (dist/ must then exist).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/bootstrap.sh --for run >&2
if [ "${SKIP_BUILD:-0}" != "1" ]; then
    echo "[run] building the FMUs" >&2
    scripts/build-fmus.sh
fi
# The FMUs, and the native co-simulation loop of the Python master (FLEXJOINT_ENGINE=python runs
# without it).
needed=(dist/FlexibleJointPlant.fmu dist/FlexibleJointController.fmu dist/FlexibleJointArm2.fmu
        dist/FlexibleJointArm2Controller.fmu)
[ "${FLEXJOINT_ENGINE:-native}" = "python" ] || needed+=(dist/libcosim_loop.so)
for file in "${needed[@]}"; do
    [ -f "$file" ] || { echo "[run] missing $file (run scripts/build-fmus.sh)" >&2; exit 1; }
done
echo "[run] Python environment" >&2
bash scripts/setup-venv.sh >&2
case " $* " in
    *" --help "* | *" -h "*) exec .venv/bin/python -m flexjoint reproduce "$@" ;;
esac
# The robust study over plant uncertainty (python -m flexjoint robust run, on a Dask LocalCluster)
# follows the reproduction, into <out>/robust/, with the reproduction's tuned gains as one of its
# starts. ROBUST chooses its size: reduced (default: 257 plants and the certifier, about 45 s),
# full (4097 plants), quick (default with --quick or FLEXJOINT_QUICK=1) or off.
robust="${ROBUST:-}"
if [ -z "$robust" ]; then
    robust=reduced
    case " $* " in *" --quick "*) robust=quick ;; esac
    [ "${FLEXJOINT_QUICK:-0}" = "0" ] || [ -z "${FLEXJOINT_QUICK:-}" ] || robust=quick
fi
case "$robust" in
    off | reduced | full | quick) ;;
    *) echo "[run] ROBUST must be reduced, full, quick or off, not '$robust'" >&2; exit 2 ;;
esac
.venv/bin/python -m flexjoint reproduce "$@"

out=results
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
    case "${args[i]}" in
        --out) out="${args[i + 1]:-results}" ;;
        --out=*) out="${args[i]#--out=}" ;;
    esac
done
robust_run=(.venv/bin/python -m flexjoint robust run --out "$out/robust" --nominal-from "$out/summary.json")
case " $* " in *" --quiet "*) robust_run+=(--quiet) ;; esac
case "$robust" in
    reduced) exec "${robust_run[@]}" ;;
    full) exec "${robust_run[@]}" --full ;;
    quick) exec "${robust_run[@]}" --samples 8 --tune-samples 0 --maxfev 15 --horizon 0.5 --certify-cells 100 ;;
esac
