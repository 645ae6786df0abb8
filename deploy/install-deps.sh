#!/usr/bin/env bash
# Installs the Debian packages listed in deploy/packages.txt that are missing.
# Idempotent: when everything is there it only checks and exits. Needs root (or sudo) to install.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mapfile -t wanted < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' "$here/packages.txt" | grep -v '^$')

missing=()
for pkg in "${wanted[@]}"; do
  # Node.js and npm may come from elsewhere than Debian; a working binary is enough.
  case "$pkg" in
    nodejs) command -v node >/dev/null 2>&1 && continue ;;
    npm) command -v npm >/dev/null 2>&1 && continue ;;
  esac
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$pkg")
  fi
done

sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive

# promtool checks the /metrics exposition (tests/api/api_test.py). It comes from Debian's
# prometheus package, unpacked into .cache/promtool rather than installed: installing the
# package would start a Prometheus server on this machine.
promtool_dir="$here/../.cache/promtool"
fetch_promtool() {
  [ -x "$promtool_dir/usr/bin/promtool" ] && return 0
  local tmp
  tmp="$(mktemp -d)"
  chmod 755 "$tmp"
  if ! (cd "$tmp" && apt-get download -qq prometheus >/dev/null 2>&1); then
    $sudo apt-get update -qq
    (cd "$tmp" && apt-get download -qq prometheus >/dev/null 2>&1)
  fi
  mkdir -p "$promtool_dir"
  dpkg-deb -x "$tmp"/prometheus_*.deb "$promtool_dir"
  rm -rf "$tmp"
  echo "deps: promtool unpacked into .cache/promtool"
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#wanted[@]} packages present"
  fetch_promtool
  exit 0
fi

echo "deps: installing ${#missing[@]} missing packages: ${missing[*]}"
$sudo apt-get update -qq
# Boost 1.74 headers break under C++20 and conflict with 1.81: make room first.
if dpkg-query -W -f='${Status}' libboost1.74-dev 2>/dev/null | grep -q 'install ok installed'; then
  $sudo apt-get remove -y -qq libboost1.74-dev
fi
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fetch_promtool
echo "deps: done"
