#!/bin/sh
# Makes the bundled demo input in assets/demo with the synth tools:
#   frames/      a two-hand sequence (left hand the marker, right hand zoom_in, nothing,
#                rotate_y, nothing), JPEG, 30 fps
#   gt.jsonl     its ground truth (handar synth), one line per frame
#   intrinsics.yml  the sequence's camera
#   thermal/     a thermal sequence at 15 fps with touches on keys of widgets.json
#   thermal_gt.json  the pressed keys and their times
#   widgets.json the number pad placed in the middle of the thermal camera's view
#   surface.yml  the simulated rig: the surface's pose in the thermal camera and the webcam
# Usage: scripts/make-demo-input.sh [BUILD_DIR]   (needs python3 for the JSON bits)
set -eu
BUILD=${1:-build}
HANDAR="$BUILD/handar"
OUT=assets/demo
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
SEED=21
SIZE=640x480
FRAMES=165

# Right-hand segments by frame: [first, last] and the gesture shown.
SEGMENTS="0:49:zoom_in 50:74:none 75:124:rotate_y 125:164:none"

# Little sensor noise and no JPEG round trip before the final one keep the files small.
printf '{"synth":{"noise_max":1.5,"jpeg_probability":0}}\n' >"$TMP/synth.json"
rm -rf "$OUT/frames" "$OUT/thermal"
mkdir -p "$OUT/frames"
: >"$TMP/gt.jsonl"
for segment in $SEGMENTS; do
  first=${segment%%:*}; rest=${segment#*:}; last=${rest%%:*}; gesture=${rest#*:}
  # Everything a frame shows is a function of (params, seed, index): frames of runs that
  # differ only in the right hand's gesture continue each other.
  "$HANDAR" synth --out "$TMP/$gesture" --frames $FRAMES --seed $SEED --sequence two-hands \
    --gesture "$gesture" --size $SIZE --jpeg-quality 70 --config "$TMP/synth.json" \
    --background assets/backgrounds/board.jpg >/dev/null
  i=$first
  while [ "$i" -le "$last" ]; do
    name=$(printf '%06d.jpg' "$i")
    cp "$TMP/$gesture/frames/$name" "$OUT/frames/$name"
    i=$((i + 1))
  done
  sed -n "$((first + 1)),$((last + 1))p" "$TMP/$gesture/gt.jsonl" >>"$TMP/gt.jsonl"
done
cp "$TMP/gt.jsonl" "$OUT/gt.jsonl"

# Thermal: one touch per key, each a short synth-thermal sequence, joined in time.
# Surface 160x120 px at 2 mm/px; the pad's origin at (122, 70) mm, 25 mm keys, in the
# touch detector's surface frame (thermal px x 2 mm); the simulator's surface frame is
# 40 mm larger on each side, hence the +40 in --target-mm.
KEYS="5 9 1"
mkdir -p "$OUT/thermal"
: >"$OUT/thermal/timestamps.txt"
offset=0
n=0
printf '[' >"$TMP/touches.json"
for key in $KEYS; do
  col=$(( (key - 1) % 3 )); row=$(( (key - 1) / 3 ))
  x=$((122 + 25 * col + 12)); y=$((70 + 25 * row + 12))
  "$HANDAR" synth-thermal --out "$TMP/th$key" --material paper --user 1 --seed $((30 + key)) \
    --frames 27 --fps 15 --prior-prints 0 --distractor none --target-mm $((x + 40)) $((y + 40)) \
    --t-enter 0.1 \
    >/dev/null
  for f in "$TMP/th$key"/frame_*.png; do
    cp "$f" "$OUT/thermal/$(printf 'frame_%06d.png' $n)"
    n=$((n + 1))
  done
  awk -v o="$offset" '{ printf "%.6f\n", $1 + o }' "$TMP/th$key/timestamps.txt" \
    >>"$OUT/thermal/timestamps.txt"
  [ "$key" = "5" ] || printf ',' >>"$TMP/touches.json"
  printf '{"widget":"%s","surface_mm":[%d,%d],"sequence_start_s":%s}' "$key" $x $y "$offset" \
    >>"$TMP/touches.json"
  offset=$(awk -v o="$offset" 'BEGIN { printf "%.6f", o + 27 / 15 }')
done
printf ']\n' >>"$TMP/touches.json"
printf '{"fps":15,"mm_per_px":2.0}\n' >"$OUT/thermal/meta.json"
cp "$TMP/touches.json" "$OUT/thermal_gt.json"

python3 - "$OUT" <<'PY'
import json, sys
out = sys.argv[1]
first = json.loads(open(out + "/gt.jsonl").readline())
k = first["intrinsics"]
with open(out + "/intrinsics.yml", "w") as f:
    f.write("%YAML:1.0\n---\n")
    f.write("image_width: %d\nimage_height: %d\n" % (k["width"], k["height"]))
    f.write("camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n")
    f.write("   data: [ %r, 0., %r, 0., %r, %r, 0., 0., 1. ]\n" % (k["fx"], k["cx"], k["fy"], k["cy"]))
    f.write("distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n")
    f.write("   data: [ 0., 0., 0., 0., 0. ]\navg_reprojection_error: 0.\n")
keys = []
for key in range(1, 10):
    keys.append({"id": str(key), "kind": "button", "label": str(key),
                 "rect_mm": [122 + 25 * ((key - 1) % 3), 70 + 25 * ((key - 1) // 3), 25, 25]})
keys.append({"id": "0", "kind": "button", "label": "0", "rect_mm": [147, 145, 25, 25]})
json.dump({"name": "numpad", "widgets": keys}, open(out + "/widgets.json", "w"), indent=1)

# The simulated rig as a surface file: the thermal camera (160x120, f 200 px, 400 mm over
# the surface, looking straight at it) sees 2 mm per pixel with surface mm = thermal px x 2,
# the touch detector's frame above; the webcam sees the same surface (the board) tilted
# 20 degrees, the pad's centre 350 mm away between the two arms, at about (0.49, 0.72) of
# the frame's width and height (312, 344 px at 640x480).
import math
tilt = math.radians(-20)
centre = (122 + 37.5, 70 + 50)
pad_px = (0.4875 * k["width"], 0.7167 * k["height"])
at = ((pad_px[0] - k["cx"]) * 350 / k["fx"], (pad_px[1] - k["cy"]) * 350 / k["fy"], 350.0)
rotated = (centre[0], centre[1] * math.cos(tilt), centre[1] * math.sin(tilt))
tvec = [at[i] - rotated[i] for i in range(3)]
def matrix(rows, cols, data):
    return ("!!opencv-matrix\n   rows: %d\n   cols: %d\n   dt: d\n   data: [ %s ]\n"
            % (rows, cols, ", ".join("%.6f" % v for v in data)))
with open(out + "/surface.yml", "w") as f:
    f.write("%YAML:1.0\n---\nthermal:\n   image_width: 160\n   image_height: 120\n")
    f.write("   camera_matrix: " + matrix(3, 3, [200, 0, 79.5, 0, 200, 59.5, 0, 0, 1]).replace("\n   ", "\n      "))
    f.write("   distortion_coefficients: " + matrix(5, 1, [0] * 5).replace("\n   ", "\n      "))
    f.write("   avg_reprojection_error: 0.\n")
    f.write("surface_rvec: " + matrix(3, 1, [0, 0, 0]))
    f.write("surface_tvec: " + matrix(3, 1, [-159, -119, 400]))
    f.write("plane_mm: [ 0., 0., 320., 240. ]\nmarkers: 0\nreproj_px: 0.\n")
    f.write("visible_rvec: " + matrix(3, 1, [tilt, 0, 0]))
    f.write("visible_tvec: " + matrix(3, 1, tvec))
PY
du -sh "$OUT"
