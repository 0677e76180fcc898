//! `liftsim compare PREDICTED MEASURED`: the evaluation of Hsiang & Ayoub (1994) as a
//! readable table or as JSON (format `liftsim-compare/1`).

use std::fmt::Write as _;
use std::path::PathBuf;

use serde_json::{json, Map, Value};

use crate::body::JointId;
use crate::compare::{
    compare, read_motion, CompareOptions, Comparison, Motion, ReadOptions, Window, DEFAULT_STAGES,
};
use crate::error::{Error, Result};

/// Format tag of the JSON report.
pub const COMPARE_FORMAT: &str = "liftsim-compare/1";

/// The command's arguments.
#[derive(Debug, Clone, clap::Args)]
pub struct CompareArgs {
    /// Predicted motion: plan.json, CSV (.csv) or OpenSim storage (.mot, .sto).
    pub predicted: PathBuf,
    /// Measured motion: plan.json, CSV (.csv) or OpenSim storage (.mot, .sto).
    pub measured: PathBuf,
    /// Number of equal stages; the curves are read at the stages + 1 boundaries.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_STAGES)]
    pub stages: usize,
    /// Window START,END in seconds on both sides' clocks (default: each side's whole span).
    #[arg(long, value_name = "START,END")]
    pub window: Option<String>,
    /// Window START,END in seconds of the predicted motion only.
    #[arg(long, value_name = "START,END", conflicts_with = "window")]
    pub predicted_window: Option<String>,
    /// Window START,END in seconds of the measured motion only.
    #[arg(long, value_name = "START,END", conflicts_with = "window")]
    pub measured_window: Option<String>,
    /// Unit (deg or rad) of angle columns whose file does not declare it (no _deg/_rad suffix,
    /// no inDegrees header).
    #[arg(long, value_name = "deg|rad")]
    pub units: Option<String>,
    /// OpenSim model of OpenSim-named columns, which sets the knee's sign: gait2392 (also
    /// gait2354, Hamner 2010: flexion negative) or rajagopal (Rajagopal 2015: flexion positive).
    #[arg(long, value_name = "MODEL")]
    pub opensim_model: Option<String>,
    /// Joints to compare, comma-separated (default: every joint both sides give).
    #[arg(long, value_name = "LIST")]
    pub joints: Option<String>,
    /// Print the liftsim-compare/1 JSON instead of the table.
    #[arg(long)]
    pub json: bool,
}

impl CompareArgs {
    /// Arguments with the defaults for everything but the two files.
    pub fn new(predicted: impl Into<PathBuf>, measured: impl Into<PathBuf>) -> CompareArgs {
        CompareArgs {
            predicted: predicted.into(),
            measured: measured.into(),
            stages: DEFAULT_STAGES,
            window: None,
            predicted_window: None,
            measured_window: None,
            units: None,
            opensim_model: None,
            joints: None,
            json: false,
        }
    }
}

fn parse_joints(text: &str) -> Result<Vec<JointId>> {
    text.split(',')
        .map(|s| {
            let s = s.trim().to_ascii_lowercase();
            JointId::from_name(&s).ok_or_else(|| {
                Error::out_of_range(
                    "--joints",
                    text,
                    format!("`{s}` is no joint: use ankle, knee, hip, shoulder, elbow"),
                )
            })
        })
        .collect()
}

/// Reads both motions, compares them and returns the report (table, or JSON with `--json`).
pub fn run_compare(args: &CompareArgs) -> Result<String> {
    let read = ReadOptions::from_flags(args.units.as_deref(), args.opensim_model.as_deref())?;
    let window = |own: &Option<String>, name: &str| -> Result<Option<Window>> {
        match (own, &args.window) {
            (Some(w), _) => Window::parse(w, name).map(Some),
            (None, Some(w)) => Window::parse(w, "--window").map(Some),
            (None, None) => Ok(None),
        }
    };
    let options = CompareOptions {
        stages: args.stages,
        predicted_window: window(&args.predicted_window, "--predicted-window")?,
        measured_window: window(&args.measured_window, "--measured-window")?,
        joints: args.joints.as_deref().map(parse_joints).transpose()?,
    };
    let predicted = read_motion(&args.predicted, &read)?;
    let measured = read_motion(&args.measured, &read)?;
    let c = compare(&predicted, &measured, &options)?;
    if args.json {
        let text = serde_json::to_string_pretty(&compare_json(&c, &predicted, &measured))
            .map_err(|e| Error::Export(format!("compare report: {e}")))?;
        Ok(format!("{text}\n"))
    } else {
        Ok(compare_table(&c, &predicted, &measured))
    }
}

fn side_json(m: &Motion, w: &Window) -> Value {
    let mut columns = Map::new();
    for j in JointId::ALL {
        if let Some(s) = m.joint(j) {
            columns.insert(j.name().into(), s.origin.clone().into());
        }
    }
    json!({
        "path": m.source.display().to_string(),
        "kind": m.kind.label(),
        "window_s": [w.start_s, w.end_s],
        "columns": columns,
        "notes": m.notes,
    })
}

/// The `liftsim-compare/1` JSON: `format`, `stages`, `joints` (per compared joint, in joint
/// order, `ssd_rad2`, `discordant_pairs`, `rms_rad` and `correlation`, `null` when a curve is
/// constant), `skipped` (joint: reason), and `predicted` and `measured` (path, kind, window
/// `window_s`, the source of each joint in `columns`, the reader's `notes`).
pub fn compare_json(c: &Comparison, predicted: &Motion, measured: &Motion) -> Value {
    let mut joints = Map::new();
    for j in &c.joints {
        joints.insert(
            j.joint.name().into(),
            json!({
                "ssd_rad2": j.metrics.ssd_rad2,
                "discordant_pairs": j.metrics.discordant_pairs,
                "rms_rad": j.metrics.rms_rad,
                "correlation": j.metrics.correlation,
            }),
        );
    }
    let mut skipped = Map::new();
    for (j, why) in &c.skipped {
        skipped.insert(j.name().into(), why.clone().into());
    }
    json!({
        "format": COMPARE_FORMAT,
        "stages": c.stages,
        "joints": joints,
        "skipped": skipped,
        "predicted": side_json(predicted, &c.predicted_window),
        "measured": side_json(measured, &c.measured_window),
    })
}

/// The readable table: both sides, then one row per joint.
pub fn compare_table(c: &Comparison, predicted: &Motion, measured: &Motion) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Predicted against measured (Hsiang & Ayoub 1994): {} equal stages, read at the {} \
         stage boundaries",
        c.stages,
        c.stages + 1
    );
    for (label, m, w) in [
        ("predicted", predicted, &c.predicted_window),
        ("measured", measured, &c.measured_window),
    ] {
        let _ = writeln!(
            s,
            "{label:<10} {} ({}), {:.3} to {:.3} s",
            m.source.display(),
            m.kind.label(),
            w.start_s,
            w.end_s
        );
        for j in JointId::ALL {
            if let Some(js) = m.joint(j) {
                let _ = writeln!(s, "{:<12}{:<9} = {}", "", j.name(), js.origin);
            }
        }
    }
    let _ = writeln!(
        s,
        "\n{:<10} {:>12} {:>11} {:>10} {:>12}",
        "joint", "SSD [rad^2]", "discordant", "RMS [deg]", "correlation"
    );
    for j in &c.joints {
        let m = &j.metrics;
        let _ = writeln!(
            s,
            "{:<10} {:>12.4} {:>11} {:>10.2} {:>12}",
            j.joint.name(),
            m.ssd_rad2,
            format!("{} / {}", m.discordant_pairs, c.stages),
            m.rms_rad.to_degrees(),
            m.correlation
                .map(|r| format!("{r:.3}"))
                .unwrap_or_else(|| "n/a".into())
        );
    }
    let mut notes: Vec<String> = c
        .skipped
        .iter()
        .map(|(j, why)| format!("{j} skipped: {why}"))
        .collect();
    for (label, m) in [("predicted", predicted), ("measured", measured)] {
        notes.extend(m.notes.iter().map(|n| format!("{label}: {n}")));
    }
    if c.joints.iter().any(|j| j.metrics.correlation.is_none()) {
        notes.push(
            "n/a: a curve is constant over the stage points, so it has no correlation".into(),
        );
    }
    if !notes.is_empty() {
        s.push_str("\nnotes:\n");
        for n in notes {
            let _ = writeln!(s, "- {n}");
        }
    }
    s
}
