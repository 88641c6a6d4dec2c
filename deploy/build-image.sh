#!/usr/bin/env bash
# Builds molecube-evo's runtime image (deploy/Containerfile) with podman or
# docker. When the engine has no debian:12 image and no registry gives one,
# makes it locally: debootstrap of Debian 12 (minbase) from the mirror apt
# uses here, trimmed like the official slim image, imported as debian:12.
#   deploy/build-image.sh [--engine podman|docker] [--tag NAME] [--base-only]
# Prints the image's size at the end. Needs root for debootstrap only.
# On hosts where podman's default ulimits or systemd cgroups fail, point
# CONTAINERS_CONF at a containers.conf that turns them off (docs/deploy.md).
set -euo pipefail
root_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
engine=""
tag=molecube-evo:latest
base_only=0

usage() { sed -n '2,9p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --engine) engine="${2:?--engine needs podman or docker}"; shift ;;
    --tag) tag="${2:?--tag needs a name}"; shift ;;
    --base-only) base_only=1 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "build-image: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
if [ -z "$engine" ]; then
  if command -v podman >/dev/null; then engine=podman
  elif command -v docker >/dev/null; then engine=docker
  else
    echo "build-image: neither podman nor docker is installed" \
         "(deploy/bootstrap.sh --with-cluster-tests installs podman)" >&2
    exit 1
  fi
fi
case "$engine" in podman|docker) ;; *) echo "build-image: --engine must be podman or docker, not '$engine'" >&2; exit 2 ;; esac

# The Debian mirror apt is configured with (deb822 sources or a one-line list).
debian_mirror() {
  local uri
  uri=$(grep -hs '^URIs:' /etc/apt/sources.list.d/*.sources | grep -v security | awk '{print $2; exit}')
  [ -n "$uri" ] || uri=$(grep -hs '^deb ' /etc/apt/sources.list | grep -v security | awk '{print $2; exit}')
  echo "${uri:-http://deb.debian.org/debian}"
}

make_base_image() {
  if ! command -v debootstrap >/dev/null; then
    echo "build-image: no debian:12 image and no registry; debootstrap is needed to make one" \
         "(apt-get install debootstrap)" >&2
    exit 1
  fi
  if [ "$(id -u)" -ne 0 ]; then
    echo "build-image: making the debian:12 base image with debootstrap needs root" >&2
    exit 1
  fi
  local rootfs mirror
  rootfs=$(mktemp -d /var/tmp/molecube-debian-12.XXXXXX)
  trap 'rm -rf "$rootfs"' EXIT
  mirror=$(debian_mirror)
  echo "build-image: debootstrap of Debian 12 from $mirror (about a minute)"
  debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >"$rootfs.log" 2>&1 || {
    echo "build-image: debootstrap failed; its log: $rootfs.log" >&2
    exit 1
  }
  rm -f "$rootfs.log"
  # The host's Debian sources (updates and security too), so that images get
  # the same library versions as the host: the same physics, bit for bit.
  if [ -f /etc/apt/sources.list.d/debian.sources ]; then
    cp /etc/apt/sources.list.d/debian.sources "$rootfs/etc/apt/sources.list.d/"
    rm -f "$rootfs/etc/apt/sources.list"
  fi
  # Trimmed as Debian's slim images are: no docs, man pages or locales now or
  # from later installs, no package lists or caches.
  cat >"$rootfs/etc/dpkg/dpkg.cfg.d/excludes" <<'EOF'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
EOF
  find "$rootfs/usr/share/doc" -mindepth 1 -not -name copyright -not -type d -delete
  rm -rf "$rootfs"/usr/share/{man,info}/* "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/*
  find "$rootfs/usr/share/locale" -mindepth 1 -maxdepth 1 -not -name locale.alias -exec rm -rf {} +
  # An imported image has no configuration: PATH and CMD as Debian's own.
  tar -C "$rootfs" -c . | "$engine" import \
    --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
    --change 'CMD ["bash"]' - debian:12 >/dev/null
  rm -rf "$rootfs"
  trap - EXIT
  echo "build-image: made debian:12 locally ($("$engine" image inspect --format '{{.Size}}' debian:12) bytes)"
}

if "$engine" image inspect debian:12 >/dev/null 2>&1; then
  echo "build-image: using the $engine image debian:12 already here"
elif timeout 60 "$engine" pull docker.io/library/debian:12 >/dev/null 2>&1; then
  echo "build-image: pulled debian:12"
else
  make_base_image
fi
[ "$base_only" = 0 ] || exit 0

echo "build-image: building $tag from deploy/Containerfile (the build stage compiles; minutes)"
"$engine" build --network host -f "$root_dir/deploy/Containerfile" -t "$tag" "$root_dir"
size=$("$engine" image inspect --format '{{.Size}}' "$tag")
echo "build-image: $tag is $((size / 1000000)) MB"
