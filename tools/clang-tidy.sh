#!/usr/bin/env bash
# Runs clang-tidy (.clang-tidy's checks) on the project's sources, for a
# developer to run before committing; not part of CI, which would take
# too long on 2 cores. Needs a build dir with compile_commands.json (CMake
# writes it) and deploy/bootstrap.sh --developer (clang-tidy).
# Usage: tools/clang-tidy.sh [--build-dir DIR] [FILE ...]   (default: files changed
#        against origin/main, or every .cc file when there is none)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build_dir=build
files=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir="${2:?--build-dir needs a value}"; shift ;;
    -h|--help) sed -n '2,7p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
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
if [ ${#files[@]} -eq 0 ]; then
  mapfile -t files < <(git diff --name-only origin/main -- '*.cc' 2>/dev/null || true)
fi
if [ ${#files[@]} -eq 0 ]; then
  mapfile -t files < <(git ls-files 'common/*.cc' 'master/*.cc' 'worker/*.cc' 'viewer/*.cc')
fi
echo "clang-tidy.sh: ${#files[@]} file(s)"
run-clang-tidy -quiet -p "$build_dir" "${files[@]}"
