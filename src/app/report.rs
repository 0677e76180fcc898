//! `liftsim report PLAN [--check] -o DIR`: the HTML report of a plan (see [`crate::report`]).
//!
//! With `--check` the plan is simulated (the tracking run; `sim.csv` and `sim.sto` are written
//! beside the plan, as `liftsim simulate` does) and checked (`check.json` beside the plan, as
//! `liftsim check` does), and the page shows the realized motion and the check table. Without
//! it the page uses the `sim.csv` and `check.json` beside the plan when they are there and no
//! older than the plan, and otherwise says that no simulation was run.
//!
//! Writes `DIR/report.html` (self-contained) and `DIR/animation.svg`, each atomically.

use std::path::{Path, PathBuf};
use std::time::SystemTime;

use crate::check::{run_check, CheckOptions};
use crate::error::{Error, Result};
use crate::output::write_atomic;
use crate::plan::read::read_plan;
use crate::report::{CheckTable, PlanMeta, ReportData, SimTrace};
use crate::sim::playback::{simulate_plan, write_simulation};

pub(crate) fn plan_dir(plan_path: &Path) -> PathBuf {
    plan_path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

fn modified(p: &Path) -> Option<SystemTime> {
    std::fs::metadata(p).and_then(|m| m.modified()).ok()
}

/// A result file beside the plan, if it exists and is no older than the plan; otherwise why
/// not (as a note for the page), or nothing when it is simply absent.
pub(crate) fn fresh_beside(plan_path: &Path, name: &str) -> (Option<PathBuf>, Option<String>) {
    let p = plan_dir(plan_path).join(name);
    if !p.is_file() {
        return (None, None);
    }
    match (modified(&p), modified(plan_path)) {
        (Some(f), Some(plan)) if f < plan => (
            None,
            Some(format!(
                "{} is older than the plan and was not used; run liftsim report with --check to refresh it.",
                p.display()
            )),
        ),
        _ => (Some(p), None),
    }
}

/// Gathers the report's data for `plan_path`; with `check`, simulates and checks the plan first.
pub fn build_report(plan_path: &Path, check: bool) -> Result<ReportData> {
    let text = std::fs::read_to_string(plan_path).map_err(|e| Error::io(plan_path, e))?;
    let plan = read_plan(plan_path)?;
    let meta = serde_json::from_str(&text)
        .map(|v| PlanMeta::from_json(&v))
        .unwrap_or_default();
    let mut data = ReportData::new(plan, meta)?;
    if check {
        let report = run_check(plan_path, None, &CheckOptions::default())?;
        let dir = plan_dir(plan_path);
        data.check = Some(CheckTable::from_report(
            &report,
            &format!(
                "checked for this report, {}",
                dir.join("check.json").display()
            ),
        ));
        let sim = simulate_plan(&data.plan)?;
        write_simulation(&sim, &dir)?;
        data.sim = Some(SimTrace::from_simulation(
            &sim,
            &format!(
                "simulated for this report (tracking run), {}",
                dir.join("sim.csv").display()
            ),
        ));
    } else {
        let (sim_path, note) = fresh_beside(plan_path, "sim.csv");
        data.notes.extend(note);
        if let Some(p) = sim_path {
            let text = std::fs::read_to_string(&p).map_err(|e| Error::io(&p, e))?;
            data.sim = Some(SimTrace::from_csv(&text, &p)?);
        }
        let (check_path, note) = fresh_beside(plan_path, "check.json");
        data.notes.extend(note);
        if let Some(p) = check_path {
            let text = std::fs::read_to_string(&p).map_err(|e| Error::io(&p, e))?;
            data.check = Some(CheckTable::from_json(&text, &p)?);
        }
    }
    Ok(data)
}

/// Builds the report of `plan_path` into `out_dir` and returns the text to print, ending with
/// the line `Report: DIR/report.html`.
pub fn run_report(plan_path: &Path, check: bool, out_dir: &Path) -> Result<String> {
    let data = build_report(plan_path, check)?;
    let html = data.html();
    let anim = out_dir.join("animation.svg");
    write_atomic(&anim, data.animation_svg().as_bytes())?;
    let page = out_dir.join("report.html");
    write_atomic(&page, html.as_bytes())?;
    let mut out = String::new();
    out.push_str(&format!(
        "simulation: {}\ncheck: {}\n",
        data.sim
            .as_ref()
            .map_or("none (the page shows the plan only)".into(), |s| s
                .source
                .clone()),
        data.check.as_ref().map_or("none".into(), |c| format!(
            "{} ({})",
            if c.pass { "PASS" } else { "FAIL" },
            c.source
        ))
    ));
    out.push_str(&format!("  -> {}\n", anim.display()));
    out.push_str(&format!("Report: {}\n", page.display()));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_result_older_than_the_plan_is_not_used() {
        let dir = std::env::temp_dir().join(format!("liftsim-report-fresh-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let plan = dir.join("plan.json");
        std::fs::write(&plan, "{}").unwrap();
        assert_eq!(fresh_beside(&plan, "sim.csv"), (None, None), "absent");
        let sim = dir.join("sim.csv");
        std::fs::write(&sim, "t_s\n").unwrap();
        assert_eq!(fresh_beside(&plan, "sim.csv").0, Some(sim.clone()));
        let old = SystemTime::now() - std::time::Duration::from_secs(3600);
        std::fs::File::options()
            .write(true)
            .open(&sim)
            .unwrap()
            .set_modified(old)
            .unwrap();
        let (p, note) = fresh_beside(&plan, "sim.csv");
        assert_eq!(p, None);
        assert!(note.unwrap().contains("older than the plan"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
