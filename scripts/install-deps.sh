#!/usr/bin/env bash
# Installs the Debian 12 packages handar builds and tests with, when any is missing.
# Idempotent: a machine that has them all returns at once without touching apt.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ccache
  libopencv-dev libeigen3-dev
  nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libosmesa6-dev libglfw3-dev libglm-dev libtinygltf-dev libstb-dev
  xvfb xauth
  libopencv-contrib-dev opencv-data
  clang libclang-rt-14-dev clang-tidy
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -eq 0 ]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
  as_root=(sudo -n)
else
  echo "install-deps: error: missing packages (${missing[*]}) and neither root nor passwordless sudo is available; install them with: apt-get install ${missing[*]}" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -q >&2
"${as_root[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}" >&2
