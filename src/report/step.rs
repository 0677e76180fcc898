//! The page of a lift with a step ([`crate::plan::step`]): the whole lift in the room (both
//! stances, the step between them), the box's path and the feet along the whole time, the
//! step's checks, and each lift's own page beside it.

use std::fmt::Write as _;

use crate::check::Check;
use crate::dynamics::HeldLoad;
use crate::export::SurfaceSlab;
use crate::plan::step::{StepPlanFile, PHASE_DIRS};
use crate::report::figure::{esc, Chart, Series};
use crate::report::filmstrip::{self, Pose};
use crate::report::ReportData;
use crate::task::Task;

/// One lift of the step as the page shows it: its report data, when it starts in the whole
/// lift [s] and its stance's forward move [m].
pub struct StepLift<'a> {
    /// The lift's report data (its plan, and its simulation and check when present).
    pub data: &'a ReportData,
    /// Start of the lift in the whole lift's time [s].
    pub starts_at_s: f64,
    /// Forward move of the feet from where they stood at t = 0 [m].
    pub stance_x_m: f64,
}

impl StepLift<'_> {
    fn load(&self) -> (&HeldLoad, &crate::task::Container) {
        (&self.data.load, &self.data.plan.task.container)
    }

    /// The planned pose at plan frame `i`, in the room.
    fn planned(&self, i: usize) -> Pose {
        let d = self.data;
        filmstrip::pose(
            &d.model,
            Some(self.load()),
            &d.plan.frames[i].q,
            [self.stance_x_m, 0.0, 0.0],
        )
    }

    /// The simulated pose nearest the plan's time `t` [s] of this lift, in the room.
    fn realized(&self, t: f64) -> Option<Pose> {
        let s = self.data.sim.as_ref()?;
        let k = s.nearest(t);
        let r = s.root[k];
        Some(filmstrip::pose(
            &self.data.model,
            Some(self.load()),
            &s.q_sim[k],
            [r[0] + self.stance_x_m, r[1], r[2]],
        ))
    }

    fn duration_s(&self) -> f64 {
        self.data.plan.frames.last().map_or(0.0, |f| f.t)
    }
}

fn centre(p: &Pose) -> Option<(f64, f64)> {
    let b = p.container?;
    let n = b.len() as f64;
    Some((
        b.iter().map(|c| c.x).sum::<f64>() / n,
        b.iter().map(|c| c.y).sum::<f64>() / n,
    ))
}

/// The filmstrip of the whole lift in the room: each lift's start, middle and end, the feet
/// where they stand then.
fn room_filmstrip(lifts: &[StepLift], surfaces: &[SurfaceSlab]) -> String {
    let (mut times, mut poses, mut realized) = (Vec::new(), Vec::new(), Vec::new());
    for l in lifts {
        let n = l.data.plan.frames.len();
        for i in [0, n / 2, n.saturating_sub(1)] {
            let t = l.data.plan.frames[i].t;
            times.push(l.starts_at_s + t);
            poses.push(l.planned(i));
            realized.push(l.realized(t));
        }
    }
    filmstrip::layout(times, poses, realized, surfaces).svg(surfaces)
}

/// The box's forward position and height, and the ankle's forward position, along the whole
/// lift [m]; the step's stretch dashed (taken at rest, not simulated).
fn path_chart(lifts: &[StepLift]) -> String {
    let mut chart = Chart::new(
        "step-path",
        "The box and the feet along the whole lift",
        "time [s]",
        "position [m]",
        (1160.0, 300.0),
    );
    let mut ends = Vec::new();
    for l in lifts {
        let pts: Vec<(f64, (f64, f64))> = (0..l.data.plan.frames.len())
            .filter_map(|i| {
                centre(&l.planned(i)).map(|c| (l.starts_at_s + l.data.plan.frames[i].t, c))
            })
            .collect();
        // Both lifts' lines share their labels, so the legend names each quantity once.
        chart.series.push(Series::line(
            "box centre, forward of the starting ankle",
            pts.iter().map(|&(t, c)| (t, c.0)).collect(),
            "#1c7ed6",
        ));
        chart.series.push(Series::line(
            "box centre, height",
            pts.iter().map(|&(t, c)| (t, c.1)).collect(),
            "#e8590c",
        ));
        let (t0, t1) = (l.starts_at_s, l.starts_at_s + l.duration_s());
        chart.series.push(Series::line(
            "ankle, forward of its start",
            vec![(t0, l.stance_x_m), (t1, l.stance_x_m)],
            "#495057",
        ));
        ends.push((
            t0,
            t1,
            pts.first().map(|p| p.1),
            pts.last().map(|p| p.1),
            l.stance_x_m,
        ));
    }
    if let [a, b] = ends.as_slice() {
        // The step: the box held still on the body while the feet move forward.
        chart.series.push(Series::dashed(
            "the step (taken at rest: straight lines, not planned)",
            vec![(a.1, a.4), (b.0, b.4)],
            "#495057",
        ));
        if let (Some(p), Some(q)) = (a.3, b.2) {
            chart
                .series
                .push(Series::dashed("", vec![(a.1, p.0), (b.0, q.0)], "#1c7ed6"));
            chart
                .series
                .push(Series::dashed("", vec![(a.1, p.1), (b.0, q.1)], "#e8590c"));
        }
    }
    chart.svg()
}

fn pass_cell(pass: bool) -> &'static str {
    if pass {
        r#"<td class="pass">PASS</td>"#
    } else {
        r#"<td class="fail">FAIL</td>"#
    }
}

/// The step's page. `task` is the whole task (with its `[step]`); `step_checks` the checks of
/// the step between the lifts, when checked.
pub fn step_page(
    file: &StepPlanFile,
    task: &Task,
    lifts: &[StepLift],
    surfaces: &[SurfaceSlab],
    step_checks: Option<&[Check]>,
) -> String {
    let title = format!(
        "liftsim report: {} (a lift with a step)",
        if task.name.is_empty() {
            "task"
        } else {
            &task.name
        }
    );
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>{}</style></head><body>\n",
        esc(&title),
        crate::report::html::CSS
    );
    let _ = write!(
        h,
        r#"<h1>{}</h1><p class="meta">Step plan <code>{}</code>; liftsim {}. Units are SI. Blue: planned; orange: realized in MuJoCo, each lift on its own stance.</p>"#,
        esc(&title),
        esc(&file.path.display().to_string()),
        env!("CARGO_PKG_VERSION")
    );
    let _ = write!(
        h,
        r#"<section id="step"><h2>The step</h2><p id="step-words">Status <b>{}</b>: {}.</p><p>The step is taken at rest, in the posture the first lift ends in and the second starts from: both feet move {:.2} m forward from t = {:.2} s to {:.2} s. The two lifts are planned and simulated each on its own stance (the feet in contact, balance on those feet); the step itself (one foot at a time, the weight moving over) is not simulated (docs/step.md).</p>"#,
        esc(&file.status),
        esc(&file.words),
        file.length_m,
        file.at_s.0,
        file.at_s.1
    );
    h.push_str(r#"<table id="step-lifts"><tr><th>lift</th><th>starts at [s]</th><th>lasts [s]</th><th>ankle forward of its start [m]</th><th>planned</th><th>check</th><th>its page</th></tr>"#);
    for (k, l) in lifts.iter().enumerate() {
        let _ = write!(
            h,
            r#"<tr><td>{}</td><td class="num">{:.2}</td><td class="num">{:.2}</td><td class="num">{:.2}</td><td>{}</td>{}<td><a href="{}/report.html">{}/report.html</a></td></tr>"#,
            ["before the step", "after the step"][k.min(1)],
            l.starts_at_s,
            l.duration_s(),
            l.stance_x_m,
            esc(&l.data.meta.status),
            l.data
                .check
                .as_ref()
                .map_or(r#"<td>not checked</td>"#.to_string(), |c| pass_cell(c.pass)
                    .to_string()),
            PHASE_DIRS[k.min(1)],
            PHASE_DIRS[k.min(1)]
        );
    }
    h.push_str("</table></section>\n");
    let _ = write!(
        h,
        r#"<section id="room"><h2>The lift in the room</h2><figure>{}<figcaption>Each lift at its start, middle and end, to scale, the feet where they stand then (distances from the ankle where it stands at t = 0); the third and fourth panels are the two ends of the step.</figcaption></figure>"#,
        room_filmstrip(lifts, surfaces)
    );
    let _ = write!(
        h,
        r#"<figure>{}<figcaption>The box's centre and the ankle, forward of where the ankle stands at t = 0, and the box's height; dashed: the step.</figcaption></figure></section>"#,
        path_chart(lifts)
    );
    h.push_str(r#"<section id="step-check"><h2>Check of the step</h2>"#);
    match step_checks {
        Some(checks) => {
            h.push_str(r#"<table id="step-check-table"><tr><th>check</th><th>value</th><th>limit</th><th>unit</th><th>result</th><th>where / when</th></tr>"#);
            for c in checks {
                let _ = write!(
                    h,
                    r#"<tr><td>{}</td><td class="num">{:.4}</td><td class="num">{:.4}</td><td>{}</td>{}<td>{}</td></tr>"#,
                    esc(&c.name),
                    c.value,
                    c.limit,
                    esc(&c.unit),
                    pass_cell(c.pass),
                    esc(&c.detail)
                );
            }
            h.push_str("</table>");
        }
        None => h.push_str(
            r#"<p class="note">Not checked: run <code>liftsim report PLAN --check</code> or <code>liftsim check PLAN</code> first.</p>"#,
        ),
    }
    h.push_str("</section>\n</body></html>\n");
    h
}
