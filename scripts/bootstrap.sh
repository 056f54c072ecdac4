#!/usr/bin/env bash
# The one place that installs system packages (Debian/Ubuntu, through apt-get). Called by
# scripts/run.sh and scripts/test.sh; everything else they need (Python packages, zig,
# cargo-zigbuild) goes into the repository's .venv and .tools/ (scripts/setup-venv.sh,
# scripts/build-fmus.sh).
#
#   scripts/bootstrap.sh --for run        what the main job needs: python3-venv (for .venv), if
#                                         `python3 -m venv` cannot work
#   scripts/bootstrap.sh --for test       that, and what the tests need: libclang-dev (bindgen, for
#                                         the layout test against the FMI headers, tests/abi
#                                         headers.rs), valgrind (tests/abi leaks.rs, the
#                                         memcheck session of tests/python/test_native_engine.py)
#                                         and libtbb12 (Ecos, the SSP engine of ecospy, in
#                                         tests/python/test_ssp_tools.py)
#   scripts/bootstrap.sh --for sanitize   that, and llvm (llvm-symbolizer, for readable ASan
#                                         reports; scripts/sanitize.sh)
#
# Idempotent: each package is checked first and only the missing ones are installed, so a
# prepared machine costs a few dpkg queries. Not root: through sudo if there is one; otherwise
# it names the packages to install and fails.
# Environment: PYTHON=/path/to/python3 (default python3), as for scripts/setup-venv.sh.
set -euo pipefail

usage() { sed -n '2,18p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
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
if [ "$purpose" != run ]; then
    installed libclang-dev || missing+=(libclang-dev)
    command -v valgrind >/dev/null 2>&1 || missing+=(valgrind)
    installed libtbb12 || missing+=(libtbb12)
fi
if [ "$purpose" = sanitize ]; then
    command -v llvm-symbolizer >/dev/null 2>&1 || missing+=(llvm)
fi

if [ ${#missing[@]} -eq 0 ]; then
    echo "[bootstrap] system packages for '$purpose': all present"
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
