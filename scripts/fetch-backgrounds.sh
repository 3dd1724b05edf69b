#!/usr/bin/env bash
# Fetches the background pool of assets/background_pool.tsv from Debian's archive into
# DEST (default build/backgrounds): DEST/tune/ and DEST/test/ hold the photos, named
# PACKAGE__FILE, and DEST/licenses/ each package's copyright file. The packages are only
# downloaded and unpacked (apt-get download, dpkg-deb -x), never installed. A pool that is
# already complete is left as it is; a new one appears whole or not at all.
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
manifest="$root/assets/background_pool.tsv"
dest="${1:-$root/build/backgrounds}"

expected=$(grep -cv '^#' "$manifest")
if [ -f "$dest/COMPLETE" ] && [ "$(cat "$dest/COMPLETE")" = "$expected" ]; then
  exit 0
fi

work="$(mktemp -d "${TMPDIR:-/tmp}/handar-backgrounds.XXXXXX")"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/debs" "$work/pool/tune" "$work/pool/test" "$work/pool/licenses"

mapfile -t packages < <(grep -v '^#' "$manifest" | cut -f2 | sort -u)
echo "fetch-backgrounds: downloading ${#packages[@]} packages" >&2
if ! (cd "$work/debs" && apt-get download -q "${packages[@]}" >&2); then
  if [ "$(id -u)" -eq 0 ]; then
    apt-get update -q >&2
    (cd "$work/debs" && apt-get download -q "${packages[@]}" >&2)
  else
    echo "fetch-backgrounds: error: apt-get download failed; run apt-get update (as root) and retry" >&2
    exit 1
  fi
fi
for deb in "$work"/debs/*.deb; do
  dpkg-deb -x "$deb" "$work/root"
done

count=0
while IFS=$'\t' read -r split package path _; do
  case "$split" in '#'* | '') continue ;; esac
  source="$work/root$path"
  if [ ! -f "$source" ]; then
    echo "fetch-backgrounds: error: $package no longer holds $path" >&2
    exit 1
  fi
  cp "$source" "$work/pool/$split/${package}__$(basename "$path")"
  if [ ! -f "$work/pool/licenses/$package.copyright" ]; then
    cp "$work/root/usr/share/doc/$package/copyright" "$work/pool/licenses/$package.copyright"
  fi
  count=$((count + 1))
done <"$manifest"
echo "$count" >"$work/pool/COMPLETE"

mkdir -p "$(dirname "$dest")"
rm -rf "$dest.old"
[ -e "$dest" ] && mv "$dest" "$dest.old"
mv "$work/pool" "$dest"
rm -rf "$dest.old"
echo "fetch-backgrounds: $count photos in $dest (tune/, test/)" >&2
