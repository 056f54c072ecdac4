#!/usr/bin/env bash
# Runs every test of the project on a fresh machine: installs what it needs (Debian's
# libclang for the header-binding test, a local .venv with the Python tools), then
#   1. cargo test: unit tests of the framework and models, ABI integration tests;
#   2. packages dist/*.fmu;
#   3. pytest on the packaged FMUs (fmpy, fmu-manipulation-toolbox, libcosimpy).
set -euo pipefail
cd "$(dirname "$0")/.."

# bindgen (used by the dev-dependency fmi-sys, which reads the standard's headers) needs libclang.
if ! dpkg -s libclang-dev >/dev/null 2>&1; then
    echo "[test] installing libclang-dev (for the fmi-sys header bindings)"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >/dev/null && apt-get install -y -qq libclang-dev >/dev/null
fi

echo "[test] cargo test"
cargo test --workspace --quiet

echo "[test] packaging dist/*.fmu"
scripts/build-fmus.sh

echo "[test] python environment"
bash scripts/setup-venv.sh

echo "[test] pytest on the packaged FMUs"
.venv/bin/python -m pytest tests/python -q
