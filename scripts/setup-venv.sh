#!/usr/bin/env bash
# Create (or reuse) the project's Python virtual environment at <repo>/.venv, install the
# pinned packages from <repo>/requirements.txt, then the project's own package (flexjoint,
# declared in pyproject.toml) editable, so that edits of python/flexjoint take effect at once.
#
# Idempotent: a stamp file inside .venv records hashes of requirements.txt and pyproject.toml
# (and the interpreter version); when it matches, nothing is reinstalled.
#
# Environment overrides:
#   PYTHON=/path/to/python3   interpreter used to create the venv (default: python3)
#   VENV_DIR=/path/to/venv    location of the venv (default: <repo>/.venv)
#   FORCE=1                   reinstall even when the stamp matches
set -euo pipefail

REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV_DIR="${VENV_DIR:-$REPO_ROOT/.venv}"
REQ_FILE="$REPO_ROOT/requirements.txt"
PYPROJECT="$REPO_ROOT/pyproject.toml"
PYTHON="${PYTHON:-python3}"
STAMP="$VENV_DIR/.requirements.stamp"

log() { printf '[setup-venv] %s\n' "$*"; }
die() { printf '[setup-venv] ERROR: %s\n' "$*" >&2; exit 1; }

[ -f "$REQ_FILE" ] || die "missing $REQ_FILE"
[ -f "$PYPROJECT" ] || die "missing $PYPROJECT"
command -v "$PYTHON" >/dev/null 2>&1 || die "'$PYTHON' not found (install python3, e.g. apt-get install python3 python3-venv)"

py_version="$("$PYTHON" -c 'import sys; print("%d.%d" % sys.version_info[:2])')"
case "$py_version" in
    3.1[1-4]) ;;
    *) die "Python $py_version is not supported (need 3.11 .. 3.14, required by libcosimpy)" ;;
esac

hash_file() {
    if command -v sha256sum >/dev/null 2>&1; then
        sha256sum "$1" | cut -d' ' -f1
    else
        "$PYTHON" -c 'import hashlib,sys; print(hashlib.sha256(open(sys.argv[1],"rb").read()).hexdigest())' "$1"
    fi
}
want_stamp="$(hash_file "$REQ_FILE") $(hash_file "$PYPROJECT") python-$py_version"

# The project's package, editable: pip records it (pip show flexjoint), and the venv imports it
# from this checkout. --no-deps: its dependencies are requirements.txt's; --no-build-isolation:
# the pinned setuptools from requirements.txt builds it, nothing is fetched for the build.
install_project_package() {
    local site
    site="$("$VENV_DIR/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
    rm -f "$site/flexjoint-project.pth"  # how earlier versions of this script made it importable
    "$VENV_DIR/bin/python" -m pip install --quiet --no-deps --no-build-isolation -e "$REPO_ROOT"
}

# Whether the venv imports flexjoint from this checkout (find_spec does not run the package).
project_package_is_here() {
    local origin
    origin="$("$VENV_DIR/bin/python" -c 'import importlib.util as u; s = u.find_spec("flexjoint"); print(s.origin if s else "")' 2>/dev/null)" || return 1
    [ "$origin" = "$REPO_ROOT/python/flexjoint/__init__.py" ]
}

# A venv is usable only if its interpreter runs.
if [ -x "$VENV_DIR/bin/python" ] && ! "$VENV_DIR/bin/python" -c 'import sys' >/dev/null 2>&1; then
    log "existing venv at $VENV_DIR is broken; recreating"
    rm -rf "$VENV_DIR"
fi

if [ "${FORCE:-0}" != "1" ] && [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$want_stamp" ]; then
    # The stamp cannot see a checkout that moved, or a package uninstalled by hand.
    if ! project_package_is_here; then
        log "reinstalling the project package (editable) from $REPO_ROOT"
        install_project_package
    fi
    log "up to date ($VENV_DIR, requirements and pyproject.toml unchanged)"
    exit 0
fi

if [ ! -x "$VENV_DIR/bin/python" ]; then
    log "creating venv at $VENV_DIR with $("$PYTHON" --version 2>&1)"
    if ! "$PYTHON" -m venv "$VENV_DIR"; then
        rm -rf "$VENV_DIR"
        die "python3 -m venv failed (on Debian: apt-get install python3-venv)"
    fi
fi

rm -f "$STAMP"
export PIP_DISABLE_PIP_VERSION_CHECK=1
log "installing requirements (this can take a few minutes on a fresh machine)"
"$VENV_DIR/bin/python" -m pip install --quiet -r "$REQ_FILE"
"$VENV_DIR/bin/python" -m pip check >/dev/null || log "warning: 'pip check' reports dependency issues"

# Smoke test of the tools the tests rely on.
"$VENV_DIR/bin/python" -c 'import fmpy, numpy, scipy, matplotlib, pytest, libcosimpy, fmu_manipulation_toolbox' \
    || die "installed packages fail to import"
[ -x "$VENV_DIR/bin/fmutool" ] || die "fmutool not found in $VENV_DIR/bin"

log "installing the project package (editable)"
install_project_package
project_package_is_here || die "flexjoint does not import from $REPO_ROOT/python after pip install -e"
printf '%s\n' "$want_stamp" > "$STAMP"
log "done: $("$VENV_DIR/bin/python" -c 'import fmpy, numpy, scipy; print("fmpy", fmpy.__version__, "numpy", numpy.__version__, "scipy", scipy.__version__)')"
