#!/usr/bin/env bash
# Builds the release libraries of every FMU crate and packages them into dist/*.fmu (FMI 2.0) and
# dist/fmi3/*.fmu (FMI 3.0; the same library serves both editions); also builds
# the co-simulation loop library of the Python master (crates/cosim-loop) into
# dist/libcosim_loop.so, where python/flexjoint finds it.
#
# The libraries are linked against glibc 2.17's symbol versions (cargo-zigbuild with zig from
# PyPI), so that the FMUs load on the older Linux hosts that FMI tools run on (RHEL 8, Ubuntu
# 20.04, ...), not only on a glibc as new as the build machine's. The tools are installed on
# first use: zig into .venv (requirements.txt), cargo-zigbuild into .tools/.
# FMU_NATIVE_BUILD=1 builds with the host's linker instead (the binaries then need the host's glibc).
set -euo pipefail
cd "$(dirname "$0")/.."
GLIBC=2.17
ZIGBUILD_VERSION=0.24.1
TARGET=x86_64-unknown-linux-gnu

# The FMU crates are discovered from their manifests ([package.metadata.fmu]): no list here.
read -r -a PACKAGES <<< "$(cargo run --quiet -p fmu-pack -- --list-packages)"
PACKAGES+=(-p cosim-loop)

if [ "${FMU_NATIVE_BUILD:-0}" = "1" ]; then
    cargo build --release --quiet "${PACKAGES[@]}"
    LIB_DIR=target/release
else
    bash scripts/setup-venv.sh >&2
    if ! .tools/bin/cargo-zigbuild --version 2>/dev/null | grep -q "$ZIGBUILD_VERSION"; then
        echo "[build-fmus] installing cargo-zigbuild $ZIGBUILD_VERSION into .tools/ (once)" >&2
        cargo install --quiet --locked --root .tools --version "$ZIGBUILD_VERSION" cargo-zigbuild
    fi
    PATH="$PWD/.tools/bin:$PWD/.venv/bin:$PATH" \
        cargo zigbuild --release --quiet --target "$TARGET.$GLIBC" "${PACKAGES[@]}"
    LIB_DIR=target/$TARGET/release
fi
cargo run --release --quiet -p fmu-pack -- --lib-dir "$LIB_DIR" --all
# Copied to a temporary name and renamed: a process that has the old library loaded keeps it.
cp "$LIB_DIR/libcosim_loop.so" dist/.libcosim_loop.so.tmp
mv -f dist/.libcosim_loop.so.tmp dist/libcosim_loop.so
echo "[build-fmus] dist/libcosim_loop.so (the Python master's native loop)" >&2
[ -x .venv/bin/python ] || bash scripts/setup-venv.sh >&2; .venv/bin/python scripts/ssp-pack.py  # dist/ssp/*.ssp (docs/ssp.md)
