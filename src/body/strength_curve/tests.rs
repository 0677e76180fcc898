//! Unit tests of [`super`] (strength_curve).

use super::*;
use crate::body::range_of_motion::default_range_of_motion;
use crate::body::strength::SIDES;
use crate::body::subject::{AgeGroup, Sex};
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};

fn young_man() -> Subject {
    Subject::new(1.75, 75.0, Sex::Male, AgeGroup::Young).unwrap()
}

fn all_groups() -> Vec<Subject> {
    let mut v = Vec::new();
    for sex in [Sex::Male, Sex::Female] {
        for age in [AgeGroup::Young, AgeGroup::Middle, AgeGroup::Old] {
            v.push(Subject::new(1.7, 70.0, sex, age).unwrap());
        }
    }
    v
}

#[test]
fn isometric_peak_equals_peak_strength() {
    for subject in all_groups() {
        let peaks = peak_strength(&subject).unwrap();
        let model = StrengthModel::new(&subject).unwrap();
        for static_only in [false, true] {
            let m = model.clone().with_static_only(static_only);
            // The lumped hip is in series with the lumbar spine: see its own test.
            for j in JointId::ALL.into_iter().filter(|j| *j != JointId::Hip) {
                let p = peaks[j.index()];
                for (g, expected) in [
                    (MuscleGroup::Flexors, p.flexion_nm),
                    (MuscleGroup::Extensors, p.extension_nm),
                ] {
                    assert_eq!(m.peak_nm(j, g), expected);
                    let th = m.peak_angle_rad(j, g);
                    let s = m.group_strength(j, g, th, 0.0);
                    assert!(
                        (s - expected).abs() <= 1e-12 * expected,
                        "{j} {g:?}: {s} vs {expected}"
                    );
                    // Far from tau = 0 the blended strength is that group's.
                    let tau = g.shortening_sign() * 1e3 * m.blend_width_nm(j);
                    assert!((m.strength(j, th, 0.0, tau) - expected).abs() <= 1e-12 * expected);
                    // It is the maximum over angle.
                    for i in -400..=400 {
                        let t = th + i as f64 * 0.01;
                        assert!(m.group_strength(j, g, t, 0.0) <= expected * (1.0 + 1e-12));
                    }
                }
            }
        }
    }
}

#[test]
fn gradients_match_central_differences() {
    let rom = default_range_of_motion().unwrap();
    let mut rng = SmallRng::seed_from_u64(1994);
    let subjects = all_groups();
    let mut checked = 0;
    for n in 0..6000 {
        let subject = &subjects[n % subjects.len()];
        let model = StrengthModel::new(subject)
            .unwrap()
            .with_static_only(n % 5 == 0);
        let j = JointId::ALL[rng.random_range(0..JOINT_COUNT)];
        let r = rom[j.index()];
        let th = rng.random_range(r.min_rad - 1.0..r.max_rad + 1.0);
        let om = match n % 3 {
            0 => rng.random_range(-0.12..0.12), // across the zero-velocity bridge
            1 => rng.random_range(-4.0..4.0),
            _ => rng.random_range(-25.0..25.0),
        };
        let tw = model.blend_width_nm(j);
        let tau = if n % 2 == 0 {
            tw * rng.random_range(-8.0..8.0)
        } else {
            30.0 * tw * rng.random_range(-1.5..1.5)
        };
        let (s, ds_th, ds_om, ds_tau) = model.strength_with_gradient(j, th, om, tau);
        let h = 1e-6;
        let fd_th =
            (model.strength(j, th + h, om, tau) - model.strength(j, th - h, om, tau)) / (2.0 * h);
        let fd_om =
            (model.strength(j, th, om + h, tau) - model.strength(j, th, om - h, tau)) / (2.0 * h);
        let ht = h * tw;
        let fd_tau = (model.strength(j, th, om, tau + ht) - model.strength(j, th, om, tau - ht))
            / (2.0 * ht);
        let close = |an: f64, fd: f64, scale: f64| (an - fd).abs() <= 1e-5 * an.abs().max(scale);
        assert!(
            close(ds_th, fd_th, 1e-3 * s),
            "{j} th {th} om {om} tau {tau}: dS/dth {ds_th} vs {fd_th}"
        );
        assert!(
            close(ds_om, fd_om, 1e-3 * s),
            "{j} th {th} om {om} tau {tau}: dS/dom {ds_om} vs {fd_om}"
        );
        assert!(
            close(ds_tau, fd_tau, 1e-3 * s / tw),
            "{j} th {th} om {om} tau {tau}: dS/dtau {ds_tau} vs {fd_tau}"
        );
        if model.static_only {
            assert_eq!(ds_om, 0.0);
        }
        checked += 1;
    }
    assert_eq!(checked, 6000);
}

#[test]
fn direction_switch_is_continuous_and_smooth_across_zero_torque() {
    let model = StrengthModel::new(&young_man()).unwrap();
    for j in JointId::ALL {
        let tw = model.blend_width_nm(j);
        for th in [-0.2, 0.3, 0.9, 1.6] {
            for om in [0.0, 0.7, -1.3] {
                let sf = model.group_strength(j, MuscleGroup::Flexors, th, om);
                let se = model.group_strength(j, MuscleGroup::Extensors, th, om);
                let (s0, _, _, g0) = model.strength_with_gradient(j, th, om, 0.0);
                assert!((s0 - 0.5 * (sf + se)).abs() <= 1e-12 * s0);
                assert!((g0 - 0.25 * (sf - se) / tw).abs() <= 1e-12 * (g0.abs() + 1e-12));
                let e = 1e-9 * tw;
                let (sp, _, _, gp) = model.strength_with_gradient(j, th, om, e);
                let (sm, _, _, gm) = model.strength_with_gradient(j, th, om, -e);
                assert!(
                    (sp - sm).abs() <= 1e-8 * s0,
                    "{j}: jump {} at tau = 0",
                    sp - sm
                );
                assert!(
                    (gp - gm).abs() <= 1e-8 * (g0.abs() + 1e-9),
                    "{j}: slope jump at tau = 0"
                );
                // Monotone from the extensor to the flexor value.
                let mut prev = model.strength(j, th, om, -12.0 * tw);
                for i in -119..=120 {
                    let s = model.strength(j, th, om, i as f64 * 0.1 * tw);
                    assert!(if sf >= se {
                        s >= prev - 1e-12 * s
                    } else {
                        s <= prev + 1e-12 * s
                    });
                    prev = s;
                }
                // Beyond 25 widths it is one direction's strength.
                assert!((model.strength(j, th, om, 25.0 * tw) - sf).abs() <= 1e-9 * sf);
                assert!((model.strength(j, th, om, -25.0 * tw) - se).abs() <= 1e-9 * se);
            }
        }
    }
}

#[test]
fn concentric_speed_lowers_strength_and_eccentric_speed_raises_or_keeps_it() {
    // Every Anderson row (2 sexes x 3 ages) and the gymnast's rows.
    for subject in all_groups() {
        let model = StrengthModel::new(&subject).unwrap();
        for j in JointId::ALL {
            for g in MuscleGroup::BOTH {
                let th = model.peak_angle_rad(j, g);
                let p = model.peak_nm(j, g);
                // Speeds: fine through the bridge, then coarser.
                let mut speeds: Vec<f64> = (0..=200).map(|i| i as f64 * 0.0005).collect();
                speeds.extend((1..=600).map(|i| 0.1 + i as f64 * 0.05));
                let at = |w: f64| model.group_strength(j, g, th, g.shortening_sign() * w);
                let (mut prev_c, mut prev_e) = (at(0.0), at(0.0));
                for &w in &speeds[1..] {
                    let (c, e) = (at(w), at(-w));
                    assert!(
                        c <= prev_c * (1.0 + 1e-12),
                        "{j} {g:?}: concentric rises at {w} rad/s"
                    );
                    assert!(
                        e >= prev_e * (1.0 - 1e-12),
                        "{j} {g:?}: eccentric falls at {w} rad/s"
                    );
                    assert!(model.velocity_factor(j, g, -w) >= 1.0 - 1e-12);
                    (prev_c, prev_e) = (c, e);
                }
                assert!(
                    at(1.0) < 0.97 * p,
                    "{j} {g:?}: 1 rad/s concentric barely weaker"
                );
                assert!(
                    at(-30.0) <= 1.5 * p,
                    "{j} {g:?}: eccentric plateau too high"
                );
                if matches!(j, JointId::Shoulder | JointId::Elbow) {
                    assert!(
                        at(-5.0) > 1.05 * p,
                        "{j} {g:?}: Hill eccentric side does not rise"
                    );
                }
            }
        }
    }
}

#[test]
fn anderson_eccentric_branch_follows_the_paper_until_its_maximum() {
    // Young male hip extension: c4 1.578, c5 3.19, c6 0.242 (Table 3).
    let model = StrengthModel::new(&young_man()).unwrap();
    let (c4, c5, c6) = (1.578, 3.19, 0.242);
    let paper = |u: f64| {
        (2.0 * c4 * c5 + u * (c5 - 3.0 * c4)) / (2.0 * c4 * c5 + u * (2.0 * c5 - 4.0 * c4))
            * (1.0 + c6 * u)
    };
    let conc = |w: f64| {
        (2.0 * c4 * c5 + w * (c5 - 3.0 * c4)) / (2.0 * c4 * c5 + w * (2.0 * c5 - 4.0 * c4))
    };
    let g = MuscleGroup::Extensors;
    for w in [0.1, 0.5, 1.0, 3.0, 6.0] {
        assert!((model.velocity_factor(JointId::Hip, g, w) - conc(w)).abs() < 1e-14);
    }
    for u in [0.1, 0.5, 1.0] {
        assert!((model.velocity_factor(JointId::Hip, g, -u) - paper(u)).abs() < 1e-14);
    }
    // Held at the maximum (about 1.1 rad/s, 1.045) beyond it.
    let top = model.velocity_factor(JointId::Hip, g, -1.5);
    assert!((top - 1.045).abs() < 2e-3 && model.velocity_factor(JointId::Hip, g, -50.0) == top);
    assert!(
        paper(1.5) < top && paper(10.0) < 0.0,
        "the raw branch would fall"
    );
    // Knee extension starts below 1 in the paper and is held at 1.
    let knee = model.velocity_factor(JointId::Knee, g, -1.0);
    assert_eq!(knee, 1.0);
}

#[test]
fn static_only_ignores_angular_velocity() {
    let model = StrengthModel::new(&young_man())
        .unwrap()
        .with_static_only(true);
    for j in JointId::ALL {
        let tw = model.blend_width_nm(j);
        for th in [-0.5, 0.0, 0.8, 1.7, 2.5] {
            for tau in [-20.0 * tw, -0.3 * tw, 0.0, 0.7 * tw, 20.0 * tw] {
                let s0 = model.strength_with_gradient(j, th, 0.0, tau);
                for om in [-30.0, -2.0, -0.01, 0.03, 1.0, 9.0, 1e6] {
                    let s = model.strength_with_gradient(j, th, om, tau);
                    assert_eq!((s.0, s.1, s.3), (s0.0, s0.1, s0.3));
                    assert_eq!(s.2, 0.0);
                }
            }
        }
    }
}

#[test]
fn strength_is_positive_over_the_range_of_motion_and_beyond() {
    let rom = default_range_of_motion().unwrap();
    for subject in all_groups() {
        for static_only in [false, true] {
            let model = StrengthModel::new(&subject)
                .unwrap()
                .with_static_only(static_only);
            for j in JointId::ALL {
                let r = rom[j.index()];
                let mut floor = FLOOR_FRACTION
                    * model
                        .peak_nm(j, MuscleGroup::Flexors)
                        .min(model.peak_nm(j, MuscleGroup::Extensors));
                if j == JointId::Hip {
                    // In series with the lumbar spine: the smooth minimum of two floors.
                    let lumbar = model
                        .lumbar_peak_nm(MuscleGroup::Flexors)
                        .min(model.lumbar_peak_nm(MuscleGroup::Extensors));
                    floor =
                        0.9 * FLOOR_FRACTION * floor.min(FLOOR_FRACTION * lumbar) / FLOOR_FRACTION;
                }
                let top = 1.5
                    * model
                        .peak_nm(j, MuscleGroup::Flexors)
                        .max(model.peak_nm(j, MuscleGroup::Extensors));
                let tw = model.blend_width_nm(j);
                let n = ((r.max_rad - r.min_rad + 4.0 * std::f64::consts::PI) / 0.01) as usize;
                for i in 0..=n {
                    let th = r.min_rad - 2.0 * std::f64::consts::PI + i as f64 * 0.01;
                    for om in [
                        -1e4, -40.0, -5.0, -1.0, -0.02, 0.0, 0.02, 1.0, 5.0, 40.0, 1e4,
                    ] {
                        for tau in [-1e4, -tw, 0.0, tw, 1e4] {
                            let (s, a, b, c) = model.strength_with_gradient(j, th, om, tau);
                            assert!(
                                s.is_finite() && a.is_finite() && b.is_finite() && c.is_finite()
                            );
                            assert!(
                                s >= floor * (1.0 - 1e-12) && s <= top,
                                "{j}: S = {s} at {th} rad, {om} rad/s, {tau} N m"
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn velocity_factor_is_bounded() {
    for subject in all_groups() {
        let model = StrengthModel::new(&subject).unwrap();
        for j in JointId::ALL {
            for g in MuscleGroup::BOTH {
                for k in -12..=12 {
                    for sign in [-1.0, 1.0] {
                        let w = sign * 10f64.powi(k);
                        let v = model.velocity_factor(j, g, w);
                        assert!(
                            v.is_finite() && v.abs() < 40.0 && v <= 1.47,
                            "{j} {g:?}: V({w}) = {v}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn angle_conventions_put_the_peaks_where_the_physiology_does() {
    let model = StrengthModel::new(&young_man()).unwrap();
    let deg = |j, g| model.peak_angle_rad(j, g).to_degrees();
    use MuscleGroup::{Extensors as E, Flexors as F};
    assert!(
        (55.0..75.0).contains(&deg(JointId::Knee, E)),
        "knee extensors peak in mid flexion"
    );
    assert!((15.0..45.0).contains(&deg(JointId::Knee, F)));
    assert!(
        deg(JointId::Hip, E) > 30.0 && deg(JointId::Hip, F) < 0.0,
        "hip extensors peak flexed, flexors extended"
    );
    assert!(
        deg(JointId::Ankle, E) > 0.0 && deg(JointId::Ankle, F) < 0.0,
        "plantarflexors peak dorsiflexed"
    );
    assert!(deg(JointId::Shoulder, E) > deg(JointId::Shoulder, F));
    assert!((70.0..110.0).contains(&deg(JointId::Elbow, E)));
    // The elbow flexors' Gaussian is nearly flat over 0..150 deg.
    for d in [0.0f64, 45.0, 90.0, 150.0] {
        let s = model.group_strength(JointId::Elbow, F, d.to_radians(), 0.0)
            / model.peak_nm(JointId::Elbow, F);
        assert!(s > 0.8, "elbow flexors at {d} deg: {s}");
    }
}

#[test]
fn magnitudes_are_plausible() {
    let model = StrengthModel::new(&young_man()).unwrap();
    let one_side = |j, g, d: f64, w: f64| {
        model.group_strength(j, g, d.to_radians(), g.shortening_sign() * w) / SIDES
    };
    use MuscleGroup::{Extensors as E, Flexors as F};
    // Knee extension at 60 deg of flexion, isometric, one leg: ~190-215 N m (reference 210).
    let knee = one_side(JointId::Knee, E, 60.0, 0.0);
    assert!((190.0..215.0).contains(&knee), "knee extension {knee}");
    // Isokinetic knee extension at ~170 deg/s is 55-70 % of isometric.
    let ratio = one_side(JointId::Knee, E, 60.0, 3.0) / knee;
    assert!((0.5..0.75).contains(&ratio), "knee 3 rad/s ratio {ratio}");
    let hip = one_side(JointId::Hip, E, 60.0, 0.0);
    assert!((180.0..215.0).contains(&hip), "hip extension {hip}");
    let elbow = one_side(JointId::Elbow, F, 90.0, 0.0);
    assert!((40.0..100.0).contains(&elbow), "elbow flexion {elbow}");
    let shoulder = one_side(JointId::Shoulder, F, 45.0, 0.0);
    assert!(
        (30.0..90.0).contains(&shoulder),
        "shoulder flexion {shoulder}"
    );
    let plantar = one_side(JointId::Ankle, E, 10.0, 0.0);
    assert!((90.0..130.0).contains(&plantar), "plantarflexion {plantar}");
    eprintln!(
        "one side, isometric: knee ext 60deg {knee:.1}, hip ext 60deg {hip:.1}, elbow flex 90deg {elbow:.1}, \
         shoulder flex 45deg {shoulder:.1}, plantarflexion 10deg {plantar:.1} N m; knee 3 rad/s ratio {ratio:.3}"
    );
}

#[test]
fn the_lumped_hip_is_the_weaker_of_hip_and_lumbar_spine_and_strong_in_a_stoop() {
    let subject = Subject::new(1.75, 75.0, Sex::Male, AgeGroup::Young).unwrap();
    let m = StrengthModel::new(&subject).unwrap();
    let peaks = peak_strength(&subject).unwrap();
    let hip_peak = peaks[JointId::Hip.index()].extension_nm;
    for deg in [0.0, 30.0, 60.0, 90.0, 110.0, 125.0] {
        let th = f64::to_radians(deg);
        let s = m.group_strength(JointId::Hip, MuscleGroup::Extensors, th, 0.0);
        assert!(
            s <= hip_peak && s <= m.lumbar_peak_nm(MuscleGroup::Extensors),
            "{deg} deg: {s}"
        );
    }
    // A stoop bends the lumped hip ~110 degrees, of which the hip proper takes ~66: near its
    // strongest angle, so the lumped joint keeps most of the hip's peak.
    let stoop = m.group_strength(
        JointId::Hip,
        MuscleGroup::Extensors,
        f64::to_radians(110.0),
        0.0,
    );
    assert!(stoop > 0.8 * hip_peak, "{stoop} N m of {hip_peak}");
}
