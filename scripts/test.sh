#!/usr/bin/env bash
# Runs every test of the project on a fresh machine: installs what it needs (system packages
# through scripts/bootstrap.sh --for test, a local .venv with the Python tools), then
#   0. the gates: cargo fmt --check (workspace and fuzz/), clippy with -D warnings, ruff check and
#      ruff format --check; all four run, and the script stops naming those that failed;
#   1. cargo test: unit tests of the framework and models, ABI integration tests; then the
#      proof that a new FMU is one folder (tests/abi/tests/fifth_fmu.rs, ignored by default:
#      it builds a copy of the workspace in target/fifth-fmu/);
#   2. the ABI tests under ThreadSanitizer and under MemorySanitizer with an instrumented std
#      (scripts/tsan.sh, scripts/msan.sh: stable toolchain and Debian's rust-src; MSan's C parts
#      by clang); with a nightly toolchain (`cargo +nightly`): the ABI
#      tests again under AddressSanitizer + LeakSanitizer (scripts/sanitize.sh) and a 25 s smoke
#      run of each fuzz target (scripts/fuzz.sh); without one it says that it skipped them;
#   3. packages dist/*.fmu for every platform (scripts/build-fmus.sh: x86-64 Linux, Windows x64,
#      aarch64 Linux);
#   4. the ABI suite on Windows x64 under wine and on aarch64 Linux under qemu-user, against the
#      binaries of those archives, and the comparison of all three platforms
#      (scripts/cross-test.sh); a platform that cannot run fails the test command;
#   5. pytest on the packaged FMUs (fmpy, fmu-manipulation-toolbox, libcosimpy).
# Each step's wall time is printed at its end (and all of them at the end of the run).
set -euo pipefail
cd "$(dirname "$0")/.."

timings=()
timing() { timings+=("  $1: $(( $(date +%s) - $2 )) s"); }
step=$(date +%s)
bash scripts/bootstrap.sh --for test
timing "bootstrap (system packages, rust-src, the wine root)" "$step"

echo "[test] python environment"
bash scripts/setup-venv.sh

# The Python files the gates cover (pyproject.toml configures ruff).
PY_FILES=(python tests/python scripts/*.py)
failed=()
gate() {
    local name="$1"
    shift
    echo "[test] gate: $name"
    if ! "$@"; then
        echo "[test] gate FAILED: $name ($*)" >&2
        failed+=("$name")
    fi
}
# fuzz/ is outside the workspace and builds only with nightly: rustfmt reads its sources directly.
gate "rustfmt" cargo fmt --all --check
gate "rustfmt (fuzz/)" rustfmt --check --edition 2021 fuzz/src/*.rs fuzz/fuzz_targets/*.rs fuzz/examples/*.rs
gate "clippy" cargo clippy --workspace --all-targets --quiet -- -D warnings
gate "ruff check" .venv/bin/ruff check --quiet "${PY_FILES[@]}"
gate "ruff format" .venv/bin/ruff format --check --quiet "${PY_FILES[@]}"
if [ ${#failed[@]} -gt 0 ]; then
    echo "[test] stopped: the gate(s) failed: ${failed[*]}" >&2
    echo "[test] (cargo fmt --all and .venv/bin/ruff format ${PY_FILES[*]} fix the formatting)" >&2
    exit 1
fi

echo "[test] cargo test"
step=$(date +%s)
cargo test --workspace --quiet
timing "cargo test" "$step"
echo "[test] a fifth FMU is one folder (tests/abi/tests/fifth_fmu.rs)"
step=$(date +%s)
cargo test -p abi-tests --test fifth_fmu --quiet -- --ignored
timing "fifth FMU" "$step"

echo "[test] the ABI tests under ThreadSanitizer, std instrumented too (scripts/tsan.sh)"
step=$(date +%s)
bash scripts/tsan.sh
timing "TSan" "$step"

echo "[test] the ABI tests under MemorySanitizer, std and the C parts instrumented too (scripts/msan.sh)"
step=$(date +%s)
bash scripts/msan.sh
timing "MSan" "$step"

# Asked of rustup first, so that a machine without nightly is never made to download it.
if rustup toolchain list 2>/dev/null | grep '^nightly' >/dev/null && cargo +nightly --version >/dev/null 2>&1; then
    echo "[test] the ABI tests under ASan + LSan (scripts/sanitize.sh)"
    step=$(date +%s)
    bash scripts/sanitize.sh
    timing "ASan + LSan" "$step"
    echo "[test] fuzz smoke run, 25 s per target (scripts/fuzz.sh)"
    step=$(date +%s)
    bash scripts/fuzz.sh 25
    timing "fuzz smoke" "$step"
else
    echo "[test] skipped: no nightly toolchain (the ASan + LSan suite and the fuzz smoke run need cargo +nightly)"
fi

echo "[test] packaging dist/*.fmu (every platform)"
step=$(date +%s)
scripts/build-fmus.sh
timing "packaging, every platform" "$step"

echo "[test] the ABI suite on Windows x64 (wine) and aarch64 Linux (qemu), and across platforms (scripts/cross-test.sh)"
step=$(date +%s)
PYTHON=.venv/bin/python bash scripts/cross-test.sh
timing "the other platforms" "$step"

echo "[test] pytest on the packaged FMUs"
step=$(date +%s)
.venv/bin/python -m pytest tests/python -q
timing "pytest" "$step"
echo "[test] wall time of each step:"
printf '%s\n' "${timings[@]}"
