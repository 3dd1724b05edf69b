#!/usr/bin/python3
"""Training frames for the hand map (docs/vision.md, "The hand map").

Renders `handar synth` runs over a folder of background photos (the tuning half of the
pool: never the test half) and keeps a few frames of each run, shrunk to the network's
input size, with the exact hand masks shrunk the same way (the share of each cell that
is hand). Every run's sequence kind, gesture and seed come from its index, so the data
is a function of the arguments alone. With --composites N it writes instead N real hands
of the sign-digit photos pasted over the same photos (tools/make_composites.cc), the
hands of even index only: the odd half stays unseen.

  scripts/hand-net/make_data.py BUILD_DIR BACKGROUND_DIR OUT.npz [RUNS] [FIRST_SEED]
  scripts/hand-net/make_data.py BUILD_DIR BACKGROUND_DIR OUT.npz --composites N [SEED]
"""
import os
import subprocess
import sys
import tempfile

import cv2
import numpy as np

WIDTH, HEIGHT = 160, 120  # the network's input (src/vision/hand_map.h)
FRAMES = 13               # rendered per run
KEEP = (0, 6, 12)         # the frames kept of each run
KINDS = [
    ("smooth", None), ("static", None), ("fast", None), ("flip", None), ("leave", None),
    ("two-hands", None), ("in-front", None), ("smooth", "none"), ("smooth", "cycle"),
    ("fast", "cycle"), ("smooth", "zoom_in"), ("smooth", "rotate_x"),
]


def render(handar, photos, seed, kind, gesture, out):
    cmd = [handar, "synth", "--out", out, "--frames", str(FRAMES), "--seed", str(seed),
           "--sequence", kind, "--background", photos]
    if gesture:
        cmd += ["--gesture", gesture]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def shrink(folder, name, images, masks):
    bgr = cv2.imread(os.path.join(folder, "frames", name), cv2.IMREAD_COLOR)
    mask = cv2.imread(os.path.join(folder, "masks", name), cv2.IMREAD_GRAYSCALE)
    if bgr is None or mask is None:
        sys.exit(f"make_data: {folder}/{name} missing")
    images.append(cv2.resize(bgr, (WIDTH, HEIGHT), interpolation=cv2.INTER_AREA))
    masks.append(cv2.resize(mask, (WIDTH, HEIGHT), interpolation=cv2.INTER_AREA))


def composites(build, photos, count, seed, images, masks):
    tool = os.path.join(build, "tools", "handar_make_composites")
    if not os.access(tool, os.X_OK):
        sys.exit(f"make_data: {tool} not built (run make build)")
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
    with tempfile.TemporaryDirectory() as scratch:
        subprocess.run([tool, os.path.join(root, "tests", "data", "sign-digits"), photos, scratch,
                        str(count), str(seed), "even"], check=True, stderr=subprocess.DEVNULL)
        for i in range(count):
            shrink(scratch, f"{i:06d}.png", images, masks)


def main():
    args = sys.argv[1:]
    count = None
    if "--composites" in args:
        at = args.index("--composites")
        count = int(args[at + 1])
        del args[at:at + 2]
    if len(args) < 3:
        sys.exit("usage: make_data.py BUILD_DIR BACKGROUND_DIR OUT.npz [RUNS] [FIRST_SEED] "
                 "| --composites N [SEED]")
    build, photos, out = args[:3]
    handar = os.path.join(build, "handar")
    if not os.access(handar, os.X_OK):
        sys.exit(f"make_data: {handar} not built (run make build)")
    if not os.path.isdir(photos):
        sys.exit(f"make_data: {photos}: no such folder")
    images, masks = [], []
    if count is not None:
        composites(build, photos, count, int(args[3]) if len(args) > 3 else 1, images, masks)
        save(out, images, masks)
        return
    runs = int(args[3]) if len(args) > 3 else 600
    first = int(args[4]) if len(args) > 4 else 7000
    with tempfile.TemporaryDirectory() as scratch:
        for r in range(runs):
            kind, gesture = KINDS[r % len(KINDS)]
            folder = os.path.join(scratch, str(r))
            render(handar, photos, first + r, kind, gesture, folder)
            for f in KEEP:
                shrink(folder, f"{f:06d}.png", images, masks)
            subprocess.run(["rm", "-rf", folder], check=True)
            if (r + 1) % 50 == 0:
                print(f"make_data: {r + 1}/{runs} runs", file=sys.stderr)
    save(out, images, masks)


def save(out, images, masks):
    tmp = out + ".tmp.npz"
    np.savez_compressed(tmp, images=np.stack(images), masks=np.stack(masks))
    os.replace(tmp, out)


if __name__ == "__main__":
    main()
