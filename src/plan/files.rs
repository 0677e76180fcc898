//! The files a plan is written to: `plan.json` (the `liftsim-plan/1` contract that later tools
//! read), `plan.sto` (OpenSim storage, joint angles in degrees) and `plan.csv` (every per-frame
//! quantity, units in the column names).
//!
//! Both `plan.sto` and `plan.csv` end with the container's levelling joint
//! ([`crate::export::level_joint`]): the angle of the exports' `container_hinge` that keeps the
//! box level at each frame, for the models exported from the plan's task (`plan.json`'s
//! `task`), so that their inverse dynamics at a frame's state reproduces its `tau`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::{json, Value};

use crate::body::JointId;
use crate::dynamics::HeldLoad;
use crate::error::{Error, Result};
use crate::export::level_joint::{self, CONTAINER_HINGE};
use crate::output::write_files_atomic;
use crate::plan::planner::Plan;

/// Format tag of `plan.json`.
pub const PLAN_FORMAT: &str = "liftsim-plan/1";

/// `plan.json` as a JSON value. Non-finite numbers (a failed plan's objective) become `null`.
pub fn plan_json(plan: &Plan) -> Result<Value> {
    let task = serde_json::to_value(&plan.task).map_err(|e| Error::Export(format!("task: {e}")))?;
    let frames: Vec<Value> = plan
        .frames
        .iter()
        .map(|f| {
            let mut frame = json!({
                "t": f.t_s, "q": f.q, "qd": f.qd, "qdd": f.qdd, "tau": f.tau, "strength": f.strength,
                "com": f.com, "cop_x": f.cop_x, "container": f.container,
            });
            let b = &f.back;
            frame["l5s1_moment"] = json!(b.moment_nm);
            frame["l5s1_compression"] = json!(b.compression_n);
            frame["l5s1_shear"] = json!(b.shear_n);
            frame["l5s1_compression_trunk_axis"] = json!(b.compression_trunk_axis_n);
            frame["l5s1_shear_trunk_axis"] = json!(b.shear_trunk_axis_n);
            // Only a box the hands turn (a measured motion's) has its pitch's rates recorded.
            if let Some(p) = f.held_pitch {
                frame["held_pitch"] = json!(p);
            }
            frame
        })
        .collect();
    let constraints: Vec<Value> = plan
        .constraints
        .iter()
        .map(|c| {
            json!({
                "name": c.name, "worst": c.worst, "limit": c.limit, "at_t": c.at_t_s, "satisfied": c.satisfied,
                "unit": c.unit, "bound": if c.upper { "upper" } else { "lower" },
            })
        })
        .collect();
    let between_frames = plan.between_frames.as_ref().map(|b| {
        json!({
            "frames": b.frames,
            "words": crate::plan::between_frames::plan_words(plan),
            "held_at_s": b.held_at_s,
            "passed": b.passed.iter().map(|c| json!({
                "name": c.name, "worst": c.worst, "limit": c.limit, "at_t": c.at_t_s,
                "unit": c.unit, "bound": if c.upper { "upper" } else { "lower" },
            })).collect::<Vec<_>>(),
        })
    });
    Ok(json!({
        "format": PLAN_FORMAT,
        "task": task,
        "joints": JointId::ALL.iter().map(|j| j.name()).collect::<Vec<_>>(),
        "solver": plan.solver,
        "strength_model": plan.strength_model,
        "status": plan.status,
        "status_detail": plan.status_detail,
        "objective": plan.objective,
        "objective_per_joint": plan.objective_per_joint,
        "iterations": plan.iterations,
        "solve_time_s": plan.solve_time_s,
        "coefficients": plan.coefficients,
        "start_coefficients": plan.start_coefficients,
        "posture_notes": plan.posture_notes,
        "discomfort_weight": plan.discomfort_weight,
        "box_jerk_weight": plan.box_jerk_weight,
        "diagnosis": plan.diagnosis.as_ref().map(|d| d.to_json()),
        "frames": frames,
        "constraints": constraints,
        "between_frames": between_frames,
        "niosh": niosh_json_value(plan),
        "back": back_json(plan),
        "units": {
            "t": "s", "q": "rad", "qd": "rad/s", "qdd": "rad/s^2", "tau": "N m", "strength": "N m",
            "com": "m", "cop_x": "m", "container": "m, m, rad", "objective": "s",
            "held_pitch": "rad, rad/s, rad/s^2: the box's pitch in the hands and its rates (measured motions)",
            "coefficients": "rad, of theta(s) = sum a_i s^i with s = t / duration_s",
            "start_coefficients": "rad, as coefficients: the SQP's starting guess",
            "l5s1_moment": "N m, extensor moment at L5/S1 (positive: the back extends)",
            "l5s1_compression": "N, disc compression (single equivalent extensor with abdominal pressure)",
            "l5s1_shear": "N, disc shear, positive anterior (same model)",
            "l5s1_compression_trunk_axis": "N, disc compression (extensor along the trunk's axis, no abdominal term)",
            "l5s1_shear_trunk_axis": "N, disc shear, positive anterior (trunk-axis model)",
        },
    }))
}

/// The low back's summary: peak compression and when, against NIOSH's 3,400 N and 6,400 N,
/// the second model's peak beside it, and the peak extensor moment and shear.
fn back_json(plan: &Plan) -> Value {
    let s = crate::back::BackSummary::of(plan.frames.iter().map(|f| (f.t_s, f.back)));
    serde_json::to_value(s).unwrap_or(Value::Null)
}

/// The revised NIOSH lifting equation of the plan's task (as `liftsim niosh --json` gives it,
/// without its format tag), or `{"error": ...}` when the task's NIOSH fields are out of the
/// equation's tables: the plan itself stands either way.
fn niosh_json_value(plan: &Plan) -> Value {
    match crate::niosh::lifting_index(&plan.task) {
        Ok(r) => {
            let mut v = serde_json::to_value(&r).unwrap_or(Value::Null);
            if let (Some(o), Ok(risk)) = (v.as_object_mut(), serde_json::to_value(r.risk())) {
                o.insert("risk".into(), risk);
            }
            v
        }
        Err(e) => json!({ "error": e.to_string() }),
    }
}

/// `plan.sto`: OpenSim storage with the joint angles in degrees, each column named as the
/// `.osim` export's coordinate, then (when the task's box is held level, as every planned one
/// is) the column `container_hinge`: the levelling joint's angle [deg]; last the low back's
/// [`BACK_COLUMNS`] in their own units (N m, N: no coordinate of the model, so OpenSim's tools
/// that read the motion by coordinate pass them by, and `inDegrees` converts none of them).
pub fn plan_sto(plan: &Plan) -> String {
    let load = level_joint::task_level_load(&plan.task);
    let mut names: Vec<&str> = JointId::ALL.iter().map(|j| j.name()).collect();
    if load.is_some() {
        names.push(CONTAINER_HINGE);
    }
    names.extend(BACK_COLUMNS);
    let mut s = String::new();
    let _ = writeln!(s, "liftsim plan");
    let _ = writeln!(s, "version=1");
    let _ = writeln!(s, "nRows={}", plan.frames.len());
    let _ = writeln!(s, "nColumns={}", 1 + names.len());
    let _ = writeln!(s, "inDegrees=yes");
    let _ = writeln!(s, "objective={}", plan.objective);
    let _ = writeln!(s, "status={}", plan.status);
    let _ = writeln!(s, "success={}", plan.is_solved());
    let _ = writeln!(s, "endheader");
    let _ = writeln!(s, "time\t{}", names.join("\t"));
    for f in &plan.frames {
        let mut q = f.q.to_vec();
        // A measured box turns in the hands: its hinge adds the frame's own pitch.
        let held = f.held_pitch.unwrap_or([0.0; 3]);
        q.extend(load.map(|l| level_joint::angle_rad(&l, &f.q) + held[0]));
        let b = &f.back;
        let back = [
            b.moment_nm,
            b.compression_n,
            b.shear_n,
            b.compression_trunk_axis_n,
            b.shear_trunk_axis_n,
        ];
        let q: Vec<String> = q
            .iter()
            .map(|v| format!("{:.10}", v.to_degrees()))
            .chain(back.iter().map(|v| format!("{v:.6}")))
            .collect();
        let _ = writeln!(s, "{:.10}\t{}", f.t_s, q.join("\t"));
    }
    s
}

/// The low-back columns that end `plan.csv`: extensor moment [N m], compression and shear [N]
/// by the single-extensor model with abdominal pressure, then by the trunk-axis model.
pub const BACK_COLUMNS: [&str; 5] = [
    "l5s1_moment_nm",
    "l5s1_compression_n",
    "l5s1_shear_n",
    "l5s1_compression_trunk_axis_n",
    "l5s1_shear_trunk_axis_n",
];

/// `plan.csv`: one row per frame, every quantity in SI units named in the header; last (when
/// the task's box is held level, as every planned one is) the levelling joint's angle [rad],
/// rate [rad/s] and acceleration [rad/s^2]: `q_container_hinge_rad`,
/// `qd_container_hinge_rad_s`, `qdd_container_hinge_rad_s2`; then the low back's
/// [`BACK_COLUMNS`].
pub fn plan_csv(plan: &Plan) -> String {
    let load: Option<HeldLoad> = level_joint::task_level_load(&plan.task);
    let mut head = vec!["t_s".to_string()];
    for (group, unit) in [
        ("q", "rad"),
        ("qd", "rad_s"),
        ("qdd", "rad_s2"),
        ("tau", "nm"),
        ("strength", "nm"),
    ] {
        for j in JointId::ALL {
            head.push(format!("{group}_{}_{unit}", j.name()));
        }
    }
    head.extend(
        [
            "com_x_m",
            "com_z_m",
            "cop_x_m",
            "container_x_m",
            "container_z_m",
            "container_pitch_rad",
        ]
        .map(String::from),
    );
    if load.is_some() {
        for (group, unit) in [("q", "rad"), ("qd", "rad_s"), ("qdd", "rad_s2")] {
            head.push(format!("{group}_{CONTAINER_HINGE}_{unit}"));
        }
    }
    head.extend(BACK_COLUMNS.map(String::from));
    let mut s = head.join(",");
    s.push('\n');
    for f in &plan.frames {
        let mut row = vec![f.t_s];
        for a in [&f.q, &f.qd, &f.qdd, &f.tau, &f.strength] {
            row.extend_from_slice(a);
        }
        row.extend_from_slice(&[
            f.com[0],
            f.com[1],
            f.cop_x,
            f.container[0],
            f.container[1],
            f.container[2],
        ]);
        if let Some(l) = &load {
            let held = f.held_pitch.unwrap_or([0.0; 3]);
            row.extend_from_slice(&[
                level_joint::angle_rad(l, &f.q) + held[0],
                level_joint::rate(&f.qd) + held[1],
                level_joint::rate(&f.qdd) + held[2],
            ]);
        }
        let b = &f.back;
        row.extend_from_slice(&[
            b.moment_nm,
            b.compression_n,
            b.shear_n,
            b.compression_trunk_axis_n,
            b.shear_trunk_axis_n,
        ]);
        s.push_str(
            &row.iter()
                .map(|v| format!("{v}"))
                .collect::<Vec<_>>()
                .join(","),
        );
        s.push('\n');
    }
    s
}

/// Writes `plan.json`, `plan.sto` and `plan.csv` into `dir`; returns their paths.
pub fn write_plan(plan: &Plan, dir: &Path) -> Result<Vec<PathBuf>> {
    let json = serde_json::to_string_pretty(&plan_json(plan)?)
        .map_err(|e| Error::Export(format!("plan.json: {e}")))?;
    write_files_atomic(
        dir,
        &[
            ("plan.json", json),
            ("plan.sto", plan_sto(plan)),
            ("plan.csv", plan_csv(plan)),
        ],
    )
}
