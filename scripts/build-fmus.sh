#!/usr/bin/env bash
# Builds the release libraries of every FMU crate for every platform and packages them:
#   dist/<Id>.fmu                FMI 2.0: binaries/linux64 (x86-64) and binaries/win64
#   dist/fmi3/<Id>.fmu           FMI 3.0: binaries/x86_64-linux, x86_64-windows, aarch64-linux
#   dist/linux-aarch64/<Id>.fmu  FMI 2.0 for aarch64 Linux hosts: binaries/linux64 holds the
#                                aarch64 library (FMI 2.0 names no aarch64 platform; fmpy and
#                                OpenModelica read linux64 on any 64-bit Linux), plus win64
# (tools/fmu-pack; one library serves both FMI editions); also builds the co-simulation loop
# library of the Python master (crates/cosim-loop) into dist/libcosim_loop.so, where
# python/flexjoint finds it, and the SSP packages dist/ssp/*.ssp.
#
# Linux libraries are linked against glibc 2.17's symbol versions (cargo-zigbuild with zig from
# PyPI), so that the FMUs load on the older Linux hosts that FMI tools run on (RHEL 8, Ubuntu
# 20.04, ...), not only on a glibc as new as the build machine's. The Windows DLLs are linked by
# mingw-w64 (Debian's gcc-mingw-w64-x86-64-posix) with its runtime libraries (libgcc, winpthreads)
# static and Windows' msvcrt.dll as the C library, so that they import system DLLs only. The cross builds need the standard library built for their target: its
# source comes from Debian's rust-src of this exact rustc (scripts/rust-src.sh), and the stable
# toolchain builds it with -Zbuild-std under RUSTC_BOOTSTRAP=1 (only for these cargo calls).
# The tools are installed on first use: zig into .venv (requirements.txt), cargo-zigbuild into
# .tools/, the linker and rust-src by scripts/bootstrap.sh --for run.
#
# FMU_HOST_ONLY=1 builds x86-64 Linux alone (a quick local build: the archives then lack the
# other platforms, and dist/linux-aarch64/ is removed). FMU_NATIVE_BUILD=1 also builds with
# the host's linker (the binaries then need the host's glibc).
set -euo pipefail
cd "$(dirname "$0")/.."
GLIBC=2.17
ZIGBUILD_VERSION=0.24.1
TARGET=x86_64-unknown-linux-gnu
WIN_TARGET=x86_64-pc-windows-gnu
ARM_TARGET=aarch64-unknown-linux-gnu
WIN_LINKER=x86_64-w64-mingw32-gcc-posix
BUILD_STD=(-Zbuild-std=std,panic_unwind)

# The FMU crates are discovered from their manifests ([package.metadata.fmu]): no list here.
read -r -a FMU_PACKAGES <<< "$(cargo run --quiet -p fmu-pack -- --list-packages)"
PACKAGES=("${FMU_PACKAGES[@]}" -p cosim-loop)

if [ "${FMU_NATIVE_BUILD:-0}" = "1" ]; then
    FMU_HOST_ONLY=1
fi
if [ "${FMU_NATIVE_BUILD:-0}" != "1" ]; then
    bash scripts/setup-venv.sh >&2
    if ! .tools/bin/cargo-zigbuild --version 2>/dev/null | grep -q "$ZIGBUILD_VERSION"; then
        echo "[build-fmus] installing cargo-zigbuild $ZIGBUILD_VERSION into .tools/ (once)" >&2
        cargo install --quiet --locked --root .tools --version "$ZIGBUILD_VERSION" cargo-zigbuild
    fi
fi
zigbuild() { PATH="$PWD/.tools/bin:$PWD/.venv/bin:$PATH" cargo zigbuild "$@"; }
seconds() { echo "$(( $(date +%s) - $1 )) s"; }

started=$(date +%s)
if [ "${FMU_NATIVE_BUILD:-0}" = "1" ]; then
    cargo build --release --quiet "${PACKAGES[@]}"
    LIB_DIR=target/release
else
    zigbuild --release --quiet --target "$TARGET.$GLIBC" "${PACKAGES[@]}"
    LIB_DIR=target/$TARGET/release
fi
echo "[build-fmus] x86-64 Linux ($(seconds "$started"))" >&2
PACK=(--lib-dir "$LIB_DIR")
if [ "${FMU_HOST_ONLY:-0}" != "1" ]; then
    command -v "$WIN_LINKER" >/dev/null 2>&1 \
        || { echo "[build-fmus] $WIN_LINKER is missing: run scripts/bootstrap.sh --for run" >&2; exit 1; }
    bash scripts/rust-src.sh
    started=$(date +%s)
    RUSTC_BOOTSTRAP=1 CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER="$WIN_LINKER" \
        cargo build --release --quiet "${BUILD_STD[@]}" --target "$WIN_TARGET" "${FMU_PACKAGES[@]}"
    echo "[build-fmus] Windows x64 ($(seconds "$started"))" >&2
    started=$(date +%s)
    RUSTC_BOOTSTRAP=1 zigbuild --release --quiet "${BUILD_STD[@]}" --target "$ARM_TARGET.$GLIBC" "${FMU_PACKAGES[@]}"
    echo "[build-fmus] aarch64 Linux ($(seconds "$started"))" >&2
    PACK+=(--win64 "target/$WIN_TARGET/release" --aarch64 "target/$ARM_TARGET/release")
fi
cargo run --release --quiet -p fmu-pack -- "${PACK[@]}" --all
# Copied to a temporary name and renamed: a process that has the old library loaded keeps it.
cp "$LIB_DIR/libcosim_loop.so" dist/.libcosim_loop.so.tmp
mv -f dist/.libcosim_loop.so.tmp dist/libcosim_loop.so
echo "[build-fmus] dist/libcosim_loop.so (the Python master's native loop)" >&2
[ -x .venv/bin/python ] || bash scripts/setup-venv.sh >&2; .venv/bin/python scripts/ssp-pack.py  # dist/ssp/*.ssp (docs/ssp.md)
