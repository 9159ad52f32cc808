#!/usr/bin/env bash
# Installs the Debian 12 packages the build and the tests need; quick and silent when all are there.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config cargo
  libembree-dev libglm-dev nlohmann-json3-dev libturbojpeg0-dev
  libtinyobjloader-dev libstb-dev libcli11-dev libgtest-dev
)

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
# cargo may come from rustup rather than Debian; either is fine.
if command -v cargo >/dev/null; then
  missing=("${missing[@]/cargo}")
fi
read -r -a missing <<<"${missing[*]}"
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
