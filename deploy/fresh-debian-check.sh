#!/usr/bin/env bash
# Runs the README's two commands on a fresh Debian 12, as a new user would: makes a Debian 12
# root with mmdebstrap (--variant=apt: nothing but apt and its essentials), copies the committed
# checkout in, and runs `make test` and then `make run` (for long enough to answer its health
# endpoint) inside a chroot with /proc, /dev and /sys bound. Too slow for `make test` (it builds
# everything from nothing): run it before resolving work that touches the toolchain, the web
# tooling or deploy/, and record its result and duration in RELIABILITY.md.
#
#   deploy/fresh-debian-check.sh [--root DIR] [--keep] [--rev REV]
#
#   --root DIR  where to make the Debian root (default /var/tmp/situate-fresh-debian); it is
#               removed first, and afterwards unless --keep
#   --rev REV   the commit to check (default HEAD): what `git archive` gives, as CI's clean
#               checkout would
#   --keep      leave the root in place (to look around: chroot DIR /bin/bash)
#
# Needs root, mmdebstrap (Debian's package of that name; installed when missing) and the network
# to Debian's archive and the npm registry. The host's extra CA certificates
# (/usr/local/share/ca-certificates) are copied in, so that a machine behind an intercepting
# proxy reaches both registries as the host does. Exit 0 when both commands worked; the log is
# DIR.log (kept either way).
set -euo pipefail

root=/var/tmp/situate-fresh-debian
rev=HEAD
keep=0
while [ $# -gt 0 ]; do
  case "$1" in
    --root) root="$2"; shift 2 ;;
    --rev) rev="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "fresh-debian-check: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ "$(id -u)" -eq 0 ] || { echo "fresh-debian-check: needs root (mmdebstrap and chroot)" >&2; exit 2; }
case "$root" in /|/usr|/usr/*|/etc|/etc/*|/home|/root) echo "fresh-debian-check: refusing --root $root" >&2; exit 2 ;; esac

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
log="$root.log"
: > "$log"
say() { printf '[fresh-debian %s] %s\n' "$(date -u +%H:%M:%S)" "$*" | tee -a "$log"; }
started=$(date +%s)

mounted=()
cleanup() {
  local i
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do umount -l "${mounted[$i]}" 2>/dev/null || true; done
  if [ "$keep" -eq 0 ] && [ -d "$root" ]; then rm -rf --one-file-system "$root"; fi
}
trap cleanup EXIT

if ! command -v mmdebstrap >/dev/null 2>&1; then
  say "installing mmdebstrap"
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends mmdebstrap >>"$log" 2>&1
fi

rm -rf --one-file-system "$root"
say "mmdebstrap --variant=apt bookworm $root"
# make: the README's commands are make targets, so a new user installs it first (as it says).
mmdebstrap --variant=apt --include=ca-certificates,make bookworm "$root" \
  "deb http://deb.debian.org/debian bookworm main" \
  "deb http://deb.debian.org/debian bookworm-updates main" \
  "deb http://deb.debian.org/debian-security bookworm-security main" >>"$log" 2>&1

cp /etc/resolv.conf "$root/etc/resolv.conf"
if compgen -G "/usr/local/share/ca-certificates/*.crt" >/dev/null; then
  cp /usr/local/share/ca-certificates/*.crt "$root/usr/local/share/ca-certificates/"
  chroot "$root" update-ca-certificates >>"$log" 2>&1
fi

say "copying $rev of $repo into /root/situate"
mkdir -p "$root/root/situate"
git -C "$repo" archive "$rev" | tar -x -C "$root/root/situate"

for m in proc sys dev dev/pts; do
  mount --bind "/$m" "$root/$m"
  mounted+=("$root/$m")
done
mkdir -p "$root/dev/shm" "$root/run"
mount -t tmpfs tmpfs "$root/run" && mounted+=("$root/run")

in_root() {
  # A login-like environment: nothing of the host's but the CA bundle Node.js should trust.
  chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    TERM=dumb LANG=C.UTF-8 NODE_EXTRA_CA_CERTS=/etc/ssl/certs/ca-certificates.crt \
    /bin/bash -c "cd /root/situate && $1"
}

say "make test (inside)"
t0=$(date +%s)
if ! in_root "make test" >>"$log" 2>&1; then
  say "FAILED: make test after $(( $(date +%s) - t0 )) s; the log: $log"
  tail -40 "$log"
  exit 1
fi
say "make test: passed in $(( $(date +%s) - t0 )) s"
node_version=$(in_root "node --version")
say "node inside: $node_version"

say "make run (inside), until /api/v1/health answers"
t0=$(date +%s)
in_root "exec make run PORT=18765" >>"$log" 2>&1 &
run_pid=$!
healthy=0
for _ in $(seq 1 120); do
  if in_root "exec 3<>/dev/tcp/127.0.0.1/18765 && printf 'GET /api/v1/health HTTP/1.0\r\n\r\n' >&3 && grep -q ' 200 ' <&3" 2>/dev/null; then
    healthy=1
    break
  fi
  kill -0 "$run_pid" 2>/dev/null || break
  sleep 1
done
pkill -INT -f 'situate-server.*--port 18765' 2>/dev/null || true
wait "$run_pid" 2>/dev/null || true
if [ "$healthy" -ne 1 ]; then
  say "FAILED: make run never answered /api/v1/health; the log: $log"
  exit 1
fi
say "make run: healthy after $(( $(date +%s) - t0 )) s"
say "both commands worked on a fresh Debian 12 in $(( $(date +%s) - started )) s in all"
