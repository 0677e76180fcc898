#!/usr/bin/env python3
"""The largest joint speed, acceleration and jerk of the measured calibration lifts, per joint,
as `make validate` imports them (markers low-passed at 6 Hz, `out/validate/trials/*/plan.json`):
the evidence behind `data/body/derivative_bounds.csv`. The jerk is the central difference of the
imported acceleration (100 Hz samples). Run `make validate` first."""
import glob
import json
import math
import sys
from pathlib import Path

JOINTS = ("ankle", "knee", "hip", "shoulder", "elbow")


def peaks(plan_path):
    frames = json.loads(Path(plan_path).read_text())["frames"]
    t = [f["t"] for f in frames]
    out = []
    for j in range(len(JOINTS)):
        v = max(abs(f["qd"][j]) for f in frames)
        a = max(abs(f["qdd"][j]) for f in frames)
        qdd = [f["qdd"][j] for f in frames]
        jerk = max(abs(qdd[i + 1] - qdd[i - 1]) / (t[i + 1] - t[i - 1])
                   for i in range(1, len(frames) - 1))
        out.append(tuple(math.degrees(x) for x in (v, a, jerk)))
    return out


def main():
    root = Path(__file__).resolve().parents[2]
    plans = sorted(glob.glob(str(root / "out/validate/trials/*/plan.json")))
    if not plans:
        sys.exit("no imported trials under out/validate/trials: run `make validate` first")
    best = {j: [(0.0, ""), (0.0, ""), (0.0, "")] for j in JOINTS}
    for p in plans:
        rep = Path(p).parent.name
        for j, values in zip(JOINTS, peaks(p)):
            for k, x in enumerate(values):
                if x > best[j][k][0]:
                    best[j][k] = (x, rep)
    print(f"{len(plans)} measured lifts; largest per joint (trial):")
    print("joint,velocity_deg_s,acceleration_deg_s2,jerk_deg_s3")
    for j in JOINTS:
        print(j + "," + ",".join(f"{x:.0f} ({rep})" for x, rep in best[j]))


if __name__ == "__main__":
    main()
