#!/usr/bin/env bash
# Builds the release libraries of every FMU crate and packages them into dist/*.fmu.
set -euo pipefail
cd "$(dirname "$0")/.."
MODELS=(FlexibleJointPlant FlexibleJointController FlexibleJointArm2 FlexibleJointArm2Controller)
cargo build --release --quiet -p fmu-plant -p fmu-controller -p fmu-arm2 -p fmu-arm2-controller
cargo run --release --quiet -p fmu-pack -- "${MODELS[@]}"
