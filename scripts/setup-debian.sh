#!/usr/bin/env bash
# Installs the Debian packages this project builds and tests with. Idempotent; needs root
# (or sudo). Skips apt entirely when everything is already present.
set -euo pipefail
# The last line is the Linux VM test (tests/linux-vm): QEMU for x86, the initramfs' busybox
# and cpio, depmod for the fetched kernel's modules.dep, the archive keys its index is
# checked with.
PKGS=(cmake ninja-build gcc g++ make python3
      gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi
      libcmocka-dev libeigen3-dev
      gpsd gpsd-tools gpsd-clients
      qemu-system-arm can-utils
      valgrind
      tshark python3-can
      python3-serial python3-numpy python3-matplotlib python3-pytest
      clang libclang-rt-14-dev llvm cppcheck clang-tidy lcov
      qemu-system-x86 busybox-static cpio kmod xz-utils binutils debian-archive-keyring)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p")
done
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"

# compass-linux needs libgpiod 2 (the v2 uAPI): bookworm has 1.6, bookworm-backports 2.1.
# Its package ships libgpiod.a too (compass-linux-static).
gpiod_version=$(dpkg-query -W -f='${Version}' libgpiod-dev 2>/dev/null || true)
if [ "${gpiod_version%%.*}" != "2" ]; then
  BPO=/etc/apt/sources.list.d/bookworm-backports.sources
  if ! grep -rqs "bookworm-backports" /etc/apt/sources.list /etc/apt/sources.list.d/; then
    echo "setup: adding bookworm-backports ($BPO)" >&2
    printf '%s\n' "Types: deb" "URIs: http://deb.debian.org/debian" "Suites: bookworm-backports" \
      "Components: main" "Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg" | $SUDO tee "$BPO" >/dev/null
  fi
  $SUDO apt-get update -qq
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    libgpiod-dev/bookworm-backports >/dev/null
fi

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
# tshark's package asks whether non-root users may capture; answer it up front (no) so the
# install never waits on a prompt.
echo "wireshark-common wireshark-common/install-setuid boolean false" | $SUDO debconf-set-selections
$SUDO apt-get update -qq
$SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
