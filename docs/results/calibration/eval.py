#!/usr/bin/env python3
"""Acceptance of the mount calibration: per seed, truth vs estimate, and the paper fields' runs
unperturbed (base) / perturbed (pert) / calibrated with the mean anchor (cal) / with the measured
anchor (calm) / the true mounts given (true); see docs/results/calibration.md."""
import json, math, os, re, subprocess, sys
from concurrent.futures import ThreadPoolExecutor
B = os.environ.get("B", "build/release/bin")
W = os.environ.get("W", "out/calibration")
seeds = [int(s) for s in sys.argv[1].split(",")]
conds = sys.argv[2].split(",") if len(sys.argv) > 2 else ["base", "pert", "cal", "calm"]
fields = ["engrais1", "engrais2", "engrais3", "engrais4"]

def truth(s):
    t = open(f"{W}/s{s}/truth.txt").read()
    nums = [float(x) for x in re.findall(r"\(([^)]*)\)", t)[0].split(",")] + \
           [float(x) for x in re.findall(r"\(([^)]*)\)", t)[1].split(",")]
    return nums  # fx, fy, fyaw, bx, by, byaw

def calibrate_measured(s):
    tr = truth(s)
    mean = 0.5 * (tr[1] + tr[4])
    out = f"{W}/s{s}/calm.yaml"
    if not os.path.exists(out):
        subprocess.run(["nice", "-n", "10", f"{B}/engrais-calibrate", "--recording", f"{W}/s{s}/rec.mcap",
                        "--anchor-offset", f"{mean:.6f}", "--overlay", out], check=True, capture_output=True)
    return out

def true_overlay(s):
    tr = truth(s)
    out = f"{W}/s{s}/true.yaml"
    open(out, "w").write("components:\n  selector:\n    parameters:\n      lidars:\n"
        f"        front: {{x: {tr[0]}, y: {tr[1]}, yaw: {tr[2]}}}\n"
        f"        back: {{x: {tr[3]}, y: {tr[4]}, yaw: {tr[5]}}}\n")
    return out

def run(s, f, c):
    d = f"{W}/s{s}/{c}_{f}"
    if os.path.exists(d + "/summary.json"):
        return
    args = ["nice", "-n", "10", f"{B}/engrais-sim", "--field", f, "--seed", str(s), "--out", d]
    if c != "base": args += ["--overlay", "launch_cfg/overlays/mount_error.yaml"]
    if c == "cal": args += ["--overlay", f"{W}/s{s}/cal.yaml"]
    if c == "calm": args += ["--overlay", calibrate_measured(s)]
    if c == "true": args += ["--overlay", true_overlay(s)]
    subprocess.run(args, check=True, capture_output=True)

jobs = [(s, f, c) for s in seeds for c in conds for f in fields]
with ThreadPoolExecutor(2) as pool:
    list(pool.map(lambda j: run(*j), jobs))
