#!/usr/bin/env python3
"""Writes the twenty 0.9 m-row fields of this report: 6 rows, 15 m, crops every 0.25-0.35 m with
+-5 cm sowing scatter (uniform), 120 weeds anywhere between the outer rows. Usage:
make_fields.py OUTDIR (files narrow09_1.csv .. narrow09_20.csv, field seeds 101..120)."""
import os
import random
import sys


def field(path, spacing, rows, length, step_lo, step_hi, jitter, weeds, seed):
    r = random.Random(seed)
    out = ["x,y,kind,radius,row"]
    for k in range(rows):
        y0 = -spacing / 2 + k * spacing
        x = 0.0
        while x <= length:
            out.append(f"{x:.3f},{y0 + r.uniform(-jitter, jitter):.3f},crop,0.02,{k}")
            x += r.uniform(step_lo, step_hi)
    for _ in range(weeds):
        y = r.uniform(-spacing / 2, -spacing / 2 + (rows - 1) * spacing)
        out.append(f"{r.uniform(0, length):.3f},{y:.3f},weed,0.01,")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    out_dir = sys.argv[1]
    os.makedirs(out_dir, exist_ok=True)
    for s in range(1, 21):
        field(os.path.join(out_dir, f"narrow09_{s}.csv"), 0.9, 6, 15, 0.25, 0.35, 0.05, 120, 100 + s)
