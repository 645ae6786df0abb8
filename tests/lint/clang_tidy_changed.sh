#!/usr/bin/env bash
# clang-tidy (.clang-tidy) on the C++ files changed since a base commit, or on all of them.
#
#   tests/lint/clang_tidy_changed.sh BUILD_DIR [BASE]
#
# BASE: a commit; the files changed since it (committed or not) are checked, and for a changed
# header the source file of the same name beside it. Without BASE, or when BASE is not in this
# checkout's history (a shallow clone), every source file is checked. Only files the build's
# compile_commands.json knows are checked (the fuzz targets have their own build). Exit 1 on
# any finding, with the findings on stdout.
set -euo pipefail
build="${1:?usage: clang_tidy_changed.sh BUILD_DIR [BASE]}"
base="${2:-}"
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
[ -f "$build/compile_commands.json" ] || { echo "lint: no $build/compile_commands.json: build first" >&2; exit 2; }

known() { grep -o '"file": *"[^"]*"' "$build/compile_commands.json" | sed 's/.*"file": *"//; s/"$//' | sed "s|^$PWD/||" | sort -u; }

if [ -n "$base" ] && git cat-file -e "$base^{commit}" 2>/dev/null; then
  changed=$(git diff --name-only --diff-filter=d "$base" -- '*.cpp' '*.hpp'; git ls-files --others --exclude-standard -- '*.cpp' '*.hpp')
  scope="changed since ${base:0:12}"
else
  [ -n "$base" ] && echo "lint: base $base is not in this checkout's history: checking every file"
  changed=$(git ls-files '*.cpp' '*.hpp')
  scope="all"
fi
candidates=$(for f in $changed; do
  case "$f" in
    *.hpp) [ -f "${f%.hpp}.cpp" ] && echo "${f%.hpp}.cpp" ;;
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
