#!/usr/bin/env bash
# tests/lint/clang_tidy_changed.sh must never read as clean what clang-tidy did not check: run on a
# small tree of its own (one source file in its compile_commands.json) with stand-ins for
# run-clang-tidy that find something, crash, check nothing or are missing, and on checkouts
# that lack its base commit (a full clone, a shallow one, an exported tree). Needs git only.
#
#   tests/lint/clang_tidy_changed_test.sh
set -uo pipefail
script="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/clang_tidy_changed.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export GIT_CEILING_DIRECTORIES="$tmp" GIT_CONFIG_NOSYSTEM=1 HOME="$tmp"
git_() { git -c user.name=lint-test -c user.email=lint-test@localhost -c init.defaultBranch=main "$@"; }
failures=0

# A tree: the script, inference/a.cpp (known to the build) and inference/b.cpp (not).
tree="$tmp/tree"
mkdir -p "$tree/tests/lint" "$tree/inference" "$tree/build" "$tmp/bin"
cp "$script" "$tree/tests/lint/"
echo 'int a();' >"$tree/inference/a.cpp"
echo 'int b();' >"$tree/inference/b.cpp"
printf '[{"directory": "%s/build", "command": "c++ -c %s/inference/a.cpp", "file": "%s/inference/a.cpp"}]\n' \
  "$tree" "$tree" "$tree" >"$tree/build/compile_commands.json"

# Stand-ins for run-clang-tidy: each prints, as it does, a command line per file it checks
# (the files are its arguments ending in .cpp), then what clang-tidy would have said.
stand_in() {  # NAME EXIT BODY: BODY runs once per file, with $f set
  cat >"$tmp/bin/$1" <<EOF
#!/usr/bin/env bash
for f in "\$@"; do
  case "\$f" in *.cpp) echo "clang-tidy-14 --use-color -p=build -quiet \$f"; $3 ;; esac
done
exit $2
EOF
  chmod +x "$tmp/bin/$1"
}
stand_in clean 0 ':'
stand_in finding 0 'echo "$f:1:5: warning: a finding [bugprone-x]"'
stand_in compile-error 1 'echo "$f:1:1: error: unknown type name [clang-diagnostic-error]"'
stand_in crash 1 'echo "$f: terminated by signal 11" >&2'
printf '#!/usr/bin/env bash\nexit 0\n' >"$tmp/bin/silent"
printf '#!/usr/bin/env bash\necho "Unable to run clang-tidy." >&2\nexit 1\n' >"$tmp/bin/no-tidy"
chmod +x "$tmp/bin/silent" "$tmp/bin/no-tidy"

# expect WHAT CODE PATTERN DIR RUN_CLANG_TIDY BASE: the script in DIR exits CODE and says PATTERN.
expect() {
  local what=$1 code=$2 pattern=$3 dir=$4 run=$5 base=$6 got out
  out=$(cd "$dir" && RUN_CLANG_TIDY="$run" CLANG_TIDY="${CLANG_TIDY_STAND_IN:-/bin/true}" \
    tests/lint/clang_tidy_changed.sh build "$base" 2>&1)
  got=$?
  if [ "$got" -eq "$code" ] && grep -qE -- "$pattern" <<<"$out"; then
    echo "ok: $what (exit $got)"
  else
    echo "FAILED: $what: exit $got, wanted $code and /$pattern/; it said:"
    sed 's/^/    /' <<<"$out"
    failures=$((failures + 1))
  fi
}

b="$tmp/bin"
expect "clean" 0 "clean \(1 files checked\)" "$tree" "$b/clean" --all
expect "a finding fails" 1 "a\.cpp:1:5: warning" "$tree" "$b/finding" --all
expect "a compiler error fails" 1 "clang-diagnostic-error" "$tree" "$b/compile-error" --all
expect "a crash fails" 2 "failed \(exit 1\) without a finding" "$tree" "$b/crash" --all
expect "clang-tidy that cannot run fails" 2 "without a finding" "$tree" "$b/no-tidy" --all
expect "a run that checked nothing fails" 2 "did not check 1 of the 1 files" "$tree" "$b/silent" --all
expect "run-clang-tidy missing fails" 2 "not found" "$tree" "$tmp/bin/absent" --all
CLANG_TIDY_STAND_IN="$tmp/bin/absent-tidy" expect "clang-tidy missing fails" 2 "absent-tidy not found" "$tree" "$b/clean" --all

# An exported tree (no .git): nothing can be called unchanged, so every file is checked.
expect "an exported tree checks every file" 0 "no git history here.*every file" "$tree" "$b/clean" 0123456789abcdef0123456789abcdef01234567

# A full clone: the files changed since a base it has; a base it lacks, or none, is an error.
(cd "$tree" && git_ init -q && git_ add -A && git_ commit -qm one && echo 'int a2();' >>inference/a.cpp &&
  git_ commit -qam two)
first=$(git -C "$tree" rev-parse HEAD~1)
expect "changed since a known base" 0 "changed since ${first:0:12}\) on 1 files" "$tree" "$b/clean" "$first"
expect "a finding in a changed file fails" 1 "warning: a finding" "$tree" "$b/finding" "$first"
expect "nothing changed since HEAD" 0 "no source files to check" "$tree" "$b/finding" HEAD
expect "a base not in a full clone fails" 2 "not a commit of this checkout" "$tree" "$b/clean" 0123456789abcdef0123456789abcdef01234567
expect "no base in a full clone fails" 2 "not a commit of this checkout" "$tree" "$b/clean" ""

# A shallow clone without the base: every file.
git_ clone -q --depth 1 "file://$tree" "$tmp/shallow"
mkdir -p "$tmp/shallow/build" && sed "s|$tree|$tmp/shallow|g" "$tree/build/compile_commands.json" >"$tmp/shallow/build/compile_commands.json"
expect "a shallow clone without the base checks every file" 0 "shallow clone.*every file" "$tmp/shallow" "$b/clean" "$first"

if [ "$failures" -gt 0 ]; then
  echo "clang_tidy_changed.sh: $failures cases failed"
  exit 1
fi
echo "clang_tidy_changed.sh: every case as expected"
