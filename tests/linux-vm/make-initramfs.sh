#!/usr/bin/env bash
# Builds the VM's initramfs (cpio newc, gzip): busybox-static, the kernel modules the test
# needs (decompressed, with their dependencies from modules.dep, in load order), /init and
# the static test binaries.
#
#   make-initramfs.sh KERNEL_DIR OUT.cpio.gz INIT BINARY...
# KERNEL_DIR is what fetch-kernel.sh made (vmlinuz, release, lib/modules/<release>).
set -euo pipefail
kdir=${1:?usage: make-initramfs.sh KERNEL_DIR OUT INIT BINARY...}
out=${2:?}
init=${3:?}
shift 3
# What the test uses: SocketCAN (vcan, raw sockets), gpio-sim (configured through
# configfs), i2c-stub behind i2c-dev.
want=(vcan can-raw gpio-sim i2c-dev i2c-stub)

busybox=$(command -v busybox || true)
[ -n "$busybox" ] || { echo "make-initramfs: no busybox (install busybox-static)" >&2; exit 1; }
# A dynamic busybox (the busybox package) would need a libc in the image.
readelf -l "$(readlink -f "$busybox")" 2>/dev/null | grep -q 'program interpreter' &&
  { echo "make-initramfs: $busybox is not static (install busybox-static)" >&2; exit 1; }

release=$(cat "$kdir/release")
mdir=$kdir/lib/modules/$release
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
mkdir -p "$root"/{bin,dev,proc,sys,tmp,etc,lib/modules,data}
cp "$busybox" "$root/bin/busybox"
cp "$init" "$root/init"
chmod 755 "$root/init"
for b in "$@"; do
  cp "$b" "$root/bin/"
done

# modules.dep: "path: dep1 dep2 ..." with every dependency (transitively), the ones needed
# first last; load them in reverse, then the module itself.
order=()
add() {
  local m
  for m in "${order[@]}"; do [ "$m" = "$1" ] && return 0; done
  order+=("$1")
}
for name in "${want[@]}"; do
  line=$(grep -E "/${name}\.ko(\.xz|\.zst|\.gz)?:" "$mdir/modules.dep" | head -1 || true)
  if [ -z "$line" ]; then
    # Built into the kernel: nothing to load.
    grep -qE "/${name}\.ko" "$mdir/modules.builtin" 2>/dev/null && continue
    echo "make-initramfs: module $name not in $release" >&2; exit 1
  fi
  path=${line%%:*}
  deps=(${line#*:})
  for ((i=${#deps[@]}-1; i>=0; i--)); do add "${deps[i]}"; done
  add "$path"
done
: >"$root/etc/modules"
for path in "${order[@]}"; do
  base=$(basename "$path")
  ko=${base%.xz}; ko=${ko%.zst}; ko=${ko%.gz}
  # busybox insmod loads plain ELF only: decompress here.
  case $base in
    *.xz) xz -dc "$mdir/$path" >"$root/lib/modules/$ko";;
    *.zst) zstd -qdc "$mdir/$path" >"$root/lib/modules/$ko";;
    *.gz) gzip -dc "$mdir/$path" >"$root/lib/modules/$ko";;
    *) cp "$mdir/$path" "$root/lib/modules/$ko";;
  esac
  echo "$ko" >>"$root/etc/modules"
done

(cd "$root" && find . | sort | cpio -o -H newc --quiet -R 0:0) | gzip -1 >"$out.tmp"
mv "$out.tmp" "$out"
