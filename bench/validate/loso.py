"""Leave-one-subject-out figures of the planner's fitted weights (`make validate`, issue 26).

The objective's two weights that were chosen on the calibration lifts, the motion's discomfort
weight (`--discomfort-weight`, shipped 0.1) and the box's jerk weight (`--box-jerk-weight`,
shipped 0.05), are refitted on a grid for every calibration subject left out: the pair that
scores best on the other subjects' repetitions is then scored on the subject left out. The score
of a set of repetitions is the largest over the five joints of the median 20-stage sum of
squares over its target (twice the seed's Table 2 mean; 1 = on target, lower is better): the
acceptance targets hold joint by joint, so the weights are chosen for the joint that misses
most, not for the mean, which one joint's good fit can buy down while another misses. A pair
under which any training repetition does not plan is not chosen. The held-out figures of the
mean over the joints (the score used before) are reported beside them. The predicted-postures
variant only (the one a user gets). The grid's plans are the same `liftsim plan TASK` + `liftsim compare`
runs as validate.py's, with the two flags added.

A benchmark, not a test: it enforces nothing. `make validate` runs it and writes its section
into VALIDATION.md; run alone it prints the section.
"""

from __future__ import annotations

import json
import statistics
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import validate as v

DISCOMFORT_GRID = (0.05, 0.1, 0.2)
BOX_JERK_GRID = (0.0, 0.025, 0.05, 0.1, 0.2)
SHIPPED = (0.1, 0.05)


def plan_and_compare(liftsim: Path, out: Path, task: dict, stages: list[dict],
                     weights: tuple[float, float]) -> dict:
    """One repetition planned with `weights` (discomfort, box jerk): solved, and per joint
    the sum of squares [rad^2] against its measured stages."""
    d = out / task["rep"] / f"d{weights[0]:g}_j{weights[1]:g}"
    d.mkdir(parents=True, exist_ok=True)
    task_path = d / "task.toml"
    task_path.write_text(v.task_toml(task, "predicted", stages))
    motion = d / "measured_motion.csv"
    motion.write_text(v.motion_csv(task, stages))
    p = v.run([str(liftsim), "plan", str(task_path), "--no-suggest",
               "--discomfort-weight", str(weights[0]), "--box-jerk-weight", str(weights[1]),
               "-o", str(d)], d, 600.0)
    res = {"rep": task["rep"], "subject": task["subject"], "weights": weights,
           "solved": False, "ss": {}}
    if p["rc"] != 0 or not (d / "plan.json").is_file():
        return res
    m = v.run([str(liftsim), "compare", str(d / "plan.json"), str(motion), "--stages",
               str(v.STAGES), "--units", "deg", "--json"], d, 600.0)
    try:
        joints = json.loads(m["stdout"])["joints"]
        res["ss"] = {j: joints[j]["ssd_rad2"] for j in v.JOINTS}
        res["solved"] = True
    except (ValueError, KeyError, TypeError):
        pass
    return res


def medians(rows: list[dict]) -> dict:
    return {j: statistics.median(r["ss"][j] for r in rows) for j in v.JOINTS}


def ratios(rows: list[dict], targets: dict) -> list[float] | None:
    """Each joint's median over its target; None when a repetition did not plan."""
    if not rows or not all(r["solved"] for r in rows):
        return None
    m = medians(rows)
    return [m[j] / targets[j] for j in v.JOINTS]


def score(rows: list[dict], targets: dict) -> float:
    """Largest over joints of median / target; infinite when a repetition did not plan."""
    r = ratios(rows, targets)
    return float("inf") if r is None else max(r)


def mean_score(rows: list[dict], targets: dict) -> float:
    """Mean over joints of median / target (the score used before); infinite when a repetition
    did not plan."""
    r = ratios(rows, targets)
    return float("inf") if r is None else sum(r) / len(r)


def run_loso(liftsim: Path, out: Path, jobs: int) -> dict:
    t0 = time.monotonic()
    tasks, stages, seed = v.load_inputs()
    targets = {j: v.SSD_FACTOR * seed[j]["sum_of_squares_rad2"] for j in v.JOINTS}
    grid = [(d, j) for d in DISCOMFORT_GRID for j in BOX_JERK_GRID]
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        futs = [pool.submit(plan_and_compare, liftsim, out, t, stages[t["rep"]], w)
                for w in grid for t in tasks]
        runs = [f.result() for f in futs]
    by = {(r["rep"], r["weights"]): r for r in runs}
    subjects = sorted({t["subject"] for t in tasks})
    reps_of = {s: [t["rep"] for t in tasks if t["subject"] == s] for s in subjects}
    all_reps = [t["rep"] for t in tasks]

    def rows(reps, w):
        return [by[(r, w)] for r in reps]

    def chosen_without(s, by_score):
        """The pair `by_score` ranks best on every subject but `s`, and those repetitions."""
        train = [r for r in all_reps if r not in reps_of[s]]
        return min(grid, key=lambda w: by_score(rows(train, w), targets)), train

    in_sample = min(grid, key=lambda w: score(rows(all_reps, w), targets))
    folds = []
    held_rows = []
    for s in subjects:
        chosen, train = chosen_without(s, score)
        test = rows(reps_of[s], chosen)
        shipped = rows(reps_of[s], SHIPPED)
        held_rows += test
        folds.append({
            "subject": s,
            "repetitions": len(test),
            "chosen": chosen,
            "held_out_solved": sum(r["solved"] for r in test),
            "held_out_medians": medians([r for r in test if r["solved"]]) if any(
                r["solved"] for r in test) else None,
            "held_out_score": score(test, targets),
            "shipped_score": score(shipped, targets),
            "train_score": score(rows(train, chosen), targets),
        })
    solved_held = [r for r in held_rows if r["solved"]]
    by_mean = [r for s in subjects for r in rows(reps_of[s], chosen_without(s, mean_score)[0])
               if r["solved"]]
    return {
        "wall_s": round(time.monotonic() - t0, 1),
        "grid": {"discomfort_weight": DISCOMFORT_GRID, "box_jerk_weight": BOX_JERK_GRID},
        "targets": targets,
        "shipped": SHIPPED,
        "in_sample_best": in_sample,
        "in_sample_score": score(rows(all_reps, in_sample), targets),
        "shipped_score_all": score(rows(all_reps, SHIPPED), targets),
        "shipped_medians_all": medians(rows(all_reps, SHIPPED)) if all(
            r["solved"] for r in rows(all_reps, SHIPPED)) else None,
        "folds": folds,
        "held_out_solved": len(solved_held),
        "held_out_repetitions": len(held_rows),
        "held_out_medians": medians(solved_held) if solved_held else None,
        "held_out_medians_by_mean_score": medians(by_mean) if by_mean else None,
        "plans": len(runs),
        "plans_solved": sum(r["solved"] for r in runs),
    }


def fmt(x, nd=2):
    return "-" if x is None or x == float("inf") else f"{x:.{nd}f}"


def loso_markdown(res: dict) -> str:
    j5 = v.JOINTS
    w = lambda p: f"{p[0]:g} / {p[1]:g}"  # noqa: E731
    out = [
        "## Leave one subject out: the objective's weights",
        "",
        "The motion's discomfort weight and the box's jerk weight, chosen on these calibration "
        "lifts, refitted without each subject in turn on the grid discomfort "
        f"{', '.join(f'{x:g}' for x in res['grid']['discomfort_weight'])} x box jerk "
        f"{', '.join(f'{x:g}' for x in res['grid']['box_jerk_weight'])} "
        "(predicted postures; `bench/validate/loso.py`, "
        f"{res['plans']} plans, {res['plans_solved']} solved, {res['wall_s']} s). Score: the "
        "largest over the five joints of the median sum of squares over its target (lower is "
        "better, 1 = on target: every joint on target), as the acceptance targets hold joint "
        "by joint; a pair under which a training lift does not plan is not chosen.",
        "",
        f"- shipped weights (discomfort / box jerk) {w(res['shipped'])}: score "
        f"{fmt(res['shipped_score_all'])} on all subjects; best in-sample "
        f"{w(res['in_sample_best'])}: {fmt(res['in_sample_score'])}",
        f"- held out, each subject scored with the weights fitted without it: "
        f"{res['held_out_solved']} of {res['held_out_repetitions']} plan; median sums of "
        "squares [rad^2] " + ", ".join(
            f"{j} {fmt((res['held_out_medians'] or {}).get(j))}" for j in j5),
        "- the same with the weights chosen by the mean over the joints instead (the score used "
        "before): " + ", ".join(
            f"{j} {fmt((res['held_out_medians_by_mean_score'] or {}).get(j))}" for j in j5),
        "",
        "| subject left out | weights fitted without it | score on the others | score on it "
        "| shipped weights' score on it | " + " | ".join(f"{j} held out [rad^2]" for j in j5)
        + " |",
        "|---|---|---:|---:|---:|" + "---:|" * len(j5),
    ]
    for fo in res["folds"]:
        m = fo["held_out_medians"] or {}
        out.append(
            f"| {fo['subject']} | {w(fo['chosen'])} | {fmt(fo['train_score'])} | "
            f"{fmt(fo['held_out_score'])} | {fmt(fo['shipped_score'])} | "
            + " | ".join(fmt(m.get(j)) for j in j5) + " |")
    out.append("")
    return "\n".join(out)


if __name__ == "__main__":
    import sys
    res = run_loso(v.ROOT / "target" / "release" / "liftsim", v.ROOT / "out" / "validate" / "loso",
                   2)
    print(json.dumps(res, indent=2) if "--json" in sys.argv else loso_markdown(res))
