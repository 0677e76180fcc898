//! The sweep file (TOML): a population crossed with task variables. Unknown fields are errors.
//!
//! ```toml
//! name = "warehouse"                 # optional prefix of every task's name
//! frames = 30                        # optional, default 60
//!
//! [population]
//! sexes = ["male", "female"]
//! stature_percentiles = [5, 50, 95]  # of data/population/nhanes_2021_2023_stature_mass.csv
//! mass_percentiles = [50]
//! age_groups = ["18-25", "65+"]      # optional, default ["18-25"]
//! anthropometry = "winter2009"       # optional
//!
//! [[containers]]                     # one or more; the mass comes from tasks.loads_kg
//! name = "A"
//! length_m = 0.61
//! width_m = 0.30
//! height_m = 0.30
//!
//! [tasks]
//! origin_heights_m = [0.0]           # surface under the box, 0 = the floor
//! origin_distances_m = [0.38]        # ankle to the box's centre
//! destination_heights_m = [0.76]
//! destination_distances_m = [0.72]
//! loads_kg = [5.0, 15.0]
//! durations_s = [1.2]
//! destination_held = false           # optional: true ends the lift holding the box
//!
//! [niosh]                            # optional, copied into every task
//! frequency_lifts_per_min = 1.0
//! ```

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::body::{AgeGroup, AnthropometrySource, Sex};
use crate::error::{Error, Result};
use crate::sweep::population::PercentileTable;
use crate::task::NioshParams;

/// Most tasks one sweep may generate: beyond this a typo (a list pasted twice) is likelier
/// than a study.
pub const MAX_TASKS: usize = 1_000_000;

/// Number of axes of the cross product.
pub const AXES: usize = 11;

/// The whole sweep file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Prefix of every generated task's name (default none).
    #[serde(default)]
    pub name: String,
    /// Time frames of every task (default 60).
    #[serde(default = "default_frames")]
    pub frames: usize,
    /// Who lifts.
    pub population: PopulationSpec,
    /// What they lift (geometry only; the loads are in [`TaskVariables::loads_kg`]).
    pub containers: Vec<ContainerSpec>,
    /// Where from, where to, how heavy, how fast.
    pub tasks: TaskVariables,
    /// The `[niosh]` table of every task (default: the task file's defaults).
    #[serde(default)]
    pub niosh: NioshParams,
}

fn default_frames() -> usize {
    60
}

fn default_age_groups() -> Vec<AgeGroup> {
    vec![AgeGroup::Young]
}

/// The population: every sex x stature percentile x mass percentile x age group.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PopulationSpec {
    /// Sexes (`male`, `female`).
    pub sexes: Vec<Sex>,
    /// Stature percentiles of the population table.
    pub stature_percentiles: Vec<u32>,
    /// Body-mass percentiles of the population table.
    pub mass_percentiles: Vec<u32>,
    /// Age groups of the strength tables (default `["18-25"]`).
    #[serde(default = "default_age_groups")]
    pub age_groups: Vec<AgeGroup>,
    /// Segment-parameter table of every subject (default winter2009).
    #[serde(default)]
    pub anthropometry: AnthropometrySource,
}

/// A container's geometry.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContainerSpec {
    /// Short name used in task names.
    pub name: String,
    /// Across the body [m].
    pub length_m: f64,
    /// Away from the body [m].
    pub width_m: f64,
    /// Vertical [m].
    pub height_m: f64,
}

/// The task variables; each list is one axis of the cross product.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskVariables {
    /// Heights of the surface the box starts on [m] (0 = the floor).
    pub origin_heights_m: Vec<f64>,
    /// Ankle to the box's centre at the start [m].
    pub origin_distances_m: Vec<f64>,
    /// Heights of the surface the box ends on [m].
    pub destination_heights_m: Vec<f64>,
    /// Ankle to the box's centre at the end [m].
    pub destination_distances_m: Vec<f64>,
    /// Container masses with contents [kg].
    pub loads_kg: Vec<f64>,
    /// Lift durations T [s].
    pub durations_s: Vec<f64>,
    /// The lift starts with the box held in the hands, not on a surface (default false).
    #[serde(default)]
    pub origin_held: bool,
    /// The lift ends with the box held in the hands (default false).
    #[serde(default)]
    pub destination_held: bool,
}

impl SweepSpec {
    /// Reads and validates a sweep file.
    pub fn from_file(path: &Path, table: &PercentileTable) -> Result<SweepSpec> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        SweepSpec::from_toml(&text, path, table)
    }

    /// Parses and validates sweep TOML; `path` names it in errors.
    pub fn from_toml(text: &str, path: &Path, table: &PercentileTable) -> Result<SweepSpec> {
        let bad = |message: String| Error::BadFile {
            path: PathBuf::from(path),
            message,
        };
        let spec: SweepSpec =
            toml::from_str(text).map_err(|e| bad(format!("not a valid sweep file: {e}")))?;
        spec.validate(table).map_err(bad)?;
        Ok(spec)
    }

    /// The length of each axis of the cross product, outermost first (the order of
    /// [`crate::sweep::expand`]).
    pub fn axis_lengths(&self) -> [usize; AXES] {
        let (p, t) = (&self.population, &self.tasks);
        [
            p.sexes.len(),
            p.stature_percentiles.len(),
            p.mass_percentiles.len(),
            p.age_groups.len(),
            self.containers.len(),
            t.loads_kg.len(),
            t.origin_heights_m.len(),
            t.origin_distances_m.len(),
            t.destination_heights_m.len(),
            t.destination_distances_m.len(),
            t.durations_s.len(),
        ]
    }

    /// How many tasks the sweep makes: the product of the axes' lengths.
    pub fn task_count(&self) -> usize {
        self.axis_lengths()
            .iter()
            .fold(1usize, |n, &k| n.saturating_mul(k))
    }

    /// Checks the lists (present, no repeats, percentiles in the table, finite numbers) and the
    /// size; the generated tasks are validated one by one in [`crate::sweep::expand`].
    fn validate(&self, table: &PercentileTable) -> std::result::Result<(), String> {
        let p = &self.population;
        non_empty("population.sexes", &p.sexes, "[\"male\", \"female\"]")?;
        no_repeats("population.sexes", &p.sexes, |s| s.name().to_string())?;
        non_empty("population.age_groups", &p.age_groups, "[\"18-25\"]")?;
        no_repeats("population.age_groups", &p.age_groups, |a| {
            a.name().to_string()
        })?;
        for (field, list) in [
            ("population.stature_percentiles", &p.stature_percentiles),
            ("population.mass_percentiles", &p.mass_percentiles),
        ] {
            non_empty(field, list, "[5, 50, 95]")?;
            no_repeats(field, list, u32::to_string)?;
            for sex in &p.sexes {
                let known = table.percentiles(*sex);
                if let Some(v) = list.iter().find(|v| !known.contains(v)) {
                    return Err(format!(
                        "{field} has {v}, which the population table \
                         (data/population/nhanes_2021_2023_stature_mass.csv) does not give for \
                         {}; use some of {}",
                        sex.name(),
                        known
                            .iter()
                            .map(|k| k.to_string())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ));
                }
            }
        }
        non_empty("containers", &self.containers, "[[containers]] tables")?;
        for (k, c) in self.containers.iter().enumerate() {
            if c.name.trim().is_empty() {
                return Err(format!(
                    "containers[{k}].name is empty; give each container a short name"
                ));
            }
            if self.containers[..k].iter().any(|o| o.name == c.name) {
                return Err(format!(
                    "containers[{k}].name = \"{}\" is used twice; give each container its own name",
                    c.name
                ));
            }
        }
        let t = &self.tasks;
        for (field, list) in [
            ("tasks.origin_heights_m", &t.origin_heights_m),
            ("tasks.origin_distances_m", &t.origin_distances_m),
            ("tasks.destination_heights_m", &t.destination_heights_m),
            ("tasks.destination_distances_m", &t.destination_distances_m),
            ("tasks.loads_kg", &t.loads_kg),
            ("tasks.durations_s", &t.durations_s),
        ] {
            non_empty(field, list, "[1.0]")?;
            if let Some(v) = list.iter().find(|v| !v.is_finite()) {
                return Err(format!(
                    "{field} has {v}; every value must be a finite number"
                ));
            }
            no_repeats(field, list, f64::to_string)?;
        }
        let n = self.task_count();
        if n > MAX_TASKS {
            return Err(format!(
                "the sweep would make {n} tasks, more than {MAX_TASKS}; shorten some lists"
            ));
        }
        Ok(())
    }
}

fn non_empty<T>(field: &str, list: &[T], example: &str) -> std::result::Result<(), String> {
    if list.is_empty() {
        Err(format!(
            "{field} is empty; give at least one value, for example {example}"
        ))
    } else {
        Ok(())
    }
}

fn no_repeats<T: PartialEq>(
    field: &str,
    list: &[T],
    label: impl Fn(&T) -> String,
) -> std::result::Result<(), String> {
    for (k, v) in list.iter().enumerate() {
        if list[..k].contains(v) {
            return Err(format!(
                "{field} lists {} twice; give each value once (a repeat would duplicate tasks)",
                label(v)
            ));
        }
    }
    Ok(())
}
