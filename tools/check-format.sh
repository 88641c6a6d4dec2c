#!/usr/bin/env bash
# Checks that every C++ source file in the repository is formatted by
# .clang-format (clang-format 14, Debian 12's). .ci/run runs it; to fix:
#   tools/check-format.sh --fix
# Usage: tools/check-format.sh [--fix]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
case "${1:-}" in
  --fix) mode=(-i) ;;
  "") mode=(--dry-run --Werror) ;;
  -h|--help) sed -n '2,5p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "check-format: unknown argument '$1' (see --help)" >&2; exit 2 ;;
esac
if ! command -v clang-format >/dev/null; then
  echo "check-format: clang-format is missing: deploy/bootstrap.sh --developer installs it" >&2
  exit 2
fi
mapfile -t files < <(git ls-files '*.cc' '*.h')
if clang-format "${mode[@]}" "${files[@]}"; then
  echo "check-format: ${#files[@]} files checked against .clang-format"
else
  echo "check-format: the files above differ from .clang-format; tools/check-format.sh --fix formats them" >&2
  exit 1
fi
