#!/usr/bin/env bash
# Installs the Debian 12 packages the build needs (with --test: and what the tests need, a
# browser among them; with --fuzz: clang and its libFuzzer and sanitizer runtimes for
# `make fuzz`); quick and silent when all are there.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config patch cargo nodejs npm
  libembree-dev libglm-dev nlohmann-json3-dev libturbojpeg0-dev
  libtinyobjloader-dev libtinygltf-dev libstb-dev libcli11-dev libgtest-dev
)
for option in "$@"; do
  case "$option" in
    --test) packages+=(chromium) ;;
    --fuzz) packages+=(clang-14 libclang-rt-14-dev) ;;
    *) echo "install-deps: unknown option '$option'; expected --test or --fuzz" >&2; exit 2 ;;
  esac
done

# The scale-out test runs the repo's proxy config (deploy/) in Debian's nginx.
case " $* " in *" --test "*) packages+=(nginx) ;; esac

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
# cargo may come from rustup, node and npm from NodeSource or nvm, rather than Debian; any is fine.
for tool in cargo nodejs npm; do
  command="$tool"
  [ "$tool" = nodejs ] && command=node
  if command -v "$command" >/dev/null; then
    missing=("${missing[@]/#$tool/}")
  fi
done
read -r -a missing <<<"${missing[*]}"
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
