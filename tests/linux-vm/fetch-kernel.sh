#!/usr/bin/env bash
# Fetches a Debian kernel image package (trixie-backports, amd64) into a cache directory and
# extracts it there: CACHE/kernel/{vmlinuz,modules/<release>/...}. Uses a private apt
# configuration inside CACHE so the system's apt sources are never touched. The package's
# index is verified by apt through the InRelease signature against debian-archive-keyring
# (which carries the trixie keys), then the .deb through the SHA256 listed in that index.
# Cached: a second run with the package already extracted does nothing.
#
#   fetch-kernel.sh CACHE_DIR      -> prints the kernel directory on stdout
# Exit 77 (skip) when the archive cannot be reached or no package is found; 1 on any
# other error (a bad signature is an error, never a skip).
set -euo pipefail
cache=${1:?usage: fetch-kernel.sh CACHE_DIR}
suite=${COMPASS_VM_SUITE:-trixie-backports}
mirror=${COMPASS_VM_MIRROR:-http://deb.debian.org/debian}
keyring=${COMPASS_VM_KEYRING:-/usr/share/keyrings/debian-archive-keyring.gpg}
skip() { echo "fetch-kernel: SKIP: $*" >&2; exit 77; }

mkdir -p "$cache"
cache=$(cd "$cache" && pwd)
kdir=$cache/kernel
if [ -f "$kdir/.complete" ]; then
  echo "$kdir"
  exit 0
fi
[ -r "$keyring" ] || skip "no $keyring (install debian-archive-keyring)"
command -v apt-get >/dev/null || skip "no apt-get"

apt=$cache/apt
mkdir -p "$apt/lists/partial" "$apt/cache/archives/partial" "$apt/etc/sources.list.d" \
         "$apt/etc/preferences.d" "$apt/debs"
echo "deb [signed-by=$keyring] $mirror $suite main" >"$apt/etc/sources.list"
: >"$apt/status"
aptopts=(-o Dir::Etc::SourceList="$apt/etc/sources.list"
         -o Dir::Etc::SourceParts="$apt/etc/sources.list.d"
         -o Dir::Etc::Preferences="$apt/etc/preferences"
         -o Dir::Etc::PreferencesParts="$apt/etc/preferences.d"
         -o Dir::State::Lists="$apt/lists"
         -o Dir::State::status="$apt/status"
         -o Dir::Cache="$apt/cache"
         -o APT::Architecture=amd64
         -o APT::Architectures::=amd64
         -o Acquire::Languages=none
         -o APT::Sandbox::User="$(id -un)"
         -o Debug::NoLocking=1)

# The index: a signature failure makes apt print a warning and keep the old (here: no)
# lists, so "no package found" below; check for it explicitly to report it as an error.
if ! out=$(apt-get -q "${aptopts[@]}" update 2>&1); then
  echo "$out" >&2
  case $out in
    *NO_PUBKEY*|*"not signed"*|*BADSIG*|*"is not valid"*) echo "fetch-kernel: signature check failed" >&2; exit 1;;
  esac
  skip "apt-get update of $mirror $suite failed (network?)"
fi
case $out in
  *NO_PUBKEY*|*"not signed"*|*BADSIG*|*"is not valid"*)
    echo "$out" >&2; echo "fetch-kernel: signature check failed" >&2; exit 1;;
  *"Failed to fetch"*|*"Could not resolve"*|*"Temporary failure"*)
    echo "$out" >&2; skip "could not fetch the $suite index (network?)";;
esac

# The kernel: the linux-image-amd64 metapackage names the current ABI's image package.
pkg=$(apt-cache "${aptopts[@]}" depends linux-image-amd64 2>/dev/null |
      sed -n 's/^ *Depends: \(linux-image-[0-9][^ ]*-amd64\)$/\1/p' | head -1)
if [ -z "$pkg" ]; then
  # No metapackage: the newest linux-image-<abi>-amd64 by version.
  pkg=$(apt-cache "${aptopts[@]}" search --names-only '^linux-image-[0-9].*-amd64$' 2>/dev/null |
        awk '{print $1}' | grep -v -- '-dbg$' | sort -V | tail -1)
fi
[ -n "$pkg" ] || skip "no linux-image-*-amd64 package in $suite"
# Since 7.x the image package is empty and depends on linux-binary-<abi> (vmlinuz) and
# linux-modules-<abi> (/lib/modules); older ones hold both. Download it and those parts.
abi=${pkg#linux-image-}
parts=$(apt-cache "${aptopts[@]}" depends "$pkg" 2>/dev/null |
        sed -n "s/^ *Depends: \(linux-\(binary\|modules\|base\)-$abi\)\$/\1/p" | sort -u)
echo "fetch-kernel: $pkg" $parts "from $suite" >&2
# apt checks each .deb against the SHA256 of the signed index.
(cd "$apt/debs" && rm -f ./*.deb && apt-get -q "${aptopts[@]}" download "$pkg" $parts >&2) ||
  skip "apt-get download $pkg failed (network?)"

rm -rf "$kdir.tmp"
mkdir -p "$kdir.tmp/root"
for deb in "$apt/debs"/*.deb; do dpkg-deb -x "$deb" "$kdir.tmp/root"; done
# The modules tree: /lib/modules/<release> or (7.x, merged /usr) /usr/lib/modules/<release>.
mods=$(ls -d "$kdir.tmp/root/usr/lib/modules"/*/kernel "$kdir.tmp/root/lib/modules"/*/kernel 2>/dev/null | head -1 || true)
[ -n "$mods" ] || { echo "fetch-kernel: no modules in $pkg $parts" >&2; exit 1; }
mods=${mods%/kernel}
release=${mods##*/}
# The image: /boot/vmlinuz-<release> or (7.x) next to the modules.
vmlinuz=$kdir.tmp/root/boot/vmlinuz-$release
[ -f "$vmlinuz" ] || vmlinuz=$mods/vmlinuz
[ -f "$vmlinuz" ] || { echo "fetch-kernel: no vmlinuz in $pkg $parts" >&2; exit 1; }
mv "$vmlinuz" "$kdir.tmp/vmlinuz"
mkdir -p "$kdir.tmp/lib/modules"
mv "$mods" "$kdir.tmp/lib/modules/$release"
# modules.dep is made by the package's postinst (depmod), not shipped: make it here.
if [ ! -f "$kdir.tmp/lib/modules/$release/modules.dep" ]; then
  PATH=$PATH:/sbin:/usr/sbin depmod -b "$kdir.tmp" "$release"
fi
[ -f "$kdir.tmp/lib/modules/$release/modules.dep" ] || { echo "fetch-kernel: depmod made no modules.dep" >&2; exit 1; }
rm -rf "$kdir.tmp/root"
echo "$pkg $parts" >"$kdir.tmp/package"
echo "$release" >"$kdir.tmp/release"
rm -rf "$kdir"
mv "$kdir.tmp" "$kdir"
rm -f "$apt/debs"/*.deb
touch "$kdir/.complete"
echo "$kdir"
