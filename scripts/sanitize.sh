#!/usr/bin/env bash
# Runs the ABI test suite under AddressSanitizer + LeakSanitizer (needs `cargo +nightly`).
#
# What it does:
#   1. builds the four FMU libraries (cdylibs) and the abi-tests crate with
#      `cargo +nightly ... -Zsanitizer=address` into target/asan (the normal build cache is left
#      alone). `--target` is given explicitly so that RUSTFLAGS reach only the target's code, not
#      build scripts and proc-macros (which rustc itself loads, uninstrumented).
#   2. links the test executables with `-Wl,--export-dynamic`: rustc puts the ASan runtime only
#      into executables, and the instrumented FMU libraries, dlopen'ed by the tests as an importer
#      would, find its `__asan_*`, `__sanitizer_*` and `__lsan_*` symbols there. (-Zexport-
#      executable-symbols does not export the runtime's symbols; the flag is harmless for the
#      cdylibs, whose exports rustc's version script fixes: this script checks them.)
#   3. runs every test of tests/abi against the instrumented libraries (FMU_LIB_DIR), plus the
#      unit tests of the framework and the model crates, with detect_leaks=1, and then the
#      leak_cycles program (300 full instance lives per FMU) under LeakSanitizer, in place of the
#      valgrind test, which it skips: valgrind cannot run an ASan binary (both replace malloc and
#      claim the shadow memory).
#
# What it does not cover:
#   - ThreadSanitizer: scripts/tsan.sh (the stable toolchain with an instrumented std, built from
#     Debian's rust-src; this machine's nightly has no rust-src). threads.rs runs here too, under ASan.
#   - MemorySanitizer: likewise needs an instrumented std: scripts/msan.sh. Miri is not installed.
#   - the Python tests and the packaged .fmu files (those use the release build, not this one).
#   - code reached only through other importers (fmpy, libcosim): see tests/python.
# Exit status: non-zero on any test failure or sanitizer report.
set -euo pipefail
cd "$(dirname "$0")/.."
TARGET=x86_64-unknown-linux-gnu
# The FMU crates and their identifiers, from their manifests ([package.metadata.fmu]).
read -r -a PACKAGES <<< "$(cargo run --quiet -p fmu-pack -- --list-packages)"
read -r -a FMUS <<< "$(cargo run --quiet -p fmu-pack -- --list-identifiers)"
export CARGO_TARGET_DIR="$PWD/target/asan"
LIB_DIR="$CARGO_TARGET_DIR/$TARGET/debug"

if ! cargo +nightly --version >/dev/null 2>&1; then
    echo "[sanitize] cargo +nightly is not available; -Zsanitizer needs a nightly toolchain" >&2
    exit 2
fi
# headers.rs runs bindgen (fmi-sys) at build time; llvm-symbolizer makes the reports readable.
bash scripts/bootstrap.sh --for sanitize

export RUSTFLAGS="-Zsanitizer=address -Cforce-frame-pointers=yes -Clink-arg=-Wl,--export-dynamic"
echo "[sanitize] building the FMU libraries and the tests with ASan (target/asan)"
cargo +nightly build --quiet --target "$TARGET" "${PACKAGES[@]}"
cargo +nightly test --no-run --quiet --target "$TARGET" -p abi-tests -p fmu-framework "${PACKAGES[@]}"

for fmu in "${FMUS[@]}"; do
    lib="$LIB_DIR/lib$fmu.so"
    # Instrumented (it calls into the runtime), and exporting nothing but the FMU's own symbols.
    nm -D --undefined-only "$lib" | grep ' __asan_report_load8$' >/dev/null \
        || { echo "[sanitize] $lib is not instrumented" >&2; exit 1; }
    if nm -D --defined-only "$lib" | grep -E ' (__asan|__lsan|__sanitizer)_' >/dev/null; then
        echo "[sanitize] $lib exports sanitizer symbols (it must take the executable's)" >&2
        exit 1
    fi
done

export FMU_LIB_DIR="$LIB_DIR"
# halt_on_error is ASan's default: the first report ends the test process with a failure.
export ASAN_OPTIONS="detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1"
export LSAN_OPTIONS="report_objects=1"
export RUST_BACKTRACE=1
echo "[sanitize] cargo test under ASan + LSan (the valgrind test skipped: valgrind cannot run ASan binaries)"
cargo +nightly test --quiet --target "$TARGET" -p abi-tests -p fmu-framework "${PACKAGES[@]}" \
    -- --skip leak_nothing_under_valgrind

echo "[sanitize] leak_cycles: 300 instance lives per FMU under LeakSanitizer"
"$LIB_DIR/leak_cycles" 300
echo "[sanitize] clean: no AddressSanitizer or LeakSanitizer report"
