#!/usr/bin/env bash
# Installs every Debian 12 package rotamag needs to build, run the bench and
# run the tests. Idempotent: installs only what is missing.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config ninja-build git
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libopencv-dev libsundials-dev
  libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcomedi-dev
  libevdev-dev
  python3 iproute2 procps openssl zlib1g-dev
)
# Test-only tools (deploy/test.sh): docker-compose validates the bench's compose files (no engine needed); nodejs
# runs the independent MCAP reader (tests/mcap_reader, its npm packages installed by a ctest fixture); tshark
# decodes the RTPS of the multi-host test's capture (its debconf question answered below: no setuid dumpcap).
# deploy/Dockerfile passes --no-test-tools: the image builds and runs rotamag, it runs no tests.
TEST_TOOLS=(docker-compose nodejs tshark)
case "${1:-}" in
  "") PACKAGES+=("${TEST_TOOLS[@]}") ;;
  --no-test-tools) ;;
  *) echo "usage: $0 [--no-test-tools]" >&2; exit 2 ;;
esac
# npm: Debian's package, unless the nodejs installed already brings its own.
if [ -z "${1:-}" ] && ! command -v npm >/dev/null 2>&1; then PACKAGES+=(npm); fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "[setup] all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "[setup] installing: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
# tshark's wireshark-common asks whether non-root users may capture; answer no, without a prompt.
if printf '%s\n' "${missing[@]}" | grep -qx tshark; then
  echo "wireshark-common wireshark-common/install-setuid boolean false" | $SUDO debconf-set-selections
fi
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "[setup] done"
