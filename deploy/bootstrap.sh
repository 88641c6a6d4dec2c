#!/usr/bin/env bash
# Installs the Debian packages molecube-evo builds with (only the missing ones),
# then configures and builds the project into build/.
#
# Idempotent: a second run installs nothing and rebuilds only what changed.
# Usage: deploy/bootstrap.sh [--no-build] [--build-type Release|Debug|RelWithDebInfo]
#        [--with-cluster-tests] (also Slurm, munge, nftables and sshd, for the cluster tests,
#        and podman, runc and debootstrap, for the container tests)
#        [--with-fuzzing] (also clang and its libFuzzer runtime, for tests/fuzz)
#        [--developer] (also clang-format, clang-tidy, clang and ctags: tools/check-format.sh,
#        tools/clang-tidy.sh, tools/thread-safety.sh, tools/longest.py; .ci/run runs them)
#        [--headless] (master, worker and molecube-sim only: no viewer, no tests, fewer packages)
#        [--package] (after the build, the Debian packages into build/packages: cpack)
#        [--runtime] (only the runtime libraries the programs need, no compiler; never builds:
#        a host or image that runs the .deb or binaries built elsewhere)
set -euo pipefail

root_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="${MOLECUBE_BUILD_DIR:-$root_dir/build}"
build_type=Release
do_build=1
with_slurm=0
with_fuzzing=0
with_developer=0
headless=0
package=0
runtime_only=0

usage() {
  sed -n '2,15p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
}

while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) do_build=0 ;;
    --with-cluster-tests) with_slurm=1 ;;
    --with-fuzzing) with_fuzzing=1 ;;
    --developer) with_developer=1 ;;
    --headless) headless=1 ;;
    --package) package=1 ;;
    --runtime) runtime_only=1; do_build=0 ;;
    --build-type) build_type="${2:?--build-type needs a value}"; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "bootstrap: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

# What the build needs, all from Debian 12 (the packages' Depends are
# computed by dpkg-shlibdeps, in build-essential, with file).
packages=(
  build-essential cmake ninja-build pkg-config file
  libbullet-dev libeigen3-dev
  libprotobuf-dev protobuf-compiler
  libzmq3-dev cppzmq-dev
  libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  libsqlite3-dev libxxhash-dev
  libcpp-httplib-dev           # the dashboard's HTTP server
  libjs-chart.js libjs-three   # the dashboard page's chart and 3D replay, served by the master
  gnuplot-nox                  # the report's figures
  libmujoco-dev                # the MUJOCO representation (docs/cross-engine.md)
)
if [ "$headless" = 0 ]; then
  packages+=(
    libgtest-dev libgmock-dev libbenchmark-dev
    python3 python3-zmq          # the integration tests (Debian's /usr/bin/python3)
    python3-dev pybind11-dev     # the Python package (build/python/molecube)
    python3-numpy python3-pandas python3-pytest  # what it returns, and its tests
    jupyter-nbconvert python3-ipykernel python3-matplotlib  # its example notebooks, run by the tests
    sqlite3                      # querying run.db by hand
    libmujoco-samples            # mujoco-testspeed, mujoco-simulate: an exported MJCF in MuJoCo's own tools
    liburdfdom-dev liburdfdom-tools libsdformat-dev  # ... and URDF and SDF with their own parsers, check_urdf
    freeglut3-dev libgl-dev libpng-dev  # the viewer: window, text, OpenGL, PNG frames
    xvfb xauth libgl1-mesa-dri   # headless rendering and the viewer's tests
    imagemagick fonts-dejavu-core  # molecube-view --gif; report --images' contact sheet
    chromium                     # the dashboard's browser test (tests/browser, playwright-core)
  )
  command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)
fi
# What master, worker and molecube-sim load at run time: the libraries the
# molecube-evo package's Depends name (test_packages.py checks that they agree).
if [ "$runtime_only" = 1 ]; then
  packages=(libbullet3.24 libprotobuf32 libzmq5 libspdlog1.10 libfmt9 libsqlite3-0 libxxhash0
            libcpp-httplib0.11 libjs-chart.js libjs-three gnuplot-nox libmujoco2.2.2)
fi

if [ "$with_slurm" = 1 ]; then
  packages+=(slurmctld slurmd slurm-client munge nftables iproute2 openssh-server openssh-client)
  packages+=(podman runc debootstrap netavark aardvark-dns iptables catatonit python3-yaml)
fi
if [ "$with_developer" = 1 ]; then
  packages+=(clang-format clang-tidy clang universal-ctags)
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

# The browser test's driver, from the npm registry, as package-lock.json pins it.
browser_tests="$root_dir/tests/browser"
if [ "$headless" = 0 ] && [ "$runtime_only" = 0 ] &&
   [ ! "$browser_tests/node_modules/.package-lock.json" -nt "$browser_tests/package-lock.json" ]; then
  echo "bootstrap: installing the browser test's playwright-core (npm ci in tests/browser)"
  if ! (cd "$browser_tests" && npm ci --no-audit --no-fund --loglevel=error); then
    echo "bootstrap: 'npm ci' in tests/browser failed: is the npm registry reachable?" >&2
    exit 1
  fi
fi

[ "$do_build" -eq 1 ] || exit 0

jobs=$(nproc 2>/dev/null || echo 2)
viewer=$([ "$headless" = 1 ] && echo OFF || echo ON)
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S "$root_dir" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="$build_type" -DMOLECUBE_VIEWER="$viewer"
elif ! grep -q "^MOLECUBE_VIEWER:BOOL=$viewer\$" "$build_dir/CMakeCache.txt"; then
  cmake "$build_dir" -DMOLECUBE_VIEWER="$viewer"
fi
cmake --build "$build_dir" --parallel "$jobs"
echo "bootstrap: built into $build_dir (executables in $build_dir/bin)"
# The Python package (docs/python.md): Debian's python3 finds the build
# tree's through a .pth file in /usr/local's dist-packages, as an editable
# install would: written as root, or with sudo as the packages were. A
# package installed into /usr/local comes before it; the build tree's comes
# before a python3-molecube .deb's (/usr/lib).
if [ -d "$build_dir/python/molecube" ]; then
  python_dir=$(cd "$build_dir/python" && pwd)
  site=/usr/local/lib/$(/usr/bin/python3 -c 'import sys; print(f"python{sys.version_info[0]}.{sys.version_info[1]}")')/dist-packages
  pth="$site/molecube-evo-build.pth"
  if [ "$(id -u)" -eq 0 ]; then
    write_pth=(sh -c 'mkdir -p "$1" && echo "$2" > "$3"' sh "$site" "$python_dir" "$pth")
  else
    write_pth=(sudo -n sh -c 'mkdir -p "$1" && echo "$2" > "$3"' sh "$site" "$python_dir" "$pth")
  fi
  if [ "$(cat "$pth" 2>/dev/null)" = "$python_dir" ] || "${write_pth[@]}" 2>/dev/null; then
    echo "bootstrap: /usr/bin/python3 imports molecube from $python_dir ($pth)"
  else
    echo "bootstrap: the Python package is in $python_dir: PYTHONPATH=$python_dir /usr/bin/python3" \
      "(or run the bootstrap as root once to point /usr/bin/python3 at it)"
  fi
fi
if [ "$package" = 1 ]; then
  cpack --config "$build_dir/CPackConfig.cmake" -B "$build_dir/packages"
  rm -rf "$build_dir/packages/_CPack_Packages"
  echo "bootstrap: Debian packages in $build_dir/packages:" "$(cd "$build_dir/packages" && ls ./*.deb)"
fi
