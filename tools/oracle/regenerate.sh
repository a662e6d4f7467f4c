#!/usr/bin/env bash
# Regenerates the OpenSim reference files under tests/reference/ that are cheap to make.
#   --check : afterwards compare with the committed files (numerically, see compare_reference.py)
#             and fail on drift. Without it the files are just rewritten (to commit them).
# Each cheap script is listed in tools/oracle/cheap.txt (one per line, run from the repo root).
set -euo pipefail
cd "$(dirname "$0")/../.."
py="${HANDSIM_PYTHON:-python3}"
check=0
[ "${1:-}" = "--check" ] && check=1
if [ $check = 1 ]; then
  if [ -n "$(git status --porcelain -- tests/reference)" ]; then
    echo "error: tests/reference has uncommitted changes; commit or clean them before --check" >&2
    exit 1
  fi
  snapshot=$(mktemp -d)
  cp -a tests/reference "$snapshot/"
fi
while read -r script; do
  case "$script" in ''|'#'*) continue ;; esac
  echo "-- $script"
  start=$(date +%s)
  "$py" "$script"
  echo "   ($(( $(date +%s) - start )) s)"
done < tools/oracle/cheap.txt
if [ $check = 1 ]; then
  "$py" tools/oracle/compare_reference.py "$snapshot/reference" tests/reference
  rm -rf "$snapshot"
fi
