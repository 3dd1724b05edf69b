#!/bin/sh
# Rebuilds templates/, the default gesture store, with `handar record-templates` from
# the sign-digit photos in tests/data: each command's photos (digit 5 zoom_in, 0
# zoom_out, 1 rotate_x, 2 rotate_y, 3 rotate_z; 4 and 6-9, which are no command, none) in
# name order, six to a template.
#   scripts/make-default-templates.sh [BUILD_DIR]
set -eu
cd "$(dirname "$0")/.."
handar="${1:-build}/handar"
photos=tests/data/sign-digits
out=templates
per_template=6
[ -x "$handar" ] || { echo "make-default-templates: $handar not built (run make build)" >&2; exit 1; }
staging=$(mktemp -d "${TMPDIR:-/tmp}/handar-templates.XXXXXX")
trap 'rm -rf "$staging"' EXIT
# Digits 4 and 6-9 are no command: their photos become rejection templates ("none").
for pair in zoom_in:5 zoom_out:0 rotate_x:1 rotate_y:2 rotate_z:3 none:4 none:6 none:7 none:8 \
  none:9; do
  name=${pair%%:*}
  digit=${pair##*:}
  set -- $(ls "$photos/$digit" | sort)
  while [ $# -gt 0 ]; do
    group=""
    k=0
    while [ $# -gt 0 ] && [ $k -lt $per_template ]; do
      group="$group $photos/$digit/$1"
      shift
      k=$((k + 1))
    done
    # A short last group makes a template only when it has at least half the photos.
    [ $((2 * k)) -ge $per_template ] || continue
    "$handar" record-templates --name "$name" --out "$staging" --images $group >/dev/null
  done
done
cp templates/README.md "$staging/"
rm -rf "$out.new"
mv "$staging" "$out.new"
rm -rf "$out"
mv "$out.new" "$out"
trap - EXIT
echo "make-default-templates: $(ls $out/*.png | wc -l) templates in $out/"
