#!/usr/bin/env bash
# MemorySanitizer over the FMU libraries and a part of the ABI suite, on the stable toolchain.
#
#   scripts/msan.sh              the canary, then the suites of QUICK below (the test command)
#   MSAN_FULL=1 scripts/msan.sh  the canary, then the whole ABI suite (about 15 minutes here)
#
# As scripts/tsan.sh does for ThreadSanitizer: std is built with the instrumentation from
# Debian's rust-src of this rustc (scripts/rust-src.sh; -Zbuild-std under RUSTC_BOOTSTRAP=1, set
# for these cargo calls only), and so are every FMU library and the tests (target/msan). MSan
# needs every byte's producer instrumented: the C logger the header bindings (fmi-sys) compile is
# built by clang with -fsanitize=memory (Debian's clang; scripts/bootstrap.sh --for test). The
# executables export the runtime (--export-dynamic) and the dlopen'ed libraries take it from them.
#
# First a canary: an importer that hands an FMU uninitialized input values must be reported, with
# the use inside the FMU's library, so that a clean run means the instrumentation was there. Then
# ABI suites over every registered FMU, with halt_on_error: any report fails the script. MSan
# makes the suite about 3x slower than ASan does, so the test command runs the suites of QUICK
# (life cycle, misuse of every function, the regressions, exact steps, logging, FMI 3.0 misuse:
# about half a minute); MSAN_FULL=1 runs all of them. Left out of the full run, as under TSan:
# the valgrind tests and the two long FMI 3.0 shadow fuzzers (ASan and the fuzz targets run
# them); the ME shadow fuzzer runs 2 000 iterations.
set -euo pipefail
cd "$(dirname "$0")/.."
TARGET=x86_64-unknown-linux-gnu
read -r -a PACKAGES <<< "$(cargo run --quiet -p fmu-pack -- --list-packages)"
read -r -a FMUS <<< "$(cargo run --quiet -p fmu-pack -- --list-identifiers)"
command -v clang >/dev/null || { echo "[msan] clang is missing (scripts/bootstrap.sh --for test installs it)" >&2; exit 1; }
export CARGO_TARGET_DIR="$PWD/target/msan"
LIB_DIR="$CARGO_TARGET_DIR/$TARGET/debug"

bash scripts/rust-src.sh
export RUSTC_BOOTSTRAP=1
export RUSTFLAGS="-Zsanitizer=memory -Cforce-frame-pointers=yes -Clink-arg=-Wl,--export-dynamic"
export CC=clang CFLAGS="-fsanitize=memory"
BUILD_STD=(-Zbuild-std)
QUICK=(--test lifecycle --test misuse --test regressions --test exact_steps --test logger --test fmi3_misuse)
SKIP=(--skip leak_nothing_under_valgrind --skip leaks_nothing_under_valgrind
    --skip random_call_sequences_follow_the_shadow_state_machine --skip the_fmi2_edition_shadows_the_fmi3_values_bit_for_bit)
echo "[msan] building the FMU libraries, std and the tests with MemorySanitizer (target/msan)"
cargo build --quiet "${BUILD_STD[@]}" --target "$TARGET" "${PACKAGES[@]}"
if [ "${MSAN_FULL:-0}" = 1 ]; then
    cargo test --no-run --quiet --tests "${BUILD_STD[@]}" --target "$TARGET" -p abi-tests
else
    cargo test --no-run --quiet "${BUILD_STD[@]}" --target "$TARGET" -p abi-tests "${QUICK[@]}"
fi
for fmu in "${FMUS[@]}"; do
    lib="$LIB_DIR/lib$fmu.so"
    nm -D --undefined-only "$lib" | grep ' __msan_param_tls$' >/dev/null \
        || { echo "[msan] $lib is not instrumented" >&2; exit 1; }
done

export FMU_LIB_DIR="$LIB_DIR"
echo "[msan] the canary: an FMU's read of uninitialized inputs must be reported"
canary="$(mktemp)"
if MSAN_OPTIONS="halt_on_error=1" cargo test --quiet "${BUILD_STD[@]}" --target "$TARGET" -p abi-tests --test misuse \
    -- --ignored --exact msan_sees_an_fmu_read_uninitialized_inputs >"$canary" 2>&1; then
    cat "$canary" >&2
    echo "[msan] FAILED: the uninitialized inputs passed unreported: the instrumentation is not working" >&2
    exit 1
fi
grep -q 'WARNING: MemorySanitizer: use-of-uninitialized-value' "$canary" && grep -q 'Instance<FlexibleJointPlant::model::Plant>' "$canary" \
    || { cat "$canary" >&2; echo "[msan] FAILED: the canary failed, but not with an MSan report in the FMU" >&2; exit 1; }
rm -f "$canary"
echo "[msan] the canary's read was reported, inside the FMU's library"

if [ "${MSAN_FULL:-0}" = 1 ]; then
    echo "[msan] the ABI suite under MemorySanitizer, every FMU (the valgrind tests and the long shadow fuzzers skipped)"
    MSAN_OPTIONS="halt_on_error=1" ME_FUZZ_ITERATIONS=2000 \
        cargo test --quiet --tests "${BUILD_STD[@]}" --target "$TARGET" -p abi-tests -- "${SKIP[@]}"
else
    echo "[msan] ${QUICK[*]} under MemorySanitizer, every FMU (MSAN_FULL=1: the whole suite)"
    MSAN_OPTIONS="halt_on_error=1" cargo test --quiet "${BUILD_STD[@]}" --target "$TARGET" -p abi-tests "${QUICK[@]}"
fi
echo "[msan] clean: no MemorySanitizer report"
