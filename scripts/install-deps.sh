#!/usr/bin/env bash
# Installs everything afm needs to build, test and benchmark on Debian 12.
# Idempotent: packages already present are left alone, and apt is only
# consulted when something is missing.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config
  libgdal-dev gdal-bin
  libproj-dev proj-bin proj-data
  libcgal-dev libgmp-dev libmpfr-dev
  libeigen3-dev libceres-dev
  libcli11-dev nlohmann-json3-dev zlib1g-dev
  libcairo2-dev
  libopenmpi-dev openmpi-bin
  libgtest-dev libgmock-dev libbenchmark-dev
  locales hyperfine clang-format clang-tidy python3
  clang-14 libclang-rt-14-dev
)

# clang 14 and its sanitizer and libFuzzer runtimes: scripts/test.sh's sanitizer build,
# which also holds the fuzz targets (scripts/fuzz.sh).

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

if [ "${#missing[@]}" -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  echo "install-deps: all packages present" >&2
fi

# The locale tests run afm under a decimal-comma locale; make sure one exists.
if ! locale -a 2>/dev/null | grep -qi '^de_DE\.utf-\?8$'; then
  echo "install-deps: generating de_DE.UTF-8" >&2
  $SUDO localedef -i de_DE -f UTF-8 de_DE.UTF-8 || echo "install-deps: could not generate de_DE.UTF-8; locale tests will be skipped" >&2
fi
