//! `liftsim niosh TASK [--json]`: the revised NIOSH lifting equation for a task file, as a
//! readable table or as JSON (format `liftsim-niosh/1`).

use std::path::Path;

use crate::error::{Error, Result};
use crate::niosh::{lifting_index, NioshResult, StationNiosh};
use crate::task::Task;

/// Reads the task file and returns the report text (table, or JSON with `json`).
pub fn run_niosh(task_path: &Path, json: bool) -> Result<String> {
    let task = Task::from_file(task_path)?;
    let result = lifting_index(&task)?;
    if json {
        niosh_json(&result)
    } else {
        Ok(niosh_table(&task, &result))
    }
}

/// The result as pretty JSON, with its format tag and risk band (infinite LI is `null`).
pub fn niosh_json(r: &NioshResult) -> Result<String> {
    let mut v = serde_json::to_value(r).map_err(|e| Error::Export(format!("niosh: {e}")))?;
    if let Some(o) = v.as_object_mut() {
        o.insert("format".into(), "liftsim-niosh/1".into());
        o.insert(
            "risk".into(),
            serde_json::to_value(r.risk()).map_err(|e| Error::Export(format!("niosh: {e}")))?,
        );
    }
    let text =
        serde_json::to_string_pretty(&v).map_err(|e| Error::Export(format!("niosh: {e}")))?;
    Ok(format!("{text}\n"))
}

/// One line for plan summaries: the governing RWL, where, the lifting index and its risk band.
pub fn niosh_line(task: &Task) -> String {
    match lifting_index(task) {
        Ok(n) => format!(
            "NIOSH lifting equation: RWL {:.1} kg at the {}, lifting index {}, {}",
            n.rwl_kg,
            match n.governing {
                crate::niosh::Governing::Origin => "origin",
                crate::niosh::Governing::Destination => "destination",
            },
            li_text(n.li),
            n.risk().label()
        ),
        Err(e) => format!("NIOSH lifting equation: not applicable ({e})"),
    }
}

fn li_text(li: f64) -> String {
    if li.is_finite() {
        format!("{li:.2}")
    } else {
        "inf".into()
    }
}

/// A row of the NIOSH table: its label, the value it shows of a station, and its decimals.
type NioshRow = (&'static str, fn(&StationNiosh) -> f64, usize);
/// The readable table: inputs and every multiplier at origin and destination, RWL, LI, risk.
pub fn niosh_table(task: &Task, r: &NioshResult) -> String {
    let mut s = String::new();
    let name = if task.name.is_empty() {
        "task"
    } else {
        &task.name
    };
    s.push_str(&format!(
        "Revised NIOSH lifting equation: {name}\nload {:.1} kg, {} lifts/min, {} h ({}), {} coupling\n\n",
        r.load_kg,
        r.frequency_lifts_per_min,
        r.duration_h,
        r.duration_category.label(),
        r.coupling.name()
    ));
    s.push_str(&format!(
        "{:<28} {:>10} {:>12}\n",
        "", "origin", "destination"
    ));
    let (o, d) = (&r.origin, &r.destination);
    let rows: [NioshRow; 12] = [
        ("H [cm]", |x| x.h_cm, 1),
        ("V [cm]", |x| x.v_cm, 1),
        ("D [cm]", |x| x.d_cm, 1),
        ("A [deg]", |x| x.a_deg, 0),
        ("HM horizontal", |x| x.hm, 3),
        ("VM vertical", |x| x.vm, 3),
        ("DM distance", |x| x.dm, 3),
        ("AM asymmetric", |x| x.am, 3),
        ("FM frequency", |x| x.fm, 3),
        ("CM coupling", |x| x.cm, 3),
        ("RWL [kg]", |x| x.rwl_kg, 2),
        ("LI = load / RWL", |x| x.li, 2),
    ];
    for (label, f, p) in rows {
        let (a, b) = (f(o), f(d));
        let fmt = |v: f64| {
            if v.is_finite() {
                format!("{v:.p$}")
            } else {
                "inf".into()
            }
        };
        s.push_str(&format!("{label:<28} {:>10} {:>12}\n", fmt(a), fmt(b)));
    }
    s.push_str(&format!(
        "\ngoverning: {} (lower RWL): RWL {:.2} kg, LI {} -> {}\n",
        match r.governing {
            crate::niosh::Governing::Origin => "origin",
            crate::niosh::Governing::Destination => "destination",
        },
        r.rwl_kg,
        li_text(r.li),
        r.risk().label()
    ));
    s
}
