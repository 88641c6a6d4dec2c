#!/usr/bin/env bash
# Runs clang-tidy (.clang-tidy's pinned checks, clang-tidy 14 as Debian 12
# ships it) on the project's sources; it fails when a check listed in
# WarningsAsErrors fires. .ci/run runs it with --all (about 12 minutes on 2
# cores). Needs a build dir with compile_commands.json (CMake writes it)
# and deploy/bootstrap.sh --developer (clang-tidy).
# Usage: tools/clang-tidy.sh [--build-dir DIR] [--all] [FILE ...]   (default: files
#        changed against origin/main, or every .cc file when there is none;
#        --all: every .cc file of common/ master/ worker/ viewer/)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build_dir=build
files=()
all=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir="${2:?--build-dir needs a value}"; shift ;;
    --all) all=1 ;;
    -h|--help) sed -n '2,9p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) files+=("$1") ;;
  esac
  shift
done
if ! command -v run-clang-tidy >/dev/null; then
  echo "clang-tidy.sh: clang-tidy is missing: deploy/bootstrap.sh --developer installs it" >&2
  exit 2
fi
if [ ! -f "$build_dir/compile_commands.json" ]; then
  echo "clang-tidy.sh: no $build_dir/compile_commands.json: configure a build first (deploy/bootstrap.sh)" >&2
  exit 2
fi
if [ ${#files[@]} -eq 0 ] && [ "$all" -eq 0 ]; then
  mapfile -t files < <(git diff --name-only origin/main -- '*.cc' 2>/dev/null || true)
fi
if [ ${#files[@]} -eq 0 ]; then
  mapfile -t files < <(git ls-files 'common/*.cc' 'master/*.cc' 'worker/*.cc' 'viewer/*.cc')
fi
echo "clang-tidy.sh: ${#files[@]} file(s)"
start=$SECONDS
status=0
run-clang-tidy -quiet -p "$build_dir" "${files[@]}" > "$build_dir/clang-tidy.log" 2>&1 || status=$?
# The findings (warnings and errors), without the per-file chatter.
grep -E '(warning|error): ' "$build_dir/clang-tidy.log" | sed 's/\x1b\[[0-9;]*m//g' | sort -u |
  tee "$build_dir/clang-tidy.findings" | grep -E 'error: ' || true
echo "clang-tidy.sh: $(grep -c 'warning: ' "$build_dir/clang-tidy.findings" || true) warning(s)," \
  "$(grep -c 'error: ' "$build_dir/clang-tidy.findings" || true) error(s) in $((SECONDS - start)) s" \
  "(all findings: $build_dir/clang-tidy.findings)"
exit "$status"
