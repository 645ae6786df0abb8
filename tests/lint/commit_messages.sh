#!/usr/bin/env bash
# The commit messages since BASE in docs/architecture.md's shape: a subject of at most 72
# characters, then a blank line before any body. `git log --oneline` is the first thing the
# next engineer reads.
#
#   tests/lint/commit_messages.sh BASE    the commits after BASE up to HEAD (merges left out)
#
# BASE is the last commit before the habit was written down (710eb8a). In a shallow clone that
# does not reach it, every commit the clone has is checked. Exit 1 on any message out of
# shape, each listed with its hash.
set -euo pipefail
base="${1:?usage: commit_messages.sh BASE}"
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
git rev-parse --git-dir >/dev/null 2>&1 || { echo "lint: commit messages: not a git checkout, nothing to check"; exit 0; }
if git cat-file -e "$base^{commit}" 2>/dev/null; then
  range="$base..HEAD"
else
  range="HEAD"
  echo "lint: commit messages: $base is not in this clone's history; checking every commit it has"
fi
bad=0
count=0
while read -r hash; do
  count=$((count + 1))
  subject=$(git log -1 --format=%s "$hash")
  second=$(git log -1 --format=%B "$hash" | sed -n 2p)
  if [ "${#subject}" -gt 72 ]; then
    echo "lint: ${hash:0:10}: subject of ${#subject} characters (at most 72): $subject"
    bad=1
  fi
  if [ -n "$second" ]; then
    echo "lint: ${hash:0:10}: no blank line after the subject: $subject"
    bad=1
  fi
done < <(git rev-list --no-merges "$range")
[ "$bad" -eq 0 ] && echo "lint: $count commit messages since ${base:0:12} in shape"
exit "$bad"
