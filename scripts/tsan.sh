#!/usr/bin/env bash
# Runs the ABI test suite under ThreadSanitizer, with the standard library instrumented too.
#
# TSan needs every piece of code that touches shared memory instrumented, std included (an
# uninstrumented std's atomics and locks look like races). No rustup component can be fetched
# here, so std is built from source: Debian's rust-src of this exact rustc (scripts/rust-src.sh)
# with the machine's stable toolchain, `-Zbuild-std` and `-Zsanitizer=thread` under
# RUSTC_BOOTSTRAP=1 (set for these cargo calls only; the default build stays plain stable).
#
# What it does:
#   1. builds every registered FMU library and the tests of abi-tests, fmu-framework and the FMU
#      crates into target/tsan, instrumented, std with them. The test executables are linked with
#      -Wl,--export-dynamic: the TSan runtime is linked into executables only, and the dlopen'ed
#      FMU libraries take its __tsan_* symbols from there (this script checks that they do);
#   2. runs tests/abi/tests/stress.rs's deliberate data race and requires TSan's report, so that a
#      clean run below means the instrumentation works;
#   3. runs every test of those crates (threads.rs, stress.rs, the FMI 3.0 threads test, the
#      cross-process states, the registry under concurrent instantiate/free, the logger's
#      per-thread latest instance, and the single-threaded ones, which the test harness runs
#      on parallel threads) with halt_on_error=1: any report fails the script.
#
# Not run: the valgrind tests (valgrind cannot run a TSan binary), fifth_fmu.rs (it builds a
# workspace with cargo), and the FMI 3.0 shadow fuzzer with all but 2000 iterations of the
# Model Exchange one (single-threaded sequences: 8 min under TSan, 0 reports when last run in
# full; ASan runs them whole). MemorySanitizer runs the same way in scripts/msan.sh.
# Exit status: non-zero on any test failure or ThreadSanitizer report.
set -euo pipefail
cd "$(dirname "$0")/.."
TARGET=x86_64-unknown-linux-gnu
read -r -a PACKAGES <<< "$(cargo run --quiet -p fmu-pack -- --list-packages)"
read -r -a FMUS <<< "$(cargo run --quiet -p fmu-pack -- --list-identifiers)"
export CARGO_TARGET_DIR="$PWD/target/tsan"
LIB_DIR="$CARGO_TARGET_DIR/$TARGET/debug"

bash scripts/rust-src.sh
export RUSTC_BOOTSTRAP=1
export RUSTFLAGS="-Zsanitizer=thread -Cforce-frame-pointers=yes -Clink-arg=-Wl,--export-dynamic"
BUILD_STD=(-Zbuild-std)
echo "[tsan] building the FMU libraries, std and the tests with ThreadSanitizer (target/tsan)"
cargo build --quiet "${BUILD_STD[@]}" --target "$TARGET" "${PACKAGES[@]}"
cargo test --no-run --quiet --tests "${BUILD_STD[@]}" --target "$TARGET" -p abi-tests -p fmu-framework "${PACKAGES[@]}"
for fmu in "${FMUS[@]}"; do
    lib="$LIB_DIR/lib$fmu.so"
    nm -D --undefined-only "$lib" | grep ' __tsan_write8$' >/dev/null \
        || { echo "[tsan] $lib is not instrumented" >&2; exit 1; }
    if nm -D --defined-only "$lib" | grep -E ' __tsan_' >/dev/null; then
        echo "[tsan] $lib carries its own TSan runtime (it must take the executable's)" >&2
        exit 1
    fi
done

export FMU_LIB_DIR="$LIB_DIR"
export RUST_BACKTRACE=1
echo "[tsan] the canary: a deliberate data race must be reported"
canary="$(mktemp)"
if TSAN_OPTIONS="halt_on_error=1" cargo test --quiet "${BUILD_STD[@]}" --target "$TARGET" -p abi-tests --test stress \
    -- --ignored --exact tsan_detects_a_data_race >"$canary" 2>&1; then
    cat "$canary" >&2
    echo "[tsan] FAILED: the deliberate data race passed unreported: the instrumentation is not working" >&2
    exit 1
fi
grep -q 'WARNING: ThreadSanitizer: data race' "$canary" \
    || { cat "$canary" >&2; echo "[tsan] FAILED: the canary failed, but not with a TSan report" >&2; exit 1; }
rm -f "$canary"
echo "[tsan] the canary's race was reported"

# The FMI 3.0 shadow fuzzer and most of the Model Exchange one are left to the ASan run: they are
# single-threaded call sequences (8 min under TSan), which TSan has nothing to add to.
echo "[tsan] cargo test under ThreadSanitizer (the valgrind tests and the long shadow fuzzers skipped)"
TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1" ME_FUZZ_ITERATIONS=2000 \
    cargo test --quiet --tests "${BUILD_STD[@]}" --target "$TARGET" -p abi-tests -p fmu-framework "${PACKAGES[@]}" \
    -- --skip leak_nothing_under_valgrind --skip leaks_nothing_under_valgrind \
    --skip random_call_sequences_follow_the_shadow_state_machine --skip the_fmi2_edition_shadows_the_fmi3_values_bit_for_bit
echo "[tsan] clean: no ThreadSanitizer report"
