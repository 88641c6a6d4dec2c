#!/usr/bin/env bash
# Compiles every translation unit of common/ master/ worker/ viewer/ and of
# the C++ tests (their fakes lock too) with
# clang and -Werror=thread-safety (syntax only: the analysis runs in the
# front end, so no object is written and nothing is linked). The shared
# state of the threaded parts says which mutex guards it (common/mutex.h);
# code that touches it without the lock does not pass. .ci/run runs it.
# Needs a build dir with compile_commands.json (CMake writes it; the
# generated protobuf headers must exist, so build first) and clang
# (deploy/bootstrap.sh --developer).
# Usage: tools/thread-safety.sh [--build-dir DIR] [FILE ...]   (default: every .cc file
#        that the build compiles)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build_dir=build
files=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir="${2:?--build-dir needs a value}"; shift ;;
    -h|--help) sed -n '2,10p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) files+=("$1") ;;
  esac
  shift
done
if ! command -v clang++ >/dev/null; then
  echo "thread-safety.sh: clang++ is missing: deploy/bootstrap.sh --developer installs it" >&2
  exit 2
fi
if [ ! -f "$build_dir/compile_commands.json" ]; then
  echo "thread-safety.sh: no $build_dir/compile_commands.json: configure and build first" >&2
  exit 2
fi
named=1
if [ ${#files[@]} -eq 0 ]; then
  named=0
  # Tracked and new files, as the working tree has them.
  mapfile -t files < <(git ls-files --cached --others --exclude-standard \
    'common/*.cc' 'master/*.cc' 'worker/*.cc' 'viewer/*.cc' 'tests/*.cc' | sort -u |
    while read -r f; do [ -f "$f" ] && echo "$f"; done)
fi
start=$SECONDS
# One clang command per file, from the build's own flags: the include dirs
# and definitions, without the GCC-only options and the output.
MOLECUBE_TS_NAMED=$named /usr/bin/python3 - "$build_dir/compile_commands.json" "$PWD" "${files[@]}" > "$build_dir/thread-safety.commands" <<'PY'
import json, os, shlex, sys
entries = json.load(open(sys.argv[1]))
root = sys.argv[2]
wanted = {os.path.join(root, f) for f in sys.argv[3:]}
by_file = {os.path.realpath(e["file"]): e for e in entries}
named = os.environ.get("MOLECUBE_TS_NAMED") == "1"
missing = sorted(f for f in wanted if os.path.realpath(f) not in by_file)
if missing and named:
    sys.exit("thread-safety.sh: not in compile_commands.json (configure again?): " + " ".join(missing))
for path in sorted(wanted):
    if os.path.realpath(path) not in by_file:
        continue  # not built in this build (the fuzz targets, say)
    e = by_file[os.path.realpath(path)]
    args = e["arguments"] if "arguments" in e else shlex.split(e["command"])
    kept, skip = [], False
    for a in args[1:]:
        if skip:
            skip = False
            continue
        if a in ("-o", "-MF", "-MT", "-MQ"):
            skip = True
            continue
        if a in ("-c", "-w") or a.startswith("-W") or a == e["file"] or a.startswith("-O"):
            continue
        kept.append(a)
    kept += ["-fsyntax-only", "-Wno-unknown-warning-option", "-Wthread-safety",
             "-Werror=thread-safety", e["file"]]
    print(shlex.join(["cd", e["directory"]]) + " && " + shlex.join(["clang++"] + kept))
PY
count=$(wc -l < "$build_dir/thread-safety.commands")
echo "thread-safety.sh: $count file(s)"
status=0
tr '\n' '\0' < "$build_dir/thread-safety.commands" |
  xargs -0 -P "$(nproc)" -I{} bash -c '{}' > "$build_dir/thread-safety.log" 2>&1 || status=$?
grep -E 'error: ' "$build_dir/thread-safety.log" | sort -u || true
echo "thread-safety.sh: $(grep -c 'error: ' "$build_dir/thread-safety.log" || true) error(s) in" \
  "$((SECONDS - start)) s (the log: $build_dir/thread-safety.log)"
exit "$status"
