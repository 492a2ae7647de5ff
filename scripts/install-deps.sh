#!/usr/bin/env bash
# Installs the Debian (bookworm) packages purkinje builds and tests with. Idempotent:
# prints nothing when everything is present. --cross adds the aarch64 cross packages
# (toolchain/README.md says why yaml-cpp goes into build/sysroot-arm64 instead); --test the
# peers only the tests use: Fast DDS 2.9 and its type generator (the ROS 2 interop test), Slurm
# and munge (the one-node cluster of tests/slurm).
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  cmake ninja-build g++ pkg-config
  libeigen3-dev libsimbody-dev liburdfdom-dev liburdfdom-headers-dev
  libyaml-cpp-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox
  cyclonedds-dev cyclonedds-tools
  openssl
  clang libclang-rt-14-dev
)
cross=0
for arg in "$@"; do
  case "$arg" in
    --cross) cross=1 ;;
    --test) packages+=(libfastrtps-dev fastddsgen slurmctld slurmd slurm-client munge) ;;
    -h|--help) echo "usage: $0 [--cross] [--test]"; exit 0 ;;
    *) echo "install-deps: unknown option '$arg' (expected --cross or --test)" >&2; exit 2 ;;
  esac
done
if [ "$cross" = 1 ]; then
  # idlc stays the host's (cyclonedds-tools); libstdc++6:arm64 is what qemu -L / loads.
  packages+=(g++-aarch64-linux-gnu qemu-user-static
    libstdc++6:arm64 cyclonedds-dev:arm64 libgtest-dev:arm64 libgmock-dev:arm64)
fi

need_root() {
  [ "$(id -u)" -eq 0 ] && return 0
  echo "install-deps: $1" >&2
  echo "install-deps: run as root (e.g. sudo $0 $*)" >&2
  exit 1
}

export DEBIAN_FRONTEND=noninteractive
updated=0
if [ "$cross" = 1 ] && ! dpkg --print-foreign-architectures | grep -qx arm64; then
  need_root "the arm64 architecture is not enabled (dpkg --add-architecture arm64)"
  echo "install-deps: enabling the arm64 architecture"
  dpkg --add-architecture arm64
  apt-get update -qq
  updated=1
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  need_root "missing Debian packages: ${missing[*]} (apt-get install ${missing[*]})"
  echo "install-deps: installing ${missing[*]}"
  [ "$updated" = 1 ] || apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  echo "install-deps: done"
fi

# yaml-cpp for arm64 has no Multi-Arch field: installing it would remove the amd64 one, so
# the two packages are unpacked into a sysroot folder the toolchain file searches.
if [ "$cross" = 1 ]; then
  sysroot=build/sysroot-arm64
  version=$(dpkg-query -W -f='${Version}' libyaml-cpp-dev)
  stamp="$sysroot/.yaml-cpp-$version"
  if [ ! -e "$stamp" ]; then
    echo "install-deps: unpacking yaml-cpp $version (arm64) into $sysroot"
    rm -rf "$sysroot"
    mkdir -p "$sysroot"
    debs=$(mktemp -d)
    trap 'rm -rf "$debs"' EXIT
    chmod 1777 "$debs"  # apt fetches as _apt when run as root
    # The same version as the host's, so headers and library agree on both sides.
    (cd "$debs" && apt-get download -qq "libyaml-cpp-dev:arm64=$version" "libyaml-cpp0.7:arm64=$version")
    for deb in "$debs"/*.deb; do dpkg -x "$deb" "$sysroot"; done
    touch "$stamp"
  fi
fi
