#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
# install_deps.sh - install the Debian 12 packages this project needs, and only the missing ones.
#
# Idempotent: a package already installed is not touched.  Prints what it installs.
# Usage: scripts/install_deps.sh [--test] [--fuzz]
#   --test  also what the full test suite and the figures need: chromium (the
#           results page is checked in a real headless browser),
#           python3-matplotlib (plots of make figures) and python3-opencv
#           (OpenCV's own functions on the rectification's YAML form)
#   --fuzz  also clang-14 and libclang-rt-14-dev (libFuzzer, make fuzz)
#
# The set is the smallest that works on Debian 12 (bookworm):
#   build:  gcc g++ make pkg-config
#   libpng: libpng-dev
#   OpenCV: libopencv-features2d-dev (SIFT), libopencv-calib3d-dev (StereoSGBM,
#           the disparity program), libopencv-imgcodecs-dev (JPEG, TIFF,
#           BMP input); not libopencv-dev, which also pulls in VTK (Debian's
#           features2d pulls in Qt 5 itself, through highgui)
#   Ceres:  libceres-dev (non-linear least squares)
#   Python: python3 (demo, wrapper and test runner; standard library only)
set -eu

PKGS="gcc g++ make pkg-config libpng-dev libopencv-features2d-dev libopencv-imgcodecs-dev libopencv-calib3d-dev libceres-dev python3"
for a in "$@"; do
    case "$a" in
        --test) PKGS="$PKGS chromium python3-matplotlib python3-opencv python3-venv python3-wheel" ;;
        --fuzz) PKGS="$PKGS clang-14 libclang-rt-14-dev" ;;
        *) echo "usage: scripts/install_deps.sh [--test] [--fuzz]" >&2; exit 2 ;;
    esac
done

missing=""
for p in $PKGS; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing="$missing $p"
    fi
done

if [ -z "$missing" ]; then
    echo "install_deps: all packages present ($PKGS)"
    exit 0
fi

echo "install_deps: installing:$missing"
if [ "$(id -u)" = 0 ]; then
    SUDO=""
elif command -v sudo >/dev/null 2>&1; then
    SUDO="sudo"
else
    echo "install_deps: missing packages:$missing; run as root or install sudo, then:" >&2
    echo "    apt-get install --no-install-recommends$missing" >&2
    exit 1
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# shellcheck disable=SC2086
$SUDO apt-get install -y -qq --no-install-recommends $missing
echo "install_deps: done"
