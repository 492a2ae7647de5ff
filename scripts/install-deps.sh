#!/usr/bin/env bash
# Installs the Debian (bookworm) packages purkinje builds and tests with. Idempotent:
# prints nothing when everything is present. --cross adds the aarch64 cross packages.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config
  libeigen3-dev libsimbody-dev liburdfdom-dev liburdfdom-headers-dev
  libyaml-cpp-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox
)
cross=0
for arg in "$@"; do
  case "$arg" in
    --cross) cross=1 ;;
    -h|--help) echo "usage: $0 [--cross]"; exit 0 ;;
    *) echo "install-deps: unknown option '$arg' (expected --cross)" >&2; exit 2 ;;
  esac
done
if [ "$cross" = 1 ]; then
  packages+=(g++-aarch64-linux-gnu qemu-user-static)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing Debian packages: ${missing[*]}" >&2
  echo "install-deps: run as root (e.g. sudo $0) or install them with: apt-get install ${missing[*]}" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
