#!/usr/bin/env bash
# Installs mloco's build and test dependencies from Debian 12 packages. Idempotent: does nothing
# when every package is already present.
set -euo pipefail
packages=(
  build-essential cmake pkg-config ca-certificates
  libode-dev libeigen3-dev liburdfdom-dev libompl-dev libfcl-dev libccd-dev libyaml-cpp-dev
  libcli11-dev nlohmann-json3-dev libspdlog-dev libgtest-dev libgmock-dev libbenchmark-dev
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libcairo2-dev fonts-dejavu-core
  clang ccache
  python3 python3-yaml
  chromium
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm bundle the browser replay; a machine may already carry them from another source.
command -v npm >/dev/null 2>&1 || missing+=(nodejs npm)
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "installing: ${missing[*]}"
sudo_cmd=""
[ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo_cmd apt-get update -qq
$sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
