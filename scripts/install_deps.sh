#!/usr/bin/env bash
# Installs the Debian packages wflab needs, only those missing; silent when all are there.
set -euo pipefail
pkgs=(cmake g++ make git libeigen3-dev libsuitesparse-dev libyaml-cpp-dev libcli11-dev
      nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev python3-matplotlib python3-numpy ffmpeg
      python3-dev pybind11-dev python3-pytest python3-jsonschema openmpi-bin libopenmpi-dev libnlopt-dev
      octave liboctave-dev)  # octave, liboctave-dev: the MEX interface (matlab/) and its tests
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install_deps: installing ${missing[*]}" >&2
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq >/dev/null
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
