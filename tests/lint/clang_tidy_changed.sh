#!/usr/bin/env bash
# clang-tidy (.clang-tidy) on the C++ files changed since a base commit, or on all of them.
#
#   tests/lint/clang_tidy_changed.sh BUILD_DIR BASE    the files changed since the commit BASE
#   tests/lint/clang_tidy_changed.sh BUILD_DIR --all   every file (make lint-all: ~18 min on 2 cores)
#
# The files changed since BASE (committed or not) are checked, and for a changed header the
# source file of the same name beside it. Only files the build's compile_commands.json knows
# are checked (the fuzz targets have their own build).
#
# Where nothing can be shown clean nothing is skipped: without git history to compare with (an
# exported tree, a shallow clone that lacks BASE) every file is checked, and the script says so.
# In a full clone a BASE that is empty or not one of its commits is an error (fix .lint-base or
# give LINT_BASE=COMMIT). Exit 1 on any finding, with the findings on stdout; exit 2 when
# clang-tidy cannot say: run-clang-tidy or clang-tidy missing, a run that fails without a
# finding (a crash), or a file it was given and did not check. RUN_CLANG_TIDY and CLANG_TIDY
# name the two programs (default: run-clang-tidy, clang-tidy).
set -euo pipefail
build="${1:?usage: clang_tidy_changed.sh BUILD_DIR BASE|--all}"
base="${2:-}"
run_tidy="${RUN_CLANG_TIDY:-run-clang-tidy}"
tidy="${CLANG_TIDY:-clang-tidy}"
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
fail() { echo "lint: $*" >&2; exit 2; }
[ -f "$build/compile_commands.json" ] || fail "no $build/compile_commands.json: build first"
command -v "$run_tidy" >/dev/null || fail "$run_tidy not found (Debian's clang-tidy): clang-tidy cannot run"
tidy_path=$(command -v "$tidy") || fail "$tidy not found (Debian's clang-tidy): clang-tidy cannot run"

known() { grep -o '"file": *"[^"]*"' "$build/compile_commands.json" | sed 's/.*"file": *"//; s/"$//' | sed "s|^$PWD/||" | sort -u; }
every_file() {
  git ls-files '*.cpp' '*.hpp' 2>/dev/null && return
  local d dirs=()
  for d in inference logging offline robot schemas server storage tests; do [ -d "$d" ] && dirs+=("$d"); done
  [ ${#dirs[@]} -eq 0 ] || find "${dirs[@]}" -path '*/node_modules' -prune -o \( -name '*.cpp' -o -name '*.hpp' \) -print
}

if [ "$base" = "--all" ]; then
  changed=$(every_file)
  scope="all"
elif [ -n "$base" ] && git cat-file -e "$base^{commit}" >/dev/null 2>&1; then
  changed=$(git diff --name-only --diff-filter=d "$base" -- '*.cpp' '*.hpp'; git ls-files --others --exclude-standard -- '*.cpp' '*.hpp')
  scope="changed since ${base:0:12}"
elif ! git rev-parse --git-dir >/dev/null 2>&1 || [ "$(git rev-parse --is-shallow-repository)" = true ]; then
  # No history to say what changed since the base: every file, as make lint-all.
  why=$(git rev-parse --git-dir >/dev/null 2>&1 && echo "a shallow clone without it" || echo "no git history here")
  echo "lint: the base commit '${base}' cannot be compared with ($why): clang-tidy on every file (about 18 minutes on 2 cores)"
  changed=$(every_file)
  scope="all, for want of the base"
else
  fail "the base commit '${base}' (.lint-base, or LINT_BASE) is not a commit of this checkout: fix .lint-base, give make lint LINT_BASE=COMMIT, or run make lint-all"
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
# run-clang-tidy runs one clang-tidy per file on every core; it exits non-zero when one of them
# does (a compiler error, which is a finding, or a crash, which is not).
status=0
"$run_tidy" -clang-tidy-binary "$tidy_path" -p "$build" -j "$(nproc)" -quiet $(echo "$files" | sed "s|^|$PWD/|") >"$out" 2>&1 || status=$?
plain=$(sed 's/\x1b\[[0-9;]*m//g' "$out")
findings=$(grep -E '^[^ ]+:[0-9]+:[0-9]+: (warning|error):' <<<"$plain" | sort -u || true)
if [ -n "$findings" ]; then
  echo "$findings"
  echo "lint: clang-tidy: $(echo "$findings" | wc -l) findings"
  exit 1
fi
if [ "$status" -ne 0 ]; then
  echo "$plain" | tail -40 >&2
  fail "clang-tidy failed (exit $status) without a finding: a crash, or a tool that cannot run (its output above)"
fi
# Each clang-tidy run begins with its command line, the file last: every file must have one.
ran=$(grep -E "^[^ ]*clang-tidy[^ ]* " <<<"$plain" | awk '{print $NF}' | sed "s|^$PWD/||" | sort -u || true)
missing=$(comm -23 <(echo "$files") <(echo "$ran"))
if [ -n "$missing" ]; then
  echo "$missing" | head -20 >&2
  fail "clang-tidy did not check $(echo "$missing" | wc -l) of the $n files (above)"
fi
echo "lint: clang-tidy: clean ($n files checked)"
