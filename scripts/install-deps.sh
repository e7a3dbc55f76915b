#!/usr/bin/env bash
# Installs the Debian 12 packages pendular builds with, if any is missing, and the packages named
# as arguments (the sanitizer and fuzzing scripts add clang). Idempotent; uses sudo when not run
# as root.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libsundials-dev libgsl-dev libeigen3-dev libhdf5-dev
  libgtest-dev libbenchmark-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libfmt-dev libssl-dev
  gnuplot-nox python3
  libopencv-imgproc-dev libopencv-imgcodecs-dev
  liggghts python3-pysph
  "$@"
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(sudo)
"${as_root[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
