#!/bin/sh
# Rebuilds assets/hand_map.onnx, the hand map network (docs/vision.md, "The hand map"):
# renders synthetic hands over the tuning half of the background pool (make backgrounds;
# never the test half), RUNS runs from seed FIRST_SEED on, three frames of each; pastes
# COMPOSITES real hands of the sign-digit photos (those of even index) over the same
# photos; and trains the network on both with PyTorch from Debian's packages
# (python3-torch, python3-opencv; installed here when missing). Deterministic for the
# same arguments and packages, up to the order in which the threads sum.
#   scripts/train-hand-map.sh [BUILD_DIR] [RUNS] [EPOCHS] [OUT] [FIRST_SEED] [COMPOSITES]
set -eu
cd "$(dirname "$0")/.."
build="${1:-build}"
runs="${2:-1080}"
epochs="${3:-40}"
out="${4:-assets/hand_map.onnx}"
first="${5:-7000}"
composites="${6:-3000}"
pool="${POOL:-$build/backgrounds/tune}"
for tool in "$build/handar" "$build/tools/handar_make_composites"; do
  [ -x "$tool" ] || { echo "train-hand-map: $tool not built (run make build)" >&2; exit 1; }
done
[ -d "$pool" ] || { echo "train-hand-map: $pool missing (run make backgrounds)" >&2; exit 1; }
python=/usr/bin/python3
if ! "$python" -c "import torch, cv2, numpy" 2>/dev/null; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo -n"
  echo "train-hand-map: installing python3-torch python3-opencv python3-numpy" >&2
  DEBIAN_FRONTEND=noninteractive $sudo apt-get update -q >&2
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends \
    python3-torch python3-opencv python3-numpy >&2
fi
scratch=$(mktemp -d "${TMPDIR:-/tmp}/handar-hand-map.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
# Chunks of 360 runs (seeds first, first + 360, ...), two renderers at once.
chunks=$(((runs + 359) / 360))
data="$scratch/composites.npz"
"$python" scripts/hand-net/make_data.py "$build" "$pool" "$data" --composites "$composites" 11
k=0
while [ "$k" -lt "$chunks" ]; do
  n=$((runs - k * 360)); [ "$n" -gt 360 ] && n=360
  "$python" scripts/hand-net/make_data.py "$build" "$pool" "$scratch/runs$k.npz" "$n" \
    "$((first + k * 360))" &
  pids="${pids:-} $!"
  data="$data $scratch/runs$k.npz"
  k=$((k + 1))
  if [ $((k % 2)) -eq 0 ] || [ "$k" -eq "$chunks" ]; then
    for p in $pids; do wait "$p"; done
    pids=""
  fi
done
# shellcheck disable=SC2086
"$python" scripts/hand-net/train.py "$out" $data --epochs "$epochs"
echo "train-hand-map: wrote $out" >&2
