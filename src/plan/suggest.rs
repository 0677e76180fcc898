//! The smallest change of one task variable that makes an infeasible lift feasible, found by
//! the planner itself: for each variable that can relax the binding limit, tasks changed by
//! growing steps are planned until one solves, and the boundary between the last failing and
//! the first solving value is then bisected to the variable's resolution. Every suggested value
//! was planned and solved.

use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::time::Instant;

use rayon::prelude::*;

use crate::error::Result;
use crate::plan::diagnosis::{Cause, Diagnosis};
use crate::plan::planner::{plan_task, Plan, PlanOptions};
use crate::plan::step::plan_step;
use crate::plan::task_change::{TaskChange, TaskVariable};
use crate::task::Task;

/// How many changed tasks a search may plan in all, and in one direction: a task that no
/// nearby change rescues costs about this many failed plans (milliseconds for a refused
/// posture, seconds for a failed lift solve).
pub const MAX_PROBES: usize = 64;
/// See [`MAX_PROBES`]: the steps of one direction and its bisection.
pub const MAX_PROBES_PER_DIRECTION: usize = 10;

/// A direction stops stepping once the change that last failed in it is this many times the
/// smallest change found so far: what it could still find is no smaller than that, and only
/// alternatives up to twice the smallest are worth reporting.
const ALTERNATIVE_SIZE_RATIO: f64 = 2.0;

/// The lowest surface a change may suggest [m]: a pallet's height (EUR pallet 0.144 m) less a
/// few centimetres; below it only the floor.
pub const MIN_SURFACE_HEIGHT_M: f64 = 0.10;

/// A direction in which a variable may relax a limit: the variable and the sign of its change.
type Direction = (TaskVariable, f64);

/// The directions worth trying for a cause, most promising first.
fn directions_for(cause: Cause) -> Vec<Direction> {
    use TaskVariable::*;
    let nearer_lower = [
        (OriginDistance, -1.0),
        (DestinationDistance, -1.0),
        (DestinationHeight, -1.0),
        (OriginHeight, 1.0),
    ];
    let both_ways = [
        (OriginDistance, -1.0),
        (OriginDistance, 1.0),
        (DestinationDistance, -1.0),
        (DestinationDistance, 1.0),
        (DestinationHeight, -1.0),
        (DestinationHeight, 1.0),
        (OriginHeight, 1.0),
    ];
    match cause {
        Cause::Speed | Cause::Convergence => vec![(Duration, 1.0), (Load, -1.0)],
        // The back's compression grows with the load and with its reach in front of L5/S1:
        // a lighter box, one nearer and higher, more time (less inertial load).
        // A step towards the destination shortens the reach there, as people do.
        Cause::Strength | Cause::Balance | Cause::Back => {
            let mut d = vec![(Load, -1.0), (Duration, 1.0)];
            d.extend(nearer_lower);
            d.push((StepLength, 1.0));
            d
        }
        Cause::RangeOfMotion | Cause::Clearance | Cause::Posture | Cause::Workstation => {
            let mut d = both_ways.to_vec();
            d.push((Load, -1.0));
            if cause != Cause::Clearance {
                d.push((StepLength, 1.0));
            }
            d
        }
    }
}

/// The directions for every cause the diagnosis names (its own first, then those of the other
/// limits the best motion found breaks), each once: the limit the solver calls binding is
/// only the one furthest past its bound when it stopped, and another may be the one a change
/// relieves most cheaply.
fn directions(diagnosis: &Diagnosis) -> Vec<Direction> {
    let mut causes = vec![diagnosis.cause];
    causes.extend(
        diagnosis
            .limits
            .iter()
            .map(|l| Cause::of_family(&l.constraint)),
    );
    let mut out: Vec<Direction> = Vec::new();
    for c in causes {
        for d in directions_for(c) {
            if !out.contains(&d) {
                out.push(d);
            }
        }
    }
    out
}

/// The values tried in a direction, growing, before bisection [unit].
fn steps(task: &Task, (variable, sign): Direction) -> Vec<f64> {
    let v = variable.value(task);
    let raw: Vec<f64> = match variable {
        TaskVariable::Load => [0.1, 0.25, 0.5, 0.75]
            .iter()
            .map(|f| v * (1.0 - f))
            .collect(),
        TaskVariable::Duration => [0.1, 0.25, 0.5, 1.0, 2.0]
            .iter()
            .map(|f| v * (1.0 + f))
            .collect(),
        TaskVariable::OriginDistance | TaskVariable::DestinationDistance => {
            let mut xs: Vec<f64> = [0.03, 0.08, 0.15, 0.3, 0.6, 1.2]
                .iter()
                .map(|d| v + sign * d)
                .chain(clearing_distance(task, variable))
                .filter(|x| (x - v) * sign > 0.0)
                .collect();
            xs.sort_by(|a, b| ((a - v) * sign).total_cmp(&((b - v) * sign)));
            xs
        }
        TaskVariable::OriginHeight | TaskVariable::DestinationHeight => [0.05, 0.1, 0.2, 0.4, 0.8]
            .iter()
            .map(|d| v + sign * d)
            .collect(),
        TaskVariable::StepLength => [0.15, 0.3, 0.45, 0.6]
            .iter()
            .map(|d| v + sign * d)
            .collect(),
    };
    let res = variable.resolution();
    let is_height = matches!(
        variable,
        TaskVariable::OriginHeight | TaskVariable::DestinationHeight
    );
    let mut out: Vec<f64> = Vec::new();
    for x in raw {
        let mut x = (x / res).round() * res;
        if is_height && x > 0.0 && x < MIN_SURFACE_HEIGHT_M {
            x = MIN_SURFACE_HEIGHT_M;
        }
        if (x - v) * sign > 0.5 * res && !out.iter().any(|o| (o - x).abs() < 0.5 * res) {
            out.push(x);
        }
    }
    out
}

/// Where a station must be for its surface to stop overhanging the box resting at the other
/// one (front edge `clearance_m` in front of the box's far face), or the box to come out from
/// under the other surface: the step that removes an overhang, which the growing steps may
/// jump over.
fn clearing_distance(task: &Task, variable: TaskVariable) -> Option<f64> {
    let c = &task.container;
    let clearance = crate::plan::problem::ProblemSettings::default().clearance_m;
    let half = 0.5 * c.width_m;
    let (moved, other, moving_surface) = match variable {
        TaskVariable::DestinationDistance => (&task.destination, &task.origin, true),
        TaskVariable::OriginDistance => (&task.origin, &task.destination, true),
        _ => return None,
    };
    // The moved station's surface over the other box: push its front edge past the box.
    if moving_surface && moved.has_surface() && moved.surface_height_m > other.surface_height_m {
        let far_face = other.distance_m + half;
        let front = moved.front_edge_x_m(c);
        if front < far_face + clearance {
            return Some(moved.distance_m + (far_face + clearance - front) + 0.005);
        }
    }
    // The other station's surface over the moved box: bring the box out in front of it.
    if other.has_surface() && other.surface_height_m > moved.surface_height_m {
        let front = other.front_edge_x_m(c);
        let far_face = moved.distance_m + half;
        if front < far_face + clearance {
            return Some(front - clearance - half - 0.005);
        }
    }
    None
}

/// Shared state of one search: the probe budget and the smallest change found so far.
struct Search {
    probes: AtomicUsize,
    best_size_bits: AtomicU64,
}

impl Search {
    fn best_size(&self) -> f64 {
        f64::from_bits(self.best_size_bits.load(Ordering::Relaxed))
    }

    fn offer(&self, size: f64) {
        let _ = self
            .best_size_bits
            .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |b| {
                (size < f64::from_bits(b)).then_some(size.to_bits())
            });
    }

    /// Plans `task` if the budget allows: `None` when it is spent.
    fn probe(&self, task: &Task, options: &PlanOptions) -> Option<bool> {
        if self.probes.fetch_add(1, Ordering::Relaxed) >= MAX_PROBES {
            return None;
        }
        Some(plans(task, options))
    }
}

/// Whether `task` plans: as one lift, or with its step ([`plan_step`]).
fn plans(task: &Task, options: &PlanOptions) -> bool {
    if task.step.is_some() {
        plan_step(task, options).is_ok_and(|p| p.is_solved())
    } else {
        plan_task(task, options).is_ok_and(|p| p.is_solved())
    }
}

/// The smallest verified change in one direction, if any within its steps and the budget.
fn search_direction(
    task: &Task,
    options: &PlanOptions,
    direction: Direction,
    search: &Search,
) -> Option<TaskChange> {
    let (variable, _) = direction;
    let from = variable.value(task);
    let change = |to: f64| TaskChange {
        variable,
        from,
        to,
        verified: true,
    };
    let admissible = |to: f64| {
        let is_height = matches!(
            variable,
            TaskVariable::OriginHeight | TaskVariable::DestinationHeight
        );
        // A surface is the floor or a platform a box can stand on, not a sliver over the feet.
        if is_height && to > 0.0 && to < MIN_SURFACE_HEIGHT_M {
            return false;
        }
        let t = variable.with_value(task, to);
        t.validate().is_ok() && crate::plan::limits::task_model(&t).is_ok()
    };
    let mut failing = from;
    let mut solving = None;
    let mut probes = 0;
    let mut probe = |to: f64| {
        probes += 1;
        if probes > MAX_PROBES_PER_DIRECTION {
            return None;
        }
        search.probe(&variable.with_value(task, to), options)
    };
    for to in steps(task, direction) {
        if change(failing).size(task) >= ALTERNATIVE_SIZE_RATIO * search.best_size() {
            return None;
        }
        if !admissible(to) {
            break;
        }
        if probe(to)? {
            solving = Some(to);
            break;
        }
        failing = to;
    }
    let mut solving = solving?;
    // Bisect to the resolution: `failing` fails (or is the task's own value), `solving` solves.
    let res = variable.resolution();
    while (solving - failing).abs() > 1.5 * res {
        let mid = ((0.5 * (failing + solving)) / res).round() * res;
        if (mid - failing).abs() < 0.5 * res || (mid - solving).abs() < 0.5 * res {
            break;
        }
        if !admissible(mid) {
            failing = mid;
            continue;
        }
        match probe(mid) {
            Some(true) => solving = mid,
            Some(false) => failing = mid,
            None => break,
        }
    }
    let found = change(solving);
    search.offer(found.size(task));
    Some(found)
}

/// Fills `diagnosis.change`, `alternatives` and `search` for `task`, which did not plan with
/// `options`: every direction that can relax its cause, searched in parallel.
pub fn suggest_changes(task: &Task, options: &PlanOptions, diagnosis: &mut Diagnosis) {
    let started = Instant::now();
    let search = Search {
        probes: AtomicUsize::new(0),
        best_size_bits: AtomicU64::new(f64::INFINITY.to_bits()),
    };
    // A geometric refusal carries its own change: verify it first, and if the changed task
    // still does not plan, go on in the same direction from there.
    let mut found: Vec<TaskChange> = Vec::new();
    if let Some(c) = diagnosis.change.filter(|c| !c.verified) {
        if search.probe(&c.apply(task), options) == Some(true) {
            diagnosis.change = Some(TaskChange {
                verified: true,
                ..c
            });
            diagnosis.search = format!(
                "the change was planned and solved in {:.1} s",
                started.elapsed().as_secs_f64()
            );
            return;
        }
        let onward = (c.variable, (c.to - c.from).signum());
        if let Some(further) = search_direction(&c.apply(task), options, onward, &search) {
            let from_task = TaskChange {
                from: c.from,
                ..further
            };
            search.offer(from_task.size(task));
            found.push(from_task);
        }
    }
    let mut dirs = directions(diagnosis);
    // A step forward helps only a destination farther out than the origin (a lift away from
    // the body); between two held places there is nothing to step between.
    let may_step = task.destination.distance_m > task.origin.distance_m
        && !task.origin.held
        && !task.destination.held;
    dirs.retain(|&(v, _)| v != TaskVariable::StepLength || may_step);
    found.extend(
        dirs.par_iter()
            .filter_map(|&d| search_direction(task, options, d, &search))
            .collect::<Vec<_>>(),
    );
    found.sort_by(|a, b| a.size(task).total_cmp(&b.size(task)));
    let mut seen = Vec::new();
    found.retain(|c| {
        let new = !seen.contains(&c.variable);
        seen.push(c.variable);
        new
    });
    let probes = search.probes.load(Ordering::Relaxed).min(MAX_PROBES);
    let tried: Vec<&str> = {
        let mut v: Vec<&str> = Vec::new();
        for (var, _) in &dirs {
            if !v.contains(&var.key()) {
                v.push(var.key());
            }
        }
        v
    };
    diagnosis.search = format!(
        "{probes} changed tasks planned in {:.1} s, varying {}{}",
        started.elapsed().as_secs_f64(),
        tried.join(", "),
        if found.is_empty() {
            format!(
                "; none within the steps tried made the lift feasible (load down to a quarter, \
                 time up to three times, places up to 1.2 m, heights up to 0.8 m and a step up to 0.6 m{})",
                if probes >= MAX_PROBES {
                    format!(", and the search stopped at its limit of {MAX_PROBES} plans")
                } else {
                    String::new()
                }
            )
        } else {
            String::new()
        }
    );
    let mut it = found.into_iter();
    if let Some(first) = it.next() {
        // A geometric change that did not solve stays as the first alternative.
        let unverified = diagnosis.change.take();
        diagnosis.change = Some(first);
        diagnosis.alternatives = it.chain(unverified).collect();
    }
}

/// [`plan_task`], and for a plan that did not solve, its diagnosis completed with the smallest
/// change that makes the task feasible ([`suggest_changes`]).
pub fn plan_task_with_suggestions(task: &Task, options: &PlanOptions) -> Result<Plan> {
    let mut plan = plan_task(task, options)?;
    if let Some(d) = plan.diagnosis.as_mut() {
        suggest_changes(task, options, d);
    }
    Ok(plan)
}
