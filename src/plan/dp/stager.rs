//! One stage of the dynamic programme: the objective and violation of a candidate state, and
//! the joints' ranges the candidates are drawn within.

use super::*;

pub(super) struct Stager<'p, 'a> {
    pub(super) problem: &'p LiftProblem<'a>,
    pub(super) settings: &'p DpSettings,
    pub(super) times: Vec<f64>,
    pub(super) frame: Vec<usize>,
    pub(super) weights: Vec<f64>,
    pub(super) dt: f64,
    pub(super) rom: [(f64, f64); JOINT_COUNT],
    pub(super) jerk_free_end: bool,
    pub(super) evaluations: Cell<usize>,
}

impl Stager<'_, '_> {
    /// Weighted objective [s] and violation [-] of stage `i` at the given state.
    pub(super) fn state(
        &self,
        i: usize,
        q: Posture,
        qd: Posture,
        qdd: Posture,
        qddd: Posture,
    ) -> (f64, f64) {
        self.evaluations.set(self.evaluations.get() + 1);
        let (rate, c) = self
            .problem
            .state_terms(self.frame[i], self.times[i], [q, qd, qdd, qddd]);
        let tol = self.settings.tolerance;
        let mut v = 0.0;
        for &x in &c {
            if x.is_finite() {
                v += (x - tol).max(0.0);
            } else {
                v += 1e6;
            }
        }
        if rate.is_finite() {
            (rate * self.weights[i], v)
        } else {
            (0.0, v + 1e6)
        }
    }

    /// Cost of the link `(a, b) -> (b, c)`: interior stage `i` (posture `b`, `a` at `i-1`,
    /// `c` at `i+1`, `z` at `i-2` if `i >= 2`), plus stage 0 when `i == 1` and the last stage
    /// when `i + 1` is last. Returns (objective [s], violation [-]).
    pub(super) fn link(
        &self,
        i: usize,
        z: Option<&Posture>,
        a: &Posture,
        b: &Posture,
        c: &Posture,
    ) -> (f64, f64) {
        let dt = self.dt;
        let (dt2, dt3) = (dt * dt, dt * dt * dt);
        let start_jerk = |q0: &Posture, q1: &Posture, q2: &Posture| {
            combine(|j| 1.5 * (q2[j] - 4.0 * q1[j] + 3.0 * q0[j]) / dt3)
        };
        let qd = combine(|j| (c[j] - a[j]) / (2.0 * dt));
        let qdd = combine(|j| (c[j] - 2.0 * b[j] + a[j]) / dt2);
        let qddd = match z {
            Some(z) => combine(|j| (c[j] - 3.0 * b[j] + 3.0 * a[j] - z[j]) / dt3),
            None => start_jerk(a, b, c),
        };
        let (mut o, mut v) = self.state(i, *b, qd, qdd, qddd);
        if i == 1 {
            let qdd0 = combine(|j| (4.0 * b[j] - 3.5 * a[j] - 0.5 * c[j]) / dt2);
            let (o0, v0) = self.state(0, *a, [0.0; JOINT_COUNT], qdd0, start_jerk(a, b, c));
            o += o0;
            v += v0;
        }
        let last = self.times.len() - 1;
        if i + 1 == last {
            let jerk = if self.jerk_free_end {
                [0.0; JOINT_COUNT]
            } else {
                combine(|j| 6.0 * (c[j] - b[j]) / dt3)
            };
            let zero = [0.0; JOINT_COUNT];
            let (o1, v1) = self.state(last, *c, zero, zero, jerk);
            o += o1;
            v += v1;
        }
        (o, v)
    }

    /// One DP over `cands` (stage 0 and the last stage with one candidate each). Links whose
    /// cost reaches `bound` are not extended.
    pub(super) fn run(&self, cands: &[Vec<Posture>], bound: f64) -> DpTable {
        let s = cands.len();
        let n: Vec<usize> = cands.iter().map(Vec::len).collect();
        let penalty = self.settings.penalty;
        let mut stages: Vec<Vec<DpNode>> = Vec::with_capacity(s);
        let reached = |candidate: usize, angles_rad: Posture, back| DpNode {
            candidate,
            angles_rad,
            cost: 0.0,
            objective_s: 0.0,
            violation: 0.0,
            back,
        };
        stages.push(vec![reached(0, cands[0][0], None)]);
        stages.push(
            (0..n[1])
                .map(|b| reached(b, cands[1][b], Some(0)))
                .collect(),
        );
        for i in 1..s - 1 {
            let (np, ni, nn) = (n[i - 1], n[i], n[i + 1]);
            let prev = &stages[i];
            let mut next: Vec<DpNode> = (0..ni * nn)
                .map(|idx| DpNode {
                    candidate: idx % nn,
                    angles_rad: cands[i + 1][idx % nn],
                    cost: f64::INFINITY,
                    objective_s: f64::INFINITY,
                    violation: f64::INFINITY,
                    back: None,
                })
                .collect();
            for b in 0..ni {
                let mut order: Vec<usize> =
                    (0..np).filter(|&a| prev[a * ni + b].cost < bound).collect();
                order.sort_by(|&x, &y| prev[x * ni + b].cost.total_cmp(&prev[y * ni + b].cost));
                for c in 0..nn {
                    let target = b * nn + c;
                    let mut best = bound;
                    for &a in &order {
                        let node = &prev[a * ni + b];
                        if node.cost >= best {
                            break;
                        }
                        let z = if i >= 2 {
                            node.back.map(|bk| &cands[i - 2][bk / np])
                        } else {
                            None
                        };
                        let (o, v) =
                            self.link(i, z, &cands[i - 1][a], &cands[i][b], &cands[i + 1][c]);
                        let cost = node.cost + o + penalty * v;
                        if cost < best {
                            best = cost;
                            let t = &mut next[target];
                            t.cost = cost;
                            t.objective_s = node.objective_s + o;
                            t.violation = node.violation + v;
                            t.back = Some(a * ni + b);
                        }
                    }
                }
            }
            stages.push(next);
        }
        DpTable {
            times_s: self.times.clone(),
            stages,
        }
    }

    /// Objective [s] and violation [-] of a whole path (one posture per stage), the jerk from
    /// the path's own postures.
    pub(super) fn path_cost(&self, path: &[Posture]) -> (f64, f64) {
        let (mut o, mut v) = (0.0, 0.0);
        for i in 1..path.len() - 1 {
            let z = if i >= 2 { Some(&path[i - 2]) } else { None };
            let (oi, vi) = self.link(i, z, &path[i - 1], &path[i], &path[i + 1]);
            o += oi;
            v += vi;
        }
        (o, v)
    }

    /// Prints the violated rows of every stage of `path` to standard error.
    pub(super) fn report(&self, path: &[Posture]) {
        let last = path.len() - 1;
        for i in 0..=last {
            let dt = self.dt;
            let (a, b) = (if i > 0 { path[i - 1] } else { path[1] }, path[i]);
            let c = if i < last { path[i + 1] } else { path[i - 1] };
            let end = if i == last { 0.0 } else { 1.0 };
            let qd = combine(|j| end * (c[j] - a[j]) / (2.0 * dt));
            let qdd = combine(|j| end * (c[j] - 2.0 * b[j] + a[j]) / (dt * dt));
            let (rate, cv) = self.problem.state_terms(
                self.frame[i],
                self.times[i],
                [b, qd, qdd, [0.0; JOINT_COUNT]],
            );
            let (first, _) = self.problem.frame_rows(self.frame[i]);
            let bad: Vec<String> = cv
                .iter()
                .enumerate()
                .filter(|(_, &v)| v > self.settings.tolerance)
                .map(|(r, v)| format!("{} {v:.3}", self.problem.rows()[first + r].family))
                .collect();
            eprintln!(
                "  stage {i:2} t {:.3} rate {rate:.3} q {:?} {}",
                self.times[i],
                b.map(|v| (v.to_degrees() * 10.0).round() / 10.0),
                bad.join(", ")
            );
        }
    }

    pub(super) fn clip(&self, q: Posture) -> Posture {
        combine(|j| q[j].clamp(self.rom[j].0, self.rom[j].1))
    }
}

/// The range of motion [rad] of each joint, read from frame 0's rows.
pub(super) fn range_of_motion(problem: &LiftProblem) -> [(f64, f64); JOINT_COUNT] {
    let (first, count) = problem.frame_rows(0);
    let rows = &problem.rows()[first..first + count];
    let find = |fam: String, default: f64| {
        rows.iter()
            .find(|r| r.family == fam)
            .map_or(default, |r| r.limit)
    };
    combine_pairs(|j| {
        let name = JointId::ALL[j].name();
        (
            find(format!("range_of_motion.{name}.min"), -std::f64::consts::PI),
            find(format!("range_of_motion.{name}.max"), std::f64::consts::PI),
        )
    })
}

pub(super) fn combine_pairs(f: impl Fn(usize) -> (f64, f64)) -> [(f64, f64); JOINT_COUNT] {
    std::array::from_fn(f)
}
