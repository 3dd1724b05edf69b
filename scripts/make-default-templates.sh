#!/bin/sh
# Rebuilds templates/, the default gesture store, with `handar record-templates` alone, from
# two sources (docs/gestures.md, "The shipped store"):
#  - the sign-digit photos in tests/data: each command's photos (digit 5 zoom_in, 0
#    zoom_out, 1 rotate_x, 2 rotate_y, 3 rotate_z; 4 and 6-9, which are no command, none)
#    in name order, six to a template;
#  - synthetic right hands (`handar synth --gesture`) over the two bundled photos without
#    skin-coloured regions (assets/backgrounds/board.jpg and starry_night.jpg; POOL=DIR
#    takes another folder), all skin tones, at the distances, rolls and turns the generator
#    draws: per command RUNS runs (seeds 1000 on), each one template of six frames a sixth
#    of a second apart; and RUNS/3 runs of the no-command shapes (seeds 1000 on), one
#    template per held shape (six frames of each 1.5 s shape, from 0.5 s after it begins).
#    Templates show hand shapes; a photo whose colours join the hand's region would record
#    the room's outline instead (docs/gestures.md measures both).
#   scripts/make-default-templates.sh [BUILD_DIR] [RUNS] [OUT_DIR]
set -eu
cd "$(dirname "$0")/.."
build="${1:-build}"
runs="${2:-30}"
handar="$build/handar"
photos=tests/data/sign-digits
pool="${POOL:-assets/backgrounds/board.jpg assets/backgrounds/starry_night.jpg}"
out="${3:-templates}"
per_template=6
[ -x "$handar" ] || { echo "make-default-templates: $handar not built (run make build)" >&2; exit 1; }
for p in $pool; do
  [ -e "$p" ] || { echo "make-default-templates: $p missing" >&2; exit 1; }
done
staging=$(mktemp -d "${TMPDIR:-/tmp}/handar-templates.XXXXXX")
scenes=$(mktemp -d "${TMPDIR:-/tmp}/handar-template-scenes.XXXXXX")
trap 'rm -rf "$staging" "$scenes"' EXIT
record() {  # NAME IMAGE...
  name=$1
  shift
  "$handar" record-templates --name "$name" --out "$staging" --images "$@" >/dev/null
}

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
    record "$name" $group
  done
done

# Synthetic hands: frames 0, 5, ..., 25 of each run.
skipped=0
for name in zoom_in zoom_out rotate_x rotate_y rotate_z; do
  run=0
  while [ $run -lt "$runs" ]; do
    dir="$scenes/$name-$run"
    "$handar" synth --gesture "$name" --background $pool --seed $((1000 + run)) --frames 26 \
      --out "$dir" >/dev/null
    # A run whose hand is unusable (too small, cut by the border) in most frames gives none.
    record "$name" "$dir"/frames/000000.png "$dir"/frames/000005.png "$dir"/frames/000010.png \
      "$dir"/frames/000015.png "$dir"/frames/000020.png "$dir"/frames/000025.png 2>/dev/null ||
      skipped=$((skipped + 1))
    rm -rf "$dir"
    run=$((run + 1))
  done
done
# No-command shapes: the generator holds each for 1.5 s (45 frames at 30 fps), blending
# into it first; frames 15-40 of each shape are settled.
run=0
while [ $run -lt $((runs / 3)) ]; do
  dir="$scenes/none-$run"
  "$handar" synth --gesture none --background $pool --seed $((1000 + run)) --frames 360 \
    --out "$dir" >/dev/null
  shape=0
  while [ $shape -lt 8 ]; do
    base=$((45 * shape))
    set --
    for offset in 15 20 25 30 35 40; do
      set -- "$@" "$dir/frames/$(printf '%06d' $((base + offset))).png"
    done
    record none "$@" 2>/dev/null || skipped=$((skipped + 1))
    shape=$((shape + 1))
  done
  rm -rf "$dir"
  run=$((run + 1))
done

cp templates/README.md "$staging/"
rm -rf "$out.new"
mv "$staging" "$out.new"
rm -rf "$out"
mv "$out.new" "$out"
trap 'rm -rf "$scenes"' EXIT
echo "make-default-templates: $(ls $out/*.png | wc -l) templates in $out/" \
  "($skipped synthetic runs or shapes without enough usable frames)"
