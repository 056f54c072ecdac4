#!/usr/bin/env bash
# A Debian 13 (trixie) root with wine ≥ 10, for running the Windows x64 builds of the ABI tests
# on this Linux machine (scripts/cross-test.sh). Debian 12's wine 8 cannot load a DLL whose Rust
# std imports bcryptprimitives.dll (ProcessPrng, Windows 10 and later); trixie's wine can. The
# root is made with debootstrap from Debian's archive and entered with chroot, so the host's
# own packages stay as they are.
#
#   scripts/wine-root.sh ensure          make the root once (about 5 min and 1 GB the first time;
#                                        a stamp makes later calls instant)
#   scripts/wine-root.sh run DIR CMD...  run CMD inside the root with DIR (the workspace) bind-
#                                        mounted at the same path, so that a path compiled into
#                                        a test executable is valid inside; /proc, /dev and /tmp
#                                        are mounted for wine and unmounted afterwards
#
# Root only (debootstrap, chroot and mount need it; through sudo otherwise). The root lives in the machine's cache,
# outside the repository: $FLEXJOINT_CACHE/trixie-wine (default /var/cache/flexjoint).
set -euo pipefail

log() { printf '[wine-root] %s\n' "$*" >&2; }
die() { printf '[wine-root] ERROR: %s\n' "$*" >&2; exit 1; }

if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null 2>&1 || die "needs root (debootstrap, chroot, mount), and there is no sudo"
    exec sudo --preserve-env=FLEXJOINT_CACHE bash "${BASH_SOURCE[0]}" "$@"
fi
ROOT="${FLEXJOINT_CACHE:-/var/cache/flexjoint}/trixie-wine"
STAMP="$ROOT/.flexjoint-wine-root"
SUITE=trixie
# Bumped when the root's contents change, so that an older root is made again.
RECIPE="1: $SUITE minbase + wine wine64 (no recommends)"

ensure() {
    if [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$RECIPE" ]; then
        return 0
    fi
    command -v debootstrap >/dev/null 2>&1 || die "debootstrap is missing (scripts/bootstrap.sh --for test installs it)"
    log "making a Debian $SUITE root with wine in $ROOT (once)"
    rm -rf "$ROOT.partial"
    mkdir -p "$(dirname "$ROOT")"
    debootstrap --variant=minbase --keyring=/usr/share/keyrings/debian-archive-keyring.gpg \
        "$SUITE" "$ROOT.partial" http://deb.debian.org/debian >"$ROOT.log" 2>&1 \
        || { tail -n 20 "$ROOT.log" >&2; die "debootstrap failed (log: $ROOT.log)"; }
    with_mounts "$ROOT.partial" "" /bin/sh -c '
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -qq && apt-get install -y -qq --no-install-recommends wine wine64 >/dev/null
        apt-get clean
        rm -rf /var/lib/apt/lists/*
    ' >>"$ROOT.log" 2>&1 || { tail -n 20 "$ROOT.log" >&2; die "installing wine in the root failed (log: $ROOT.log)"; }
    # A first wineboot makes the prefix, so that each test run does not.
    with_mounts "$ROOT.partial" "" /usr/bin/env WINEDEBUG=-all WINEDLLOVERRIDES="mscoree,mshtml=" \
        /usr/bin/wine wineboot --init >>"$ROOT.log" 2>&1 || die "wineboot failed (log: $ROOT.log)"
    rm -rf "$ROOT"
    mv "$ROOT.partial" "$ROOT"
    echo "$RECIPE" > "$STAMP"
    log "ready: $(chroot "$ROOT" /usr/bin/wine --version 2>/dev/null || echo 'wine')"
}

# with_mounts ROOT DIR CMD...: CMD in the chroot ROOT, with DIR (if not empty) bind-mounted at
# its own path; every mount made here is undone on the way out, whatever CMD does.
with_mounts() {
    local root="$1" dir="$2"
    shift 2
    local mounted=()
    # shellcheck disable=SC2317  # called through the trap
    cleanup() {
        local i
        for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do umount -l "${mounted[i]}" 2>/dev/null || true; done
    }
    trap cleanup EXIT
    mount_at() { mkdir -p "$2" && mount "${@:3}" "$1" "$2" && mounted+=("$2"); }
    mount_at proc "$root/proc" -t proc
    mount_at /dev "$root/dev" --rbind
    mount_at tmpfs "$root/tmp" -t tmpfs
    cp /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null || true
    if [ -n "$dir" ]; then
        mount_at "$dir" "$root$dir" --bind
    fi
    local status=0
    chroot "$root" "$@" || status=$?
    cleanup
    trap - EXIT
    return "$status"
}

case "${1:-}" in
    ensure) ensure ;;
    run)
        [ $# -ge 3 ] || die "usage: scripts/wine-root.sh run DIR CMD..."
        ensure
        dir="$(cd "$2" && pwd -P)"
        shift 2
        with_mounts "$ROOT" "$dir" "$@"
        ;;
    *) sed -n '2,16p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2 ;;
esac
