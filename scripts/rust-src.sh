#!/usr/bin/env bash
# Puts the standard library's source of the machine's exact rustc into its sysroot
# ($(rustc --print sysroot)/lib/rustlib/src/rust/{library,Cargo.lock}), so that the stable
# toolchain builds std for another target with `RUSTC_BOOTSTRAP=1 cargo build -Zbuild-std`
# (scripts/build-fmus.sh: Windows x64 and aarch64 Linux; no rustup target can be fetched here).
#
# The source comes from Debian's archive, which carries it as the package `rust-src` for many
# rustc versions: the version is read from `rustc --version` and looked up in a private apt
# index (cache below), over the suites that carry recent rustc builds; the .deb is checked by
# apt against Debian's archive keyring and unpacked with dpkg-deb. Nothing of the host's apt
# configuration changes.
#
# Idempotent: a stamp in the sysroot names the version installed; a second call is a file read.
# Environment: FLEXJOINT_CACHE (default /var/cache/flexjoint, or ~/.cache/flexjoint when not root).
set -euo pipefail

log() { printf '[rust-src] %s\n' "$*" >&2; }
die() { printf '[rust-src] ERROR: %s\n' "$*" >&2; exit 1; }

sysroot="$(rustc --print sysroot)"
version="$(rustc --version | awk '{print $2}')"   # e.g. 1.95.0
dest="$sysroot/lib/rustlib/src/rust"
stamp="$dest/.flexjoint-rust-src"
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$version" ] && [ -f "$dest/library/Cargo.lock" ]; then
    exit 0
fi
if [ -d "$dest/library/std" ] && [ ! -f "$stamp" ]; then
    # rustup's own rust-src component (or one put there by hand): use it as it is.
    [ -f "$dest/library/Cargo.lock" ] || die "$dest/library has no Cargo.lock"
    exit 0
fi

if [ "$(id -u)" -eq 0 ]; then default_cache=/var/cache/flexjoint; else default_cache="$HOME/.cache/flexjoint"; fi
cache="${FLEXJOINT_CACHE:-$default_cache}/apt-rust-src"
mkdir -p "$cache/lists/partial" "$cache/archives/partial" "$cache/etc/preferences.d"
# The suites whose rustc builds are new enough for a current toolchain (backports, testing, unstable).
cat > "$cache/etc/sources.list" <<'EOF'
deb [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] http://deb.debian.org/debian trixie-backports main
deb [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] http://deb.debian.org/debian forky main
deb [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] http://deb.debian.org/debian sid main
EOF
apt_opts=(
    -o "Dir::Etc::SourceList=$cache/etc/sources.list"
    -o "Dir::Etc::SourceParts=-"
    -o "Dir::Etc::Preferences=$cache/etc/preferences"
    -o "Dir::Etc::PreferencesParts=$cache/etc/preferences.d"
    -o "Dir::State::Lists=$cache/lists"
    -o "Dir::State::Status=/dev/null"
    -o "Dir::Cache=$cache"
    -o "APT::Architecture=amd64"
    -o "Debug::NoLocking=1"
    -o "APT::Sandbox::User=root"
)
log "looking up rust-src for rustc $version in Debian's archive"
apt-get "${apt_opts[@]}" update -qq >/dev/null 2>"$cache/update.log" || { cat "$cache/update.log" >&2; die "apt-get update failed"; }
# Debian versions look like 1.95.0+dfsg1-2~bpo13+1: take the newest whose upstream part is ours.
deb_version="$(apt-cache "${apt_opts[@]}" madison rust-src | awk -F'|' '{gsub(/ /,"",$2); print $2}' \
    | grep -E "^${version//./\\.}(\+|-)" | head -n 1 || true)"
[ -n "$deb_version" ] || die "Debian's archive has no rust-src for rustc $version (apt-cache madison rust-src lists: $(apt-cache "${apt_opts[@]}" madison rust-src | awk -F'|' '{print $2}' | tr -d ' ' | tr '\n' ' '))"
log "downloading rust-src $deb_version"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
(cd "$work" && apt-get "${apt_opts[@]}" download -qq "rust-src=$deb_version" >/dev/null)
deb="$(ls "$work"/rust-src_*.deb)"
dpkg-deb -x "$deb" "$work/root"
src="$work/root/usr/lib/rustlib/src/rust"
[ -f "$src/library/Cargo.lock" ] && [ -d "$src/library/std" ] || die "$deb has no library/ with a Cargo.lock under /usr/lib/rustlib/src/rust"
rm -rf "$dest"
mkdir -p "$dest"
# library/ is all that -Zbuild-std reads (with the lock file beside it; the package's
# compiler/ and src/ trees are the rustc sources, not needed).
cp -a "$src/library" "$dest/"
if [ -f "$src/Cargo.lock" ]; then cp "$src/Cargo.lock" "$dest/"; else cp "$src/library/Cargo.lock" "$dest/"; fi
echo "$version" > "$stamp"
log "installed the std source of rustc $version into $dest"
