#!/usr/bin/env bash
# Installs the Debian 12 packages the SDK builds and tests with. Idempotent; run as root.
set -euo pipefail
pkgs=(
  build-essential cmake pkg-config ninja-build ccache
  libopencv-dev libeigen3-dev libyaml-cpp-dev
  libboost-dev libboost-filesystem-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libnlopt-dev
  libcli11-dev libspdlog-dev libfmt-dev
  cyclonedds-dev cyclonedds-tools libddsc0debian openssl
  python3-onnx python3-numpy opencv-doc
)
# The test command (scripts/test.sh, CI) also renders the evaluation report in a real
# browser (tests/eval/report_browser_test.cpp). Chromium is large (~350 MB installed; 63 s
# to install with --no-install-recommends, measured on the 2-core dev machine), so only
# the test command asks for it; without it that one test is skipped with a message.
if [ "${MCDT_TEST_DEPS:-0}" = 1 ]; then pkgs+=(chromium); fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
