#!/bin/sh
# Installs the Debian 12 packages blastsph needs, only those that are missing.
set -e
PKGS="build-essential cmake g++ libeigen3-dev libtomlplusplus-dev libcli11-dev libfmt-dev \
libgtest-dev libbenchmark-dev python3-matplotlib python3-numpy python3-meshio \
clang-14 libclang-rt-14-dev libomp-14-dev libopenmpi-dev openmpi-bin"
MISSING=""
for p in $PKGS; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    MISSING="$MISSING $p"
  fi
done
[ -z "$MISSING" ] && exit 0
echo "installing missing Debian packages:$MISSING"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $MISSING
