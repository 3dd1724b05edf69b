#!/usr/bin/python3
"""Trains the hand map (docs/vision.md, "The hand map") and writes it as ONNX.

The network sees a 160x120 frame in YCrCb (cv2.cvtColor's order, each channel as
(v - 128) / 64) and gives, for each cell of an 80x60 grid, the logit of "this cell is
hand or forearm". Input and output are those of src/vision/hand_map.cc, which reads the
file with OpenCV's dnn module. Augmentation: mirroring, exposure, white balance, contrast
curve and saturation drawn per frame, so the map does not learn one camera's colours.

  scripts/hand-net/train.py OUT.onnx DATA.npz... [--epochs N] [--seed S]
"""
import argparse
import os
import sys

import cv2
import numpy as np
import torch
from torch import nn


def block(cin, cout, stride=1, dilation=1):
    return nn.Sequential(
        nn.Conv2d(cin, cout, 3, stride=stride, padding=dilation, dilation=dilation, bias=False),
        nn.BatchNorm2d(cout), nn.ReLU(inplace=True))


class HandMapNet(nn.Module):
    def __init__(self):
        super().__init__()
        self.e1 = block(3, 16, stride=2)    # 80x60
        self.e2 = block(16, 24, stride=2)   # 40x30
        self.e3 = block(24, 32, stride=2)   # 20x15
        self.c1 = block(32, 32, dilation=2)
        self.c2 = block(32, 32, dilation=4)
        self.up = nn.Upsample(scale_factor=2, mode="nearest")
        self.m2 = nn.Sequential(nn.Conv2d(56, 24, 1, bias=False), nn.BatchNorm2d(24),
                                nn.ReLU(inplace=True), block(24, 24))
        self.m1 = nn.Sequential(nn.Conv2d(40, 16, 1, bias=False), nn.BatchNorm2d(16),
                                nn.ReLU(inplace=True))
        self.out = nn.Conv2d(16, 1, 3, padding=1)

    def forward(self, x):
        a = self.e1(x)
        b = self.e2(a)
        c = self.c2(self.c1(self.e3(b)))
        b = self.m2(torch.cat([self.up(c), b], 1))
        a = self.m1(torch.cat([self.up(b), a], 1))
        return self.out(a)


def to_input(bgr):
    ycc = cv2.cvtColor(bgr, cv2.COLOR_BGR2YCrCb).astype(np.float32)
    return ((ycc - 128.0) / 64.0).transpose(2, 0, 1)


def targets(masks):
    # The share of each 2x2 cell of the 160x120 mask that is hand: the 80x60 grid.
    m = masks.astype(np.float32) / 255.0
    return m.reshape(m.shape[0], 60, 2, 80, 2).mean(axis=(2, 4))


def batches(images, masks, rng, size, train):
    order = rng.permutation(len(images)) if train else np.arange(len(images))
    for s in range(0, len(order), size):
        idx = order[s:s + size]
        xs, ms = [], []
        for i in idx:
            img, mask = images[i], masks[i]
            if train:
                # Exposure, white balance, contrast curve and saturation of another camera.
                img = img.astype(np.float32) * rng.uniform(0.6, 1.4) * rng.uniform(0.85, 1.15, 3)
                img = 255.0 * (np.clip(img, 0, 255) / 255.0) ** rng.uniform(0.7, 1.4)
                grey = img.mean(axis=2, keepdims=True)
                img = grey + rng.uniform(0.7, 1.3) * (img - grey)
                img = np.clip(img, 0, 255).astype(np.uint8)
                if rng.random() < 0.5:
                    img, mask = img[:, ::-1].copy(), mask[:, ::-1].copy()
            xs.append(to_input(img))
            ms.append(mask)
        yield torch.from_numpy(np.stack(xs)), torch.from_numpy(targets(np.stack(ms)))[:, None]


def iou(logits, target):
    p = logits > 0
    t = target > 0.5
    return (p & t).sum().item(), (p | t).sum().item()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("data", nargs="+")
    ap.add_argument("--epochs", type=int, default=30)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--pos-weight", type=float, default=3.0)
    args = ap.parse_args()
    torch.manual_seed(args.seed)
    torch.set_num_threads(args.threads)
    rng = np.random.default_rng(args.seed)
    images = np.concatenate([np.load(d)["images"] for d in args.data])
    masks = np.concatenate([np.load(d)["masks"] for d in args.data])
    # The last tenth (whole runs: three frames each) checks the fit; it chooses nothing.
    split = (len(images) * 9 // 10) // 3 * 3
    net = HandMapNet()
    opt = torch.optim.Adam(net.parameters(), lr=3e-3, weight_decay=1e-5)
    sched = torch.optim.lr_scheduler.OneCycleLR(
        opt, max_lr=3e-3, total_steps=args.epochs * ((split + 31) // 32))
    loss_fn = nn.BCEWithLogitsLoss(pos_weight=torch.tensor(args.pos_weight))
    for epoch in range(args.epochs):
        net.train()
        total = 0.0
        for x, t in batches(images[:split], masks[:split], rng, 32, True):
            opt.zero_grad()
            loss = loss_fn(net(x), t)
            loss.backward()
            opt.step()
            sched.step()
            total += loss.item() * len(x)
        net.eval()
        inter = union = 0
        with torch.no_grad():
            for x, t in batches(images[split:], masks[split:], rng, 64, False):
                i, u = iou(net(x), t)
                inter += i
                union += u
        print(f"epoch {epoch + 1}: loss {total / split:.4f}, held-back IoU "
              f"{inter / max(union, 1):.3f}", file=sys.stderr, flush=True)
    net.eval()
    tmp = args.out + ".tmp"
    torch.onnx.export(net, torch.zeros(1, 3, 120, 160), tmp, input_names=["ycrcb"],
                      output_names=["logit"], opset_version=11)
    os.replace(tmp, args.out)


if __name__ == "__main__":
    main()
