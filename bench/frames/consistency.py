#!/usr/bin/env python3
"""How much a lift's plan depends on its frame count: a sample of a study's tasks planned at
two frame counts, their statuses and objectives compared task by task.

    python3 bench/frames/consistency.py                      # 60 against 250 frames
    python3 bench/frames/consistency.py --frames 60 1000 --every 20

The tasks come from `liftsim sweep SPEC` (default data/sweeps/population_1000.toml): every
`--every`-th task from the third (the first when `--every` is 1 or 2), with `frames` set to each count; each set is planned and
checked by `liftsim batch --jobs 2`. Prints how many solve at each count, which solve at only
one, how many objectives agree within 1 % and 5 %, and the largest differences. Issue 15 asks
for the same status and an objective within 1 % of the 60-frame one at finer frames.

It is a benchmark, not a test: it enforces no threshold and exits 0 whatever the figures; 2
when it cannot run (missing binary or sweep file, bad options). Python 3 standard library.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def fail(message: str) -> None:
    print(f"consistency.py: {message}", file=sys.stderr)
    sys.exit(2)


def run(args: list[str]) -> None:
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode != 0:
        fail(f"{' '.join(args)} exited {done.returncode}: {done.stderr.strip()[-400:]}")


def summary(folder: str) -> dict[str, dict]:
    with open(os.path.join(folder, "summary.jsonl")) as f:
        return {row["id"]: row for row in map(json.loads, f)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sweep", default=os.path.join(ROOT, "data/sweeps/population_1000.toml"))
    parser.add_argument("--frames", type=int, nargs=2, default=[60, 250], metavar=("COARSE", "FINE"))
    parser.add_argument("--every", type=int, default=10, help="take every N-th task (default 10)")
    parser.add_argument("--binary", default=os.path.join(ROOT, "target/release/liftsim"))
    parser.add_argument("--keep", help="folder to keep the batch outputs in (default: a temporary one)")
    a = parser.parse_args()
    if not os.path.isfile(a.binary):
        fail(f"no liftsim binary at {a.binary}: run `make build` first, or give --binary")
    if not os.path.isfile(a.sweep):
        fail(f"no sweep file at {a.sweep}")
    if a.every < 1 or min(a.frames) < 5:
        fail("--every must be at least 1 and each frame count at least 5")

    work = a.keep or tempfile.mkdtemp(prefix="liftsim-frames-")
    os.makedirs(work, exist_ok=True)
    tasks = os.path.join(work, "tasks.jsonl")
    run([a.binary, "sweep", a.sweep, "-o", tasks])
    with open(tasks) as f:
        sample = [json.loads(line) for i, line in enumerate(f) if i % a.every == 2 % a.every]
    results = []
    for frames in a.frames:
        path = os.path.join(work, f"tasks_{frames}.jsonl")
        with open(path, "w") as f:
            for task in sample:
                f.write(json.dumps({**task, "frames": frames}) + "\n")
        out = os.path.join(work, f"batch_{frames}")
        shutil.rmtree(out, ignore_errors=True)
        run([a.binary, "batch", path, "-o", out, "--jobs", "2"])
        results.append(summary(out))

    coarse, fine = results
    (nc, nf) = a.frames
    solved = [{k for k, r in s.items() if r["status"] == "solved"} for s in results]
    both = sorted(solved[0] & solved[1])
    print(f"{len(sample)} tasks of {a.sweep} (one in {a.every}), at {nc} and {nf} frames")
    print(f"solved: {len(solved[0])} at {nc} frames, {len(solved[1])} at {nf}")
    print(f"solved only at {nc}: {sorted(solved[0] - solved[1]) or 'none'}")
    print(f"solved only at {nf}: {sorted(solved[1] - solved[0]) or 'none'}")
    if not both:
        return
    change = {k: fine[k]["objective_s"] / coarse[k]["objective_s"] - 1.0 for k in both}
    within = lambda share: sum(abs(v) <= share for v in change.values())
    print(
        f"objectives of the {len(both)} solved at both: {within(0.01)} within 1 %, "
        f"{within(0.05)} within 5 %; median change {100 * statistics.median(change.values()):+.1f} %"
    )
    print(f"plan time: {sum(r['plan_time_s'] for r in coarse.values()):.1f} s at {nc} frames, "
          f"{sum(r['plan_time_s'] for r in fine.values()):.1f} s at {nf}")
    print("largest changes (objective at {} frames against {}):".format(nf, nc))
    for k in sorted(both, key=lambda k: -abs(change[k]))[:10]:
        print(f"  {k}: {coarse[k]['objective_s']:.4f} -> {fine[k]['objective_s']:.4f} s "
              f"({100 * change[k]:+.1f} %)")
    if not a.keep:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
