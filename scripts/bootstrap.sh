#!/usr/bin/env bash
# The one place that installs what the project needs from outside the repository: system
# packages (Debian/Ubuntu, through apt-get), the standard library's source for the cross builds
# (scripts/rust-src.sh) and the Debian 13 root with wine (scripts/wine-root.sh). Called by
# scripts/run.sh and scripts/test.sh; the Python packages, zig and cargo-zigbuild go into the
# repository's .venv and .tools/ (scripts/setup-venv.sh, scripts/build-fmus.sh).
#
#   scripts/bootstrap.sh --for run        what the main job needs: python3-venv (for .venv), if
#                                         `python3 -m venv` cannot work; mingw-w64 (gcc-mingw-w64-
#                                         x86-64-posix, the Windows x64 linker) and rust-src of
#                                         this rustc, for building every platform's binaries
#   scripts/bootstrap.sh --for test       that, and what the tests need: libclang-dev (bindgen, for
#                                         the layout test against the FMI headers, tests/abi
#                                         headers.rs), valgrind (tests/abi leaks.rs, the
#                                         memcheck session of tests/python/test_native_engine.py),
#                                         libtbb12 (Ecos, the SSP engine of ecospy, in
#                                         tests/python/test_ssp_tools.py), and for the ABI suite on
#                                         the other platforms (scripts/cross-test.sh): the aarch64
#                                         cross gcc and glibc, qemu-user-static, debootstrap and
#                                         the wine root made with it (about 2 GB, once per machine),
#                                         and clang (the C parts of the MemorySanitizer run,
#                                         scripts/msan.sh)
#   scripts/bootstrap.sh --for sanitize   that, and llvm (llvm-symbolizer, for readable ASan
#                                         reports; scripts/sanitize.sh)
#
# Idempotent: each package is checked first and only the missing ones are installed, so a
# prepared machine costs a few dpkg queries; rust-src and the wine root keep a stamp. Not root:
# through sudo if there is one; otherwise it names the packages to install and fails.
# Environment: PYTHON=/path/to/python3 (default python3), as for scripts/setup-venv.sh.
set -euo pipefail

usage() { sed -n '2,25p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die() { printf '[bootstrap] %s\n' "$*" >&2; exit 1; }

purpose=
while [ $# -gt 0 ]; do
    case "$1" in
        --for) purpose="${2:-}"; shift $(( $# > 1 ? 2 : 1 )) ;;
        --for=*) purpose="${1#--for=}"; shift ;;
        -h | --help) usage; exit 0 ;;
        *) usage >&2; exit 2 ;;
    esac
done
case "$purpose" in
    run | test | sanitize) ;;
    *) echo "[bootstrap] usage: scripts/bootstrap.sh --for run|test|sanitize" >&2; exit 2 ;;
esac

installed() { dpkg -s "$1" >/dev/null 2>&1; }

missing=()
# Debian splits venv and ensurepip out of python3 (python3-venv).
"${PYTHON:-python3}" -c 'import ensurepip, venv' >/dev/null 2>&1 || missing+=(python3-venv)
# The Windows x64 linker; its -posix flavour, whose C runtime links statically (build-fmus.sh).
command -v x86_64-w64-mingw32-gcc-posix >/dev/null 2>&1 || missing+=(gcc-mingw-w64-x86-64-posix)
command -v dpkg-deb >/dev/null 2>&1 || missing+=(dpkg)
if [ "$purpose" != run ]; then
    installed libclang-dev || missing+=(libclang-dev)
    command -v valgrind >/dev/null 2>&1 || missing+=(valgrind)
    installed libtbb12 || missing+=(libtbb12)
    # MemorySanitizer needs the C the tests compile instrumented too (scripts/msan.sh).
    command -v clang >/dev/null 2>&1 || missing+=(clang)
    # The ABI suite for aarch64 (linker, headers for bindgen, the glibc qemu runs it with) and
    # under wine (the Debian 13 root is made by debootstrap); objdump for the binaries' tests.
    command -v aarch64-linux-gnu-gcc >/dev/null 2>&1 || missing+=(gcc-aarch64-linux-gnu)
    installed libc6-dev-arm64-cross || missing+=(libc6-dev-arm64-cross)
    command -v qemu-aarch64-static >/dev/null 2>&1 || missing+=(qemu-user-static)
    command -v debootstrap >/dev/null 2>&1 || missing+=(debootstrap)
    command -v objdump >/dev/null 2>&1 || missing+=(binutils)
fi
if [ "$purpose" = sanitize ]; then
    command -v llvm-symbolizer >/dev/null 2>&1 || missing+=(llvm)
fi

# What is not a package: the std source of this rustc (for -Zbuild-std) and the wine root.
after_packages() {
    bash "$(dirname "${BASH_SOURCE[0]}")/rust-src.sh"
    if [ "$purpose" != run ]; then
        bash "$(dirname "${BASH_SOURCE[0]}")/wine-root.sh" ensure
    fi
}

if [ ${#missing[@]} -eq 0 ]; then
    echo "[bootstrap] system packages for '$purpose': all present"
    after_packages
    exit 0
fi
command -v apt-get >/dev/null 2>&1 || die "missing ${missing[*]}: install them with this system's package manager"
sudo=()
if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null 2>&1 || die "missing ${missing[*]}: run 'apt-get install ${missing[*]}' as root"
    sudo=(sudo)
fi
echo "[bootstrap] installing ${missing[*]} (for '$purpose')"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq >/dev/null
"${sudo[@]}" apt-get install -y -qq "${missing[@]}" >/dev/null
after_packages
