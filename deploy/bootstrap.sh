#!/usr/bin/env bash
# Installs the Debian packages molecube-evo builds with (only the missing ones),
# then configures and builds the project into build/.
#
# Idempotent: a second run installs nothing and rebuilds only what changed.
# Usage: deploy/bootstrap.sh [--no-build] [--build-type Release|Debug|RelWithDebInfo]
#        [--with-cluster-tests] (also Slurm, munge, nftables and sshd, for the cluster tests)
#        [--with-fuzzing] (also clang and its libFuzzer runtime, for tests/fuzz)
#        [--developer] (also clang-format, clang-tidy and ctags: tools/check-format.sh,
#        tools/clang-tidy.sh, tools/longest.py; .ci/run checks the format)
set -euo pipefail

root_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="${MOLECUBE_BUILD_DIR:-$root_dir/build}"
build_type=Release
do_build=1
with_slurm=0
with_fuzzing=0
with_developer=0

usage() {
  sed -n '2,10p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
}

while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) do_build=0 ;;
    --with-cluster-tests) with_slurm=1 ;;
    --with-fuzzing) with_fuzzing=1 ;;
    --developer) with_developer=1 ;;
    --build-type) build_type="${2:?--build-type needs a value}"; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "bootstrap: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

# What the build, the tests and the benchmarks need, all from Debian 12.
packages=(
  build-essential cmake ninja-build pkg-config
  libbullet-dev libeigen3-dev
  libprotobuf-dev protobuf-compiler
  libzmq3-dev cppzmq-dev
  libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  libsqlite3-dev libxxhash-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-zmq          # the integration tests (Debian's /usr/bin/python3)
  sqlite3 gnuplot-nox          # querying run.db by hand; the report's figures
  freeglut3-dev libgl-dev libpng-dev  # the viewer: window, text, OpenGL, PNG frames
  xvfb xauth libgl1-mesa-dri   # headless rendering and the viewer's tests
  imagemagick                  # molecube-view --gif
)

if [ "$with_slurm" = 1 ]; then
  packages+=(slurmctld slurmd slurm-client munge nftables iproute2 openssh-server openssh-client)
fi
if [ "$with_developer" = 1 ]; then
  packages+=(clang-format clang-tidy universal-ctags)
fi
if [ "$with_fuzzing" = 1 ]; then
  packages+=(clang libclang-rt-14-dev)
fi

missing=()
for pkg in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [ "$status" = "install ok installed" ] || missing+=("$pkg")
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing missing packages: ${missing[*]}"
  if [ "$(id -u)" -eq 0 ]; then
    sudo_cmd=()
  elif command -v sudo >/dev/null 2>&1; then
    sudo_cmd=(sudo)
  else
    echo "bootstrap: cannot install ${missing[*]}: not root and no sudo." >&2
    echo "bootstrap: ask an administrator to run: apt-get install ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  if ! "${sudo_cmd[@]}" apt-get update -q; then
    echo "bootstrap: 'apt-get update' failed: is Debian's package archive reachable?" >&2
    exit 1
  fi
  if ! "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"; then
    echo "bootstrap: 'apt-get install ${missing[*]}' failed (see above)." >&2
    exit 1
  fi
else
  echo "bootstrap: all ${#packages[@]} packages already installed"
fi

[ "$do_build" -eq 1 ] || exit 0

jobs=$(nproc 2>/dev/null || echo 2)
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S "$root_dir" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="$build_type"
fi
cmake --build "$build_dir" --parallel "$jobs"
echo "bootstrap: built into $build_dir (executables in $build_dir/bin)"
