//! `liftsim batch TASKS -o OUT [--jobs N] [--shard I/N]` and
//! `liftsim batch --merge OUT1 OUT2 ... -o MERGED`: the text printed after a batch or a merge.

use std::path::{Path, PathBuf};

use crate::batch::merge::merge_summaries;
use crate::batch::{run_batch, BatchOptions, Shard};
use crate::error::Result;

/// Runs (or resumes) a batch and returns its closing report.
pub fn run_batch_command(
    tasks: &Path,
    out: &Path,
    jobs: Option<usize>,
    shard: Option<&str>,
    suggest_changes: bool,
) -> Result<String> {
    let options = BatchOptions {
        jobs,
        shard: shard.map(Shard::parse).transpose()?,
        suggest_changes,
        ..BatchOptions::default()
    };
    let o = run_batch(tasks, out, &options)?;
    let shard_text = options
        .shard
        .map(|s| format!(" (shard {} of {} tasks)", s.label(), o.tasks_total))
        .unwrap_or_default();
    let causes = if o.by_cause.is_empty() {
        String::new()
    } else {
        let v: Vec<String> = o.by_cause.iter().map(|(c, n)| format!("{c} {n}")).collect();
        format!("did not plan, by cause: {}\n", v.join(", "))
    };
    let between = if o.between_frames.is_empty() {
        String::new()
    } else {
        let mut v: Vec<(&String, &usize)> = o.between_frames.iter().collect();
        v.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
        let v: Vec<String> = v.iter().map(|(f, n)| format!("{f} {n}")).collect();
        format!(
            "{} solved plans pass a limit between their frames, which the planner could not \
             hold there (each row's `between_frames`; plan with more frames): {}\n",
            o.passing_between_frames,
            v.join(", ")
        )
    };
    let back = back_text(&o.summaries[0]);
    Ok(format!(
        "batch: {} tasks{shard_text}: {} run now, {} already done; {} solved and passed every \
         check, {} errors; {:.1} s\n{causes}{between}{back}{}\n{}\n",
        o.tasks_in_shard,
        o.ran,
        o.skipped,
        o.passed,
        o.errors,
        o.wall_time_s,
        o.summaries[0].display(),
        o.summaries[1].display()
    ))
}

/// The low back across the summary's rows (empty when no row has a plan's compression or
/// the summary cannot be read back).
fn back_text(summary_jsonl: &Path) -> String {
    crate::batch::summary::read_summary_jsonl(summary_jsonl)
        .ok()
        .and_then(|rows| crate::batch::back::CompressionStudy::of(&rows))
        .map(|s| s.text())
        .unwrap_or_default()
}

/// Merges the summaries of batch folders and returns the report.
pub fn run_merge_command(dirs: &[PathBuf], out: &Path) -> Result<String> {
    let o = merge_summaries(dirs, out)?;
    Ok(format!(
        "merged {} rows from {} folders\n{}{}\n{}\n",
        o.rows,
        dirs.len(),
        back_text(&o.summaries[0]),
        o.summaries[0].display(),
        o.summaries[1].display()
    ))
}
