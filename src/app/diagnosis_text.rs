//! A plan's diagnosis as the terminal shows it.

use std::fmt::Write;

use crate::plan::diagnosis::Diagnosis;

/// The diagnosis in a few lines: what blocks the lift, the change that makes it feasible and
/// the other changes that also do, and what the search did.
pub fn diagnosis_lines(d: &Diagnosis) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "why ({}): {}", d.cause.name(), d.summary);
    match &d.change {
        Some(c) if c.verified => {
            let _ = writeln!(out, "to make it feasible: {} (planned: solves)", c.words());
        }
        Some(c) => {
            let _ = writeln!(
                out,
                "to make it feasible: {} (from the geometry)",
                c.words()
            );
        }
        None => {}
    }
    for c in &d.alternatives {
        let _ = writeln!(out, "  or: {}", c.words());
    }
    if !d.search.is_empty() {
        let _ = writeln!(out, "search: {}", d.search);
    }
    out
}
