//! A change of one task variable that a user can make to a workstation or a job (the load, the
//! time allowed, where the box starts and ends), with the words that tell the user what to
//! do. Diagnoses suggest them; the workstation checks compute them from geometry.

use serde::Serialize;

use crate::task::Task;

/// A task variable that a user can change, by its task-file key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum TaskVariable {
    /// `container.mass_kg` [kg].
    #[serde(rename = "container.mass_kg")]
    Load,
    /// `duration_s` [s].
    #[serde(rename = "duration_s")]
    Duration,
    /// `origin.distance_m` [m].
    #[serde(rename = "origin.distance_m")]
    OriginDistance,
    /// `origin.surface_height_m` [m].
    #[serde(rename = "origin.surface_height_m")]
    OriginHeight,
    /// `destination.distance_m` [m].
    #[serde(rename = "destination.distance_m")]
    DestinationDistance,
    /// `destination.surface_height_m` [m].
    #[serde(rename = "destination.surface_height_m")]
    DestinationHeight,
    /// `step.length_m` [m]: 0 without a step (docs/step.md).
    #[serde(rename = "step.length_m")]
    StepLength,
}

impl TaskVariable {
    /// Every variable, in the order the diagnosis tries them.
    pub const ALL: [TaskVariable; 7] = [
        TaskVariable::Load,
        TaskVariable::Duration,
        TaskVariable::OriginDistance,
        TaskVariable::DestinationDistance,
        TaskVariable::DestinationHeight,
        TaskVariable::OriginHeight,
        TaskVariable::StepLength,
    ];

    /// The task-file key, e.g. `container.mass_kg`.
    pub fn key(self) -> &'static str {
        match self {
            TaskVariable::Load => "container.mass_kg",
            TaskVariable::Duration => "duration_s",
            TaskVariable::OriginDistance => "origin.distance_m",
            TaskVariable::OriginHeight => "origin.surface_height_m",
            TaskVariable::DestinationDistance => "destination.distance_m",
            TaskVariable::DestinationHeight => "destination.surface_height_m",
            TaskVariable::StepLength => "step.length_m",
        }
    }

    /// The SI unit of its value.
    pub fn unit(self) -> &'static str {
        match self {
            TaskVariable::Load => "kg",
            TaskVariable::Duration => "s",
            _ => "m",
        }
    }

    /// The finest step worth suggesting [unit]: a user sets a load to the half kilogram, a
    /// time to the 0.05 s and a place to the centimetre.
    pub fn resolution(self) -> f64 {
        match self {
            TaskVariable::Load => 0.5,
            TaskVariable::Duration => 0.05,
            // A step is taken to the nearest 5 cm.
            TaskVariable::StepLength => 0.05,
            _ => 0.01,
        }
    }

    /// The variable's value in `task` [unit].
    pub fn value(self, task: &Task) -> f64 {
        match self {
            TaskVariable::Load => task.container.mass_kg,
            TaskVariable::Duration => task.duration_s,
            TaskVariable::OriginDistance => task.origin.distance_m,
            TaskVariable::OriginHeight => task.origin.surface_height_m,
            TaskVariable::DestinationDistance => task.destination.distance_m,
            TaskVariable::DestinationHeight => task.destination.surface_height_m,
            TaskVariable::StepLength => task.step.map_or(0.0, |s| s.length_m),
        }
    }

    /// `task` with this variable set to `value` [unit].
    pub fn with_value(self, task: &Task, value: f64) -> Task {
        let mut t = task.clone();
        match self {
            TaskVariable::Load => t.container.mass_kg = value,
            TaskVariable::Duration => t.duration_s = value,
            TaskVariable::OriginDistance => t.origin.distance_m = value,
            TaskVariable::OriginHeight => t.origin.surface_height_m = value,
            TaskVariable::DestinationDistance => t.destination.distance_m = value,
            TaskVariable::DestinationHeight => t.destination.surface_height_m = value,
            TaskVariable::StepLength => set_step_length(&mut t, value),
        }
        t
    }

    /// The scale against which changes of this variable are compared [unit]: the load's and
    /// the duration's own values (a change is a share of them), and for a place a quarter of
    /// the stature, about a forearm and hand, the reach a person adjusts by leaning.
    pub fn scale(self, task: &Task) -> f64 {
        match self {
            TaskVariable::Load | TaskVariable::Duration => self.value(task).abs().max(1e-9),
            _ => 0.25 * task.subject.stature_m,
        }
    }
}

/// Sets the step's length [m] (0: no step). A task given a step also gets the step's time
/// ([`crate::task::DEFAULT_STEP_DURATION_S`]) added to its duration, so that its lifting keeps
/// the time it had; a task whose step is taken away loses it.
fn set_step_length(t: &mut Task, value: f64) {
    match (t.step.as_mut(), value > 0.0) {
        (Some(s), true) => s.length_m = value,
        (None, true) => {
            t.duration_s += crate::task::DEFAULT_STEP_DURATION_S;
            t.step = Some(crate::task::Step {
                length_m: value,
                duration_s: crate::task::DEFAULT_STEP_DURATION_S,
                hold_height_m: None,
                hold_distance_m: None,
            });
        }
        (Some(s), false) => {
            t.duration_s -= s.duration_s;
            t.step = None;
        }
        (None, false) => {}
    }
}

/// A change of one task variable, from the task's value to a new one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TaskChange {
    /// Which variable.
    pub variable: TaskVariable,
    /// The task's value [unit].
    pub from: f64,
    /// The suggested value [unit].
    pub to: f64,
    /// Whether the changed task was planned and solved (false: computed from geometry alone).
    pub verified: bool,
}

impl TaskChange {
    /// The task with the change applied.
    pub fn apply(&self, task: &Task) -> Task {
        self.variable.with_value(task, self.to)
    }

    /// The change's size on the variable's [`TaskVariable::scale`] [-]: what "smallest"
    /// compares across variables.
    pub fn size(&self, task: &Task) -> f64 {
        (self.to - self.from).abs() / self.variable.scale(task)
    }

    /// What to do, in words with the physical amounts.
    pub fn words(&self) -> String {
        let d = self.to - self.from;
        let m = |v: f64| format!("{:.2} m", v);
        match self.variable {
            TaskVariable::Load => format!(
                "lighten the load from {:.1} kg to {:.1} kg",
                self.from, self.to
            ),
            TaskVariable::Duration if d >= 0.0 => format!(
                "allow {:.2} s for the lift instead of {:.2} s",
                self.to, self.from
            ),
            TaskVariable::Duration => format!(
                "make the lift in {:.2} s instead of {:.2} s",
                self.to, self.from
            ),
            TaskVariable::OriginDistance | TaskVariable::DestinationDistance => {
                let place = if self.variable == TaskVariable::OriginDistance {
                    "start the box"
                } else {
                    "set the box down"
                };
                format!(
                    "{place} {} {} (distance_m {} instead of {})",
                    m(d.abs()),
                    if d < 0.0 { "nearer" } else { "farther out" },
                    m(self.to),
                    m(self.from)
                )
            }
            TaskVariable::OriginHeight | TaskVariable::DestinationHeight => {
                let place = if self.variable == TaskVariable::OriginHeight {
                    "origin"
                } else {
                    "destination"
                };
                format!(
                    "{} the {place} {} (surface_height_m {} instead of {})",
                    if d < 0.0 { "lower" } else { "raise" },
                    m(d.abs()),
                    m(self.to),
                    m(self.from)
                )
            }
            TaskVariable::StepLength if self.from <= 0.0 => format!(
                "let the person step {} forward while holding the box ([step] length_m = {:.2}, \
                 the lift {:.2} s longer for the step; docs/step.md)",
                m(self.to),
                self.to,
                crate::task::DEFAULT_STEP_DURATION_S
            ),
            TaskVariable::StepLength => format!(
                "make the step {} {} (step.length_m {} instead of {})",
                m(d.abs()),
                if d > 0.0 { "longer" } else { "shorter" },
                m(self.to),
                m(self.from)
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn task() -> Task {
        crate::task::default_task().unwrap()
    }

    #[test]
    fn every_variable_reads_back_what_it_sets() {
        let t = task();
        for v in TaskVariable::ALL {
            let x = v.value(&t) + 0.123;
            assert_eq!(v.value(&v.with_value(&t, x)), x, "{}", v.key());
        }
    }

    #[test]
    fn a_change_says_what_to_do_with_its_amounts() {
        let t = task();
        let c = TaskChange {
            variable: TaskVariable::Load,
            from: 15.0,
            to: 12.5,
            verified: true,
        };
        assert_eq!(c.words(), "lighten the load from 15.0 kg to 12.5 kg");
        assert!((c.size(&t) - 2.5 / 15.0).abs() < 1e-12);
        let d = TaskChange {
            variable: TaskVariable::DestinationDistance,
            from: 0.72,
            to: 0.65,
            verified: false,
        };
        assert_eq!(
            d.words(),
            "set the box down 0.07 m nearer (distance_m 0.65 m instead of 0.72 m)"
        );
        assert_eq!(d.apply(&t).destination.distance_m, 0.65);
    }
}
