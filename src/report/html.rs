//! The page: one self-contained HTML document (inline SVG and CSS, no script, no external
//! resource) with the task and subject, the plan's solve, the filmstrip and the animation, the
//! per-joint figures, balance and the container's path, the measured ground reaction (when the
//! plan has one), the check table and the NIOSH result.

use std::fmt::Write as _;

use crate::body::{JointId, JOINT_COUNT};
use crate::niosh::{Governing, NioshResult, StationNiosh};
use crate::plan::limits::joint_limits;
use crate::report::animation::{animation_svg, HOLD_S, SLOW_MOTION};
use crate::report::balance::{balance_chart, container_path_chart};
use crate::report::figure::esc;
use crate::report::filmstrip;
use crate::report::joints::joint_charts;
use crate::report::{CheckTable, ReportData};

/// Frames in the filmstrip.
pub const FILMSTRIP_FRAMES: usize = 8;

pub(crate) const CSS: &str = r#"
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; color: #212529; margin: 16px 20px; max-width: 1180px; }
h1 { font-size: 22px; margin: 0 0 4px 0; }
h2 { font-size: 17px; margin: 26px 0 8px 0; border-bottom: 1px solid #ced4da; padding-bottom: 3px; }
p, li { font-size: 13px; line-height: 1.45; }
.meta { color: #495057; font-size: 12px; }
.note { background: #fff3bf; border: 1px solid #f59f00; padding: 6px 10px; font-size: 13px; margin: 6px 0; }
table { border-collapse: collapse; font-size: 12px; margin: 4px 0 8px 0; }
th, td { border: 1px solid #dee2e6; padding: 3px 7px; text-align: left; vertical-align: top; }
th { background: #f1f3f5; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
.pass { color: #2b8a3e; font-weight: bold; }
.fail { color: #c92a2a; font-weight: bold; }
.grid3 { display: grid; grid-template-columns: repeat(3, 380px); gap: 8px; }
.grid2 { display: grid; grid-template-columns: repeat(2, 580px); gap: 12px; }
.tables { display: flex; gap: 24px; flex-wrap: wrap; align-items: flex-start; }
figure { margin: 0; }
figcaption { font-size: 12px; color: #495057; margin-top: 2px; }
svg { display: block; }
figure.side { display: flex; gap: 18px; align-items: flex-end; }
figure.side figcaption { max-width: 420px; font-size: 13px; }
.verdict { font-size: 15px; }
"#;

fn fmt(v: Option<f64>) -> String {
    match v {
        None => "&ndash;".into(),
        Some(v) if !v.is_finite() => format!("{v}"),
        Some(v) => {
            let a = v.abs();
            if a != 0.0 && !(1e-3..1e5).contains(&a) {
                format!("{v:.3e}")
            } else {
                format!("{v:.4}")
            }
        }
    }
}

fn pass_cell(pass: bool) -> &'static str {
    if pass {
        r#"<td class="pass">pass</td>"#
    } else {
        r#"<td class="fail">FAIL</td>"#
    }
}

/// The indices of the plan frames nearest `count` evenly spaced times over [0, T].
pub fn filmstrip_frames(times: &[f64], count: usize) -> Vec<usize> {
    let t_end = times.last().copied().unwrap_or(0.0);
    (0..count)
        .map(|k| {
            let t = t_end * k as f64 / (count.max(2) - 1) as f64;
            times
                .iter()
                .enumerate()
                .min_by(|a, b| (a.1 - t).abs().total_cmp(&(b.1 - t).abs()))
                .map_or(0, |x| x.0)
        })
        .collect()
}

/// The filmstrip `<svg>` of the report.
pub fn filmstrip(d: &ReportData) -> String {
    let times = d.times();
    let idx = filmstrip_frames(&times, FILMSTRIP_FRAMES);
    let poses = idx.iter().map(|&i| d.planned_pose(i)).collect();
    let realized = idx
        .iter()
        .map(|&i| {
            d.sim
                .as_ref()
                .and_then(|s| d.realized_pose(s.nearest(times[i])))
        })
        .collect();
    let t = idx.iter().map(|&i| times[i]).collect();
    filmstrip::layout(t, poses, realized, &d.surfaces).svg(&d.surfaces)
}

/// The animation `<svg>` of the report (every plan frame).
pub fn animation(d: &ReportData) -> String {
    let times = d.times();
    let poses: Vec<_> = (0..times.len()).map(|i| d.planned_pose(i)).collect();
    let realized: Option<Vec<_>> = d.sim.as_ref().map(|s| {
        times
            .iter()
            .filter_map(|&t| d.realized_pose(s.nearest(t)))
            .collect()
    });
    animation_svg(&times, &poses, realized.as_deref(), &d.surfaces)
}

fn task_section(d: &ReportData) -> String {
    let t = &d.plan.task;
    let s = &t.subject;
    let c = &t.container;
    let mut h = String::from(r#"<section id="task"><h2>Task and subject</h2><div class="tables">"#);
    let _ = write!(
        h,
        r#"<table id="subject-table"><tr><th colspan="2">Subject</th></tr>
<tr><td>stature</td><td class="num">{:.3} m</td></tr>
<tr><td>body mass</td><td class="num">{:.1} kg</td></tr>
<tr><td>sex</td><td>{}</td></tr>
<tr><td>age group</td><td>{}</td></tr>
<tr><td>anthropometry</td><td>{}</td></tr>
<tr><td>foot support (heel to toe)</td><td class="num">{:.3} to {:.3} m</td></tr></table>"#,
        s.stature_m,
        s.mass_kg,
        s.sex.name(),
        s.age_group.name(),
        s.anthropometry.name(),
        d.model.foot.heel_x_m,
        d.model.foot.toe_x_m
    );
    let station = |st: &crate::task::Station| {
        let place = if st.held {
            format!("held, box underside at {:.3} m", st.surface_height_m)
        } else if st.is_floor() {
            "the floor".to_string()
        } else {
            format!(
                "surface at {:.3} m, {:.2} m deep, box {:.3} m behind its front edge",
                st.surface_height_m, st.surface_depth_m, st.edge_inset_m
            )
        };
        format!(
            "{place}; container centre {:.3} m forward of the ankles",
            st.distance_m
        )
    };
    let _ = write!(
        h,
        r#"<table id="task-table"><tr><th colspan="2">Task: {}</th></tr>
<tr><td>duration T</td><td class="num">{} s ({} frames)</td></tr>
<tr><td>container (across x sagittal x height)</td><td class="num">{:.3} x {:.3} x {:.3} m, {:.1} kg</td></tr>
<tr><td>origin</td><td>{}</td></tr>
<tr><td>destination</td><td>{}</td></tr>"#,
        esc(if t.name.is_empty() {
            "(unnamed)"
        } else {
            &t.name
        }),
        t.duration_s,
        t.frames,
        c.length_m,
        c.width_m,
        c.height_m,
        c.mass_kg,
        esc(&station(&t.origin)),
        esc(&station(&t.destination))
    );
    if let Some(p) = &t.posture {
        for (label, m) in [
            ("start posture", &p.initial_deg),
            ("end posture", &p.final_deg),
        ] {
            if let Some(m) = m {
                let v: Vec<String> = JointId::ALL
                    .iter()
                    .map(|j| {
                        format!(
                            "{} {:.1}",
                            j.name(),
                            m.get(j.name()).copied().unwrap_or(f64::NAN)
                        )
                    })
                    .collect();
                let _ = write!(
                    h,
                    "<tr><td>{label} [deg]</td><td>{}</td></tr>",
                    esc(&v.join(", "))
                );
            }
        }
    }
    h.push_str("</table></div></section>\n");
    h
}

fn plan_section(d: &ReportData) -> String {
    let m = &d.meta;
    let mut h = String::from(r#"<section id="plan"><h2>Plan</h2>"#);
    let _ = write!(
        h,
        r#"<p>Solver <b>{}</b>, status <b class="{}">{}</b>{}; objective {} s (integral of the summed squared utilisation ratios, with the discomfort and box-jerk terms); {} iterations; {} s to solve.</p>"#,
        esc(if m.solver.is_empty() { "?" } else { &m.solver }),
        // An imported motion is neither solved nor failed: its limits are in the table below.
        match m.status.as_str() {
            "solved" => "pass",
            "imported" => "",
            _ => "fail",
        },
        esc(if m.status.is_empty() {
            "unknown"
        } else {
            &m.status
        }),
        m.status_detail
            .as_deref()
            .map(|s| format!(" ({})", esc(s)))
            .unwrap_or_default(),
        fmt(m.objective),
        m.iterations.map_or("?".into(), |i| i.to_string()),
        m.solve_time_s.map_or("?".into(), |t| format!("{t:.2}")),
    );
    if let Some(words) = &m.between_frames {
        let _ = write!(
            h,
            r#"<p id="between-frames"><b>Note:</b> {}.</p>"#,
            esc(words)
        );
    }
    if let Some(dg) = &m.diagnosis {
        let _ = write!(
            h,
            r#"<div id="diagnosis"><p><b>Why it did not plan ({}):</b> {}</p>"#,
            esc(&dg.cause),
            esc(&dg.summary)
        );
        if let Some((words, verified)) = &dg.change {
            let _ = write!(
                h,
                "<p><b>To make it feasible:</b> {} ({}).</p>",
                esc(words),
                if *verified {
                    "planned with the change: it solves"
                } else {
                    "from the workstation's geometry"
                }
            );
        }
        if !dg.alternatives.is_empty() {
            let v: Vec<String> = dg.alternatives.iter().map(|a| esc(a)).collect();
            let _ = write!(h, "<p>Or: {}.</p>", v.join("; or "));
        }
        h.push_str("</div>");
    }
    if m.objective_per_joint.len() == JOINT_COUNT {
        let v: Vec<String> = JointId::ALL
            .iter()
            .map(|j| format!("{} {}", j.name(), fmt(m.objective_per_joint[j.index()])))
            .collect();
        let _ = write!(
            h,
            "<p>Objective per joint [s] (the utilisation ratios alone): {}.</p>",
            v.join(", ")
        );
    }
    if !m.constraints.is_empty() {
        h.push_str(
            r#"<details><summary>Constraint families (worst value over the motion)</summary><table id="constraints-table"><tr><th>constraint</th><th>worst</th><th>bound</th><th>limit</th><th>unit</th><th>at t [s]</th><th>satisfied</th></tr>"#,
        );
        for c in &m.constraints {
            let _ = write!(
                h,
                r#"<tr><td>{}</td><td class="num">{}</td><td>{}</td><td class="num">{}</td><td>{}</td><td class="num">{}</td>{}</tr>"#,
                esc(&c.name),
                fmt(c.worst),
                if c.bound == "upper" { "&le;" } else { "&ge;" },
                fmt(c.limit),
                esc(&c.unit),
                c.at_t_s.map_or("&ndash;".into(), |t| format!("{t:.3}")),
                pass_cell(c.satisfied)
            );
        }
        h.push_str("</table></details>");
    }
    h.push_str("</section>\n");
    h
}

fn check_section(d: &ReportData) -> String {
    let mut h = String::from(r#"<section id="checks"><h2>Check in MuJoCo</h2>"#);
    let Some(c) = &d.check else {
        h.push_str(
            r#"<p class="note" id="no-check">No check was run for this plan: run <code>liftsim report PLAN --check</code> (or <code>liftsim check PLAN</code> before the report).</p></section>"#,
        );
        return h;
    };
    h.push_str(&check_table(c));
    h.push_str("</section>\n");
    h
}

fn check_table(c: &CheckTable) -> String {
    let mut h = format!(
        r#"<p class="verdict">Verdict: <span class="{}">{}</span> ({} of {} checks pass). Source: {}.</p>"#,
        if c.pass { "pass" } else { "fail" },
        if c.pass { "PASS" } else { "FAIL" },
        c.rows.iter().filter(|r| r.pass).count(),
        c.rows.len(),
        esc(&c.source)
    );
    // Older check.json files do not record whether a limit is an upper or a lower one: the
    // column is shown when it is known.
    let ops = c.rows.iter().any(|r| r.op.is_some());
    let _ = write!(
        h,
        r#"<table id="check-table"><tr><th>check</th><th>value</th>{}<th>limit</th><th>unit</th><th>result</th><th>where / when</th></tr>"#,
        if ops { "<th></th>" } else { "" }
    );
    for r in &c.rows {
        let op = match r.op {
            Some("<=") => "<td>&le;</td>",
            Some(">=") => "<td>&ge;</td>",
            _ if ops => "<td></td>",
            _ => "",
        };
        let _ = write!(
            h,
            r#"<tr><td>{}</td><td class="num">{}</td>{op}<td class="num">{}</td><td>{}</td>{}<td>{}</td></tr>"#,
            esc(&r.name),
            fmt(r.value),
            fmt(r.limit),
            esc(&r.unit),
            pass_cell(r.pass),
            esc(&r.detail)
        );
    }
    h.push_str("</table>");
    if !c.joints.is_empty() {
        h.push_str(r#"<table id="check-joints"><tr><th>joint</th><th>RMS angle error [deg]</th><th>largest angle error [deg]</th><th>at t [s]</th><th>feedback share [%]</th><th>peak realized |tau|/S [%]</th><th>mj_inverse rel. error [-]</th></tr>"#);
        for j in &c.joints {
            let _ = write!(
                h,
                r#"<tr><td>{}</td><td class="num">{}</td><td class="num">{}</td><td class="num">{}</td><td class="num">{}</td><td class="num">{}</td><td class="num">{}</td></tr>"#,
                esc(&j.name),
                j.tracking_rms_deg
                    .map_or("&ndash;".into(), |v| format!("{v:.3}")),
                j.tracking_max_deg
                    .map_or("&ndash;".into(), |v| format!("{v:.3}")),
                j.tracking_max_at_s
                    .map_or("&ndash;".into(), |v| format!("{v:.3}")),
                j.feedback_share
                    .map_or("&ndash;".into(), |v| format!("{:.1}", 100.0 * v)),
                j.peak_utilisation
                    .map_or("&ndash;".into(), |v| format!("{:.1}", 100.0 * v)),
                j.dynamics_rel_error
                    .map_or("&ndash;".into(), |v| format!("{v:.2e}")),
            );
        }
        h.push_str("</table>");
    }
    h
}

fn niosh_section(d: &ReportData) -> String {
    let mut h = String::from(r#"<section id="niosh"><h2>Revised NIOSH lifting equation</h2>"#);
    match &d.niosh {
        Err(e) => {
            let _ = write!(
                h,
                r#"<p class="note">The NIOSH lifting equation could not be evaluated: {}</p>"#,
                esc(e)
            );
        }
        Ok(r) => h.push_str(&niosh_table(r)),
    }
    h.push_str("</section>\n");
    h
}

fn niosh_table(r: &NioshResult) -> String {
    let mut h = format!(
        "<p>Waters et al. (1993), NIOSH Pub. 94-110: RWL = 23 kg &times; HM &times; VM &times; DM &times; AM &times; FM &times; CM, LI = load / RWL. Load {:.1} kg, {} lifts/min, {} h ({}), {} coupling. H is the container centre's distance from the ankles, V its height, D the vertical travel; A = 0 (sagittal lift).</p>",
        r.load_kg,
        r.frequency_lifts_per_min,
        r.duration_h,
        esc(r.duration_category.label()),
        r.coupling.name()
    );
    h.push_str(r#"<table id="niosh-table"><tr><th></th><th>origin</th><th>destination</th></tr>"#);
    // (label, value, decimals)
    type Row = (&'static str, fn(&StationNiosh) -> f64, usize);
    let rows: [Row; 12] = [
        ("H, horizontal [cm]", |x| x.h_cm, 1),
        ("V, vertical [cm]", |x| x.v_cm, 1),
        ("D, travel [cm]", |x| x.d_cm, 1),
        ("A, asymmetry [deg]", |x| x.a_deg, 0),
        ("HM horizontal multiplier", |x| x.hm, 3),
        ("VM vertical multiplier", |x| x.vm, 3),
        ("DM distance multiplier", |x| x.dm, 3),
        ("AM asymmetric multiplier", |x| x.am, 3),
        ("FM frequency multiplier", |x| x.fm, 3),
        ("CM coupling multiplier", |x| x.cm, 3),
        ("RWL [kg]", |x| x.rwl_kg, 2),
        ("LI = load / RWL", |x| x.li, 2),
    ];
    for (label, f, p) in rows {
        let v = |x: f64| {
            if x.is_finite() {
                format!("{x:.p$}")
            } else {
                "inf".into()
            }
        };
        let _ = write!(
            h,
            r#"<tr><td>{}</td><td class="num">{}</td><td class="num">{}</td></tr>"#,
            esc(label),
            v(f(&r.origin)),
            v(f(&r.destination))
        );
    }
    h.push_str("</table>");
    let li = if r.li.is_finite() {
        format!("{:.2}", r.li)
    } else {
        "inf".into()
    };
    let _ = write!(
        h,
        r#"<p class="verdict" id="niosh-verdict">Governing: {} (lower RWL): RWL {:.2} kg, LI {} &rarr; <b>{}</b>.</p>"#,
        match r.governing {
            Governing::Origin => "origin",
            Governing::Destination => "destination",
        },
        r.rwl_kg,
        li,
        esc(r.risk().label())
    );
    h
}

/// The whole page.
pub fn page(d: &ReportData) -> String {
    let t = &d.plan.task;
    let title = format!(
        "liftsim report: {}",
        if t.name.is_empty() { "task" } else { &t.name }
    );
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>{CSS}</style></head><body>\n",
        esc(&title)
    );
    let _ = write!(
        h,
        r#"<h1>{}</h1><p class="meta">Plan <code>{}</code>; liftsim {}. Units are SI; angles are in degrees. Blue: planned; orange: realized in MuJoCo (tracking run: the planned torques with a weak joint PD, every contact).</p>"#,
        esc(&title),
        esc(&d.plan_path.display().to_string()),
        env!("CARGO_PKG_VERSION")
    );
    for note in &d.notes {
        let _ = write!(h, r#"<p class="note">{}</p>"#, esc(note));
    }
    if d.sim.is_none() {
        h.push_str(r#"<p class="note" id="no-simulation">No simulation was run for this plan: the figures show the plan only. Run <code>liftsim report PLAN --check</code> (or <code>liftsim simulate PLAN</code> and <code>liftsim check PLAN</code> first) for the realized motion and the check table.</p>"#);
    } else if let Some(s) = &d.sim {
        let _ = write!(h, r#"<p class="meta">Simulation: {}.</p>"#, esc(&s.source));
    }
    h.push_str(&task_section(d));
    h.push_str(&plan_section(d));
    // The low back beside the plan's own figures: the number an ergonomist asks for first.
    h.push_str(&crate::report::back::section(d));

    h.push_str(r#"<section id="motion"><h2>The lift, to scale</h2><figure>"#);
    h.push_str(&filmstrip(d));
    let _ = write!(
        h,
        "<figcaption>{FILMSTRIP_FRAMES} frames evenly spaced over T, every frame at the same scale (the bar is 0.5 m): body (blue), container, floor and surfaces; the green dot is the centre of mass.{}</figcaption></figure>",
        if d.sim.is_some() {
            " The translucent orange figure is the simulated body at the same time."
        } else {
            ""
        }
    );
    h.push_str(r#"<figure class="side" style="margin-top:12px">"#);
    h.push_str(&animation(d));
    let _ = writeln!(
        h,
        "<figcaption>Animation (SVG, also written as <code>animation.svg</code>): every plan frame, played {SLOW_MOTION}&times; slower than real time, the last frame held {HOLD_S} s; the bar shows the time from 0 to T.</figcaption></figure></section>"
    );

    h.push_str(r#"<section id="joints"><h2>Joints: angle, torque against strength, utilisation</h2><p>Per joint, left to right: the joint angle (planned and realized, with the range of motion); the magnitude of the torque against the strength in the torque's direction; the utilisation ratio |tau| / S, the quantity whose squares the planner's objective integrates.</p><div class="grid3">"#);
    match joint_limits(&d.model, Some(t)) {
        Ok(limits) => {
            for j in JointId::ALL {
                for c in joint_charts(j, &d.plan.frames, d.sim.as_ref(), &limits) {
                    h.push_str(&c.svg());
                }
            }
        }
        Err(e) => {
            let _ = write!(h, r#"<p class="note">{}</p>"#, esc(&e.to_string()));
        }
    }
    h.push_str("</div></section>\n");

    h.push_str(r#"<section id="balance-section"><h2>Balance and the container's path</h2><div class="grid2">"#);
    h.push_str(&balance_chart(d).svg());
    let times = d.times();
    let outline: Vec<f64> = filmstrip_frames(&times, FILMSTRIP_FRAMES)
        .into_iter()
        .map(|i| times[i])
        .collect();
    h.push_str(&container_path_chart(d, &outline).svg());
    h.push_str("</div><p>Left: the centre of mass (horizontal position) and the centre of pressure under the foot against the support from heel to toe; the planner keeps the centre of pressure inside its margin. Right: the container's centre against the floor and the task's table or shelf tops, to scale, with the box's outline at the filmstrip's times.</p></section>\n");

    h.push_str(&crate::report::ground_reaction::section(d));
    h.push_str(&check_section(d));
    h.push_str(&niosh_section(d));
    h.push_str("</body></html>\n");
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filmstrip_frames_span_the_motion() {
        let times: Vec<f64> = (0..60).map(|i| 1.2 * i as f64 / 59.0).collect();
        let idx = filmstrip_frames(&times, 8);
        assert_eq!(idx.len(), 8);
        assert_eq!(idx[0], 0);
        assert_eq!(idx[7], 59);
        assert!(idx.windows(2).all(|w| w[0] < w[1]));
    }
}
