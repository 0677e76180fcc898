//! The collision checks: every contact besides the foot on the floor and the container on its
//! own resting surface near the start or the end.

use crate::check::report::Check;
use crate::check::samples::{ContactRecord, Samples};
use crate::check::tolerances::Tolerances;

/// `collisions.force` [N] and `collisions.penetration` [m] of the run `smp`.
pub(super) fn collisions(smp: &Samples, tol: &Tolerances) -> Vec<Check> {
    let mut checks = Vec::new();
    let unexpected: Vec<&ContactRecord> = smp.contacts.iter().filter(|c| !c.expected).collect();
    let list = |recs: &[&ContactRecord]| {
        recs.iter()
            .map(|c| {
                format!(
                    "{}-{} {:.3}-{:.3} s, {:.1} N at {:.3} s, {:.1} mm deep",
                    c.geoms.0,
                    c.geoms.1,
                    c.first_s,
                    c.last_s,
                    c.max_force_n,
                    c.max_force_at_s,
                    1e3 * c.max_penetration_m
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    let expected: Vec<&ContactRecord> = smp.contacts.iter().filter(|c| c.expected).collect();
    let detail = if unexpected.is_empty() {
        format!(
            "no unexpected contact{}",
            if expected.is_empty() {
                String::new()
            } else {
                format!(" (expected: {})", list(&expected))
            }
        )
    } else {
        format!("unexpected: {}", list(&unexpected))
    };
    let fmax = unexpected.iter().map(|c| c.max_force_n).fold(0.0, f64::max);
    let pmax = unexpected
        .iter()
        .map(|c| c.max_penetration_m)
        .fold(0.0, f64::max);
    checks.push(Check::upper(
        "collisions.force",
        fmax,
        tol.collision_force_n,
        "N",
        detail.clone(),
    ));
    checks.push(Check::upper(
        "collisions.penetration",
        pmax,
        tol.collision_penetration_m,
        "m",
        detail,
    ));

    checks
}
