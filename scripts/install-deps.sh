#!/usr/bin/env bash
# Installs the Debian packages scan2bim needs to build, test and run.
# Idempotent: does nothing when everything is already installed.
set -euo pipefail
PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config
  libcgal-dev libeigen3-dev libboost-program-options-dev libboost-graph-dev
  nlohmann-json3-dev liblzf-dev libtbb-dev libgtest-dev
  libopenmesh-dev libtinygltf-dev libfreenect-dev libfreenect-bin
  libyaml-cpp-dev libpng-dev libtiff-dev libexpat1-dev libnanoflann-dev
  python3-numpy python3-pil assimp-utils clang-format-14
  clang-14 libclang-rt-14-dev  # libFuzzer harnesses (scripts/fuzz.sh)
)
# Node.js for the glTF validator: the machine's own when present, else Debian's.
command -v npm > /dev/null 2>&1 || PACKAGES+=(nodejs npm)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
install_validator() {
  # npm tools kept in tools/node: the Khronos glTF validator (writer tests) and
  # web-ifc (scripts/ifc_to_scene.mjs, the IFC scene tests). Pinned versions.
  local root
  root="$(cd "$(dirname "$0")/.." && pwd)"
  if [ ! -d "$root/tools/node/node_modules/gltf-validator" ]; then
    echo "install-deps: installing gltf-validator into tools/node"
    npm install --silent --no-audit --no-fund --save-exact --prefix "$root/tools/node" gltf-validator@2.0.0-dev.3.10 ||
      echo "install-deps: warning: gltf-validator not installed; its tests will be skipped"
  fi
  if [ ! -d "$root/tools/node/node_modules/web-ifc" ]; then
    echo "install-deps: installing web-ifc into tools/node"
    npm install --silent --no-audit --no-fund --save-exact --prefix "$root/tools/node" web-ifc@0.0.78 ||
      echo "install-deps: warning: web-ifc not installed; the IFC scene tests will be skipped"
  fi
}
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  install_validator
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
install_validator
