#!/usr/bin/env bash
# `make peers`: liftsim against the tools a user would use instead, on the same work, in one
# run; writes BENCHMARKS.md. Outside `make test`: it downloads Python packages (pinned) into
# bench/.venv/ (git-ignored) and takes minutes.
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD
OUT=bench/out
LIFTSIM=target/release/liftsim
TASKS=(default paper_fk_a paper_fk_b paper_fs_a paper_fs_b)
REPEATS=${REPEATS:-3}

venv() { # venv NAME PACKAGES...
  local dir=bench/.venv/$1; shift
  if [ ! -x "$dir/bin/python" ] || ! "$dir/bin/python" -c "import sys" 2>/dev/null; then
    python3 -m venv "$dir"
  fi
  if ! "$dir/bin/pip" install -q --disable-pip-version-check "$@"; then
    echo "make peers: could not install $* into $dir (is PyPI reachable?)" >&2
    exit 1
  fi
}
venv peers mujoco==3.17.0 pin==4.1.0 casadi==3.8.2
venv opensim opensim==4.6

cargo build --release --quiet
mkdir -p "$OUT"
for t in "${TASKS[@]}"; do
  d=$OUT/$t
  rm -rf "$d"; mkdir -p "$d"
  for r in $(seq 1 "$REPEATS"); do
    "$LIFTSIM" plan "data/tasks/$t.toml" -o "$d/run$r" >/dev/null
  done
  cp "$d/run1/plan.json" "$d/plan.json"
  bench/.venv/peers/bin/python -c "import json,sys; json.dump(json.load(open(sys.argv[1]))['task'], open(sys.argv[2],'w'))" \
    "$d/plan.json" "$d/task.json"
  "$LIFTSIM" model --task "$d/task.json" --format all -o "$d/model" >/dev/null
  bench/.venv/peers/bin/python bench/peers/id_crosscheck.py "$d/plan.json" "$d/model" "$d/id.json"
  # The same task with constant strength, against CasADi + IPOPT on the same formulation.
  c=$d/constant
  for r in $(seq 1 "$REPEATS"); do
    "$LIFTSIM" plan "data/tasks/$t.toml" --constant-strength --discomfort-weight 0 --box-jerk-weight 0 -o "$c/run$r" >/dev/null
  done
  bench/.venv/peers/bin/python -c "import json,sys; json.dump(json.load(open(sys.argv[1]))['task'], open(sys.argv[2],'w'))" \
    "$c/run1/plan.json" "$c/task.json"
  "$LIFTSIM" model --task "$c/task.json" --format all -o "$c/model" >/dev/null
  bench/.venv/peers/bin/python bench/peers/casadi_lift.py "$c/run1/plan.json" "$c/model" "$c/casadi.json" \
    --repeats "$REPEATS" >/dev/null
done
# OpenSim Moco on one lift (a solve takes minutes): FK-A, whose destination has no surface, so
# that liftsim's clearance rows, which Moco lacks, matter least.
MOCO_TASK=${MOCO_TASK:-paper_fk_a}
c=$OUT/$MOCO_TASK/constant
bench/.venv/opensim/bin/python bench/peers/moco_lift.py "$c/run1/plan.json" "$c/model/liftsim.osim" \
  "$c/moco.json" >/dev/null
# Moco's solution imported and checked in MuJoCo, beside the check of liftsim's own plan (check
# exits 1 when a check fails: that is a result here, not an error).
if [ -f "$c/moco_solution.sto" ]; then
  rm -rf "$c/moco_import"
  "$LIFTSIM" import "$c/moco_solution.sto" --task "$c/task.json" --constant-strength \
    -o "$c/moco_import" > "$c/moco_import.txt"
  "$LIFTSIM" check "$c/moco_import/plan.json" > "$c/moco_import/check.txt" || true
  "$LIFTSIM" simulate "$c/moco_import/plan.json" --foot-contacts-only -o "$c/moco_import/foot_only" \
    > "$c/moco_import/foot_only.txt"
  "$LIFTSIM" check "$c/run1/plan.json" > "$c/run1/check.txt" || true
fi
bench/.venv/peers/bin/python bench/peers/write_benchmarks.py "$OUT" "${TASKS[@]}" > BENCHMARKS.md.partial
mv BENCHMARKS.md.partial BENCHMARKS.md
echo "make peers: wrote $ROOT/BENCHMARKS.md"
