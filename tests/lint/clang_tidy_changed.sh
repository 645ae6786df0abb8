#!/usr/bin/env bash
# clang-tidy (.clang-tidy) on the C++ files changed since a base commit, or on all of them.
#
#   tests/lint/clang_tidy_changed.sh BUILD_DIR BASE    the files changed since the commit BASE
#   tests/lint/clang_tidy_changed.sh BUILD_DIR --all   every file (make lint-all: ~30 min on 2 cores)
#
# The files changed since BASE (committed or not) are checked, and for a changed header the
# source file of the same name beside it. When BASE is empty or not in this checkout's history
# (a shallow clone), nothing can be called changed: clang-tidy is skipped with a notice, and
# `make lint-all` is the way to check everything. Only files the build's
# compile_commands.json knows are checked (the fuzz targets have their own build). Exit 1 on
# any finding, with the findings on stdout.
set -euo pipefail
build="${1:?usage: clang_tidy_changed.sh BUILD_DIR BASE|--all}"
base="${2:-}"
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
[ -f "$build/compile_commands.json" ] || { echo "lint: no $build/compile_commands.json: build first" >&2; exit 2; }

known() { grep -o '"file": *"[^"]*"' "$build/compile_commands.json" | sed 's/.*"file": *"//; s/"$//' | sed "s|^$PWD/||" | sort -u; }

if [ "$base" = "--all" ]; then
  changed=$(git ls-files '*.cpp' '*.hpp' 2>/dev/null ||
    find inference logging offline robot schemas server storage tests -path '*/node_modules' -prune -o \( -name '*.cpp' -o -name '*.hpp' \) -print)
  scope="all"
elif [ -n "$base" ] && git cat-file -e "$base^{commit}" >/dev/null 2>&1; then
  changed=$(git diff --name-only --diff-filter=d "$base" -- '*.cpp' '*.hpp'; git ls-files --others --exclude-standard -- '*.cpp' '*.hpp')
  scope="changed since ${base:0:12}"
else
  echo "lint: clang-tidy skipped: the base commit '${base:-}' (.lint-base) is not in this checkout's history; make lint-all checks every file"
  exit 0
fi
candidates=$(for f in $changed; do
  case "$f" in
    *.hpp) if [ -f "${f%.hpp}.cpp" ]; then echo "${f%.hpp}.cpp"; fi ;;
    *) echo "$f" ;;
  esac
done | sort -u)
files=$(comm -12 <(echo "$candidates") <(known))
if [ -z "$files" ]; then
  echo "lint: clang-tidy ($scope): no source files to check"
  exit 0
fi
n=$(echo "$files" | wc -l)
echo "lint: clang-tidy ($scope) on $n files"
out=$(mktemp)
trap 'rm -f "$out"' EXIT
# run-clang-tidy runs one clang-tidy per file on every core.
run-clang-tidy -p "$build" -j "$(nproc)" -quiet $(echo "$files" | sed "s|^|$PWD/|") >"$out" 2>&1 || true
findings=$(sed 's/\x1b\[[0-9;]*m//g' "$out" | grep -E '^[^ ]+:[0-9]+:[0-9]+: (warning|error):' | sort -u || true)
if [ -n "$findings" ]; then
  echo "$findings"
  echo "lint: clang-tidy: $(echo "$findings" | wc -l) findings"
  exit 1
fi
echo "lint: clang-tidy: clean"
