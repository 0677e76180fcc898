//! Forward kinematics: standing landmarks against the anthropometric table, joint centres
//! against MuJoCo's body positions, the container pose and the whole-body centre of mass.

use liftsim::body::{AnthropometrySource, BodyModel, JointId, Sex, Subject, JOINT_COUNT};
use liftsim::dynamics::{Chain, ChainState, HeldLoad};
use liftsim::export::{to_mjcf, FootMount, MjcfOptions, Scene};
use liftsim::sim::Engine;
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};

#[test]
fn standing_joint_heights_match_winter_landmarks() {
    // Winter (2009) Fig. 4.1 (Drillis & Contini): ankle 0.039 H, knee 0.285 H, hip 0.530 H,
    // shoulder 0.818 H.
    let s = Subject::new(1.80, 80.0, Sex::Male, Default::default()).unwrap();
    let m = BodyModel::new(&s).unwrap();
    let st = ChainState::at_rest(&m, &[0.0; JOINT_COUNT]);
    let h = s.stature_m;
    for (j, frac) in [
        (JointId::Ankle, 0.039),
        (JointId::Knee, 0.285),
        (JointId::Hip, 0.530),
        (JointId::Shoulder, 0.818),
    ] {
        let z = st.joint_m[j.index()].y;
        assert!((z - frac * h).abs() < 1e-9, "{j}: {z} m vs {}", frac * h);
        assert!(st.joint_m[j.index()].x.abs() < 1e-12);
    }
    // Elbow one upper-arm length (0.186 H) below the shoulder.
    assert!((st.joint_m[JointId::Elbow.index()].y - (0.818 - 0.186) * h).abs() < 1e-9);
}

#[test]
fn standing_centre_of_mass_is_at_about_55_percent_of_stature() {
    for src in [
        AnthropometrySource::Winter2009,
        AnthropometrySource::Deleva1996,
    ] {
        for sex in [Sex::Male, Sex::Female] {
            let m = BodyModel::new(&Subject::median(sex).with_anthropometry(src)).unwrap();
            let com = ChainState::at_rest(&m, &[0.0; JOINT_COUNT]).centre_of_mass(&m, None);
            let frac = com.y / m.subject.stature_m;
            // Adults stand with their centre of mass at 0.54-0.58 of stature.
            assert!(
                (0.53..0.59).contains(&frac),
                "{src:?} {sex:?}: COM at {frac:.3} H"
            );
            // Over the foot, slightly in front of the ankle.
            assert!(
                com.x > m.foot.heel_x_m && com.x < m.foot.toe_x_m,
                "{src:?} {sex:?}: COM x {}",
                com.x
            );
        }
    }
}

#[test]
fn joint_centres_agree_with_mujoco_body_positions() {
    let m = BodyModel::new(&Subject::median(Sex::Female)).unwrap();
    let xml = to_mjcf(
        &Scene::body_only(m.clone()),
        &MjcfOptions {
            foot: FootMount::Fixed,
            contacts: false,
            ..Default::default()
        },
    );
    let mut engine = Engine::from_mjcf(&xml).unwrap();
    let mut rng = SmallRng::seed_from_u64(7);
    for _ in 0..200 {
        let q: [f64; 5] = std::array::from_fn(|j| {
            rng.random_range(m.joints[j].range.min_rad..m.joints[j].range.max_rad)
        });
        let st = ChainState::at_rest(&m, &q);
        for j in JointId::ALL {
            let p = engine.body_position(m.child_segment(j).name, &q).unwrap();
            let ours = st.joint_m[j.index()];
            assert!(p[1].abs() < 1e-12);
            assert!(
                (p[0] - ours.x).abs() < 1e-12 && (p[2] - ours.y).abs() < 1e-12,
                "{j}: mujoco {p:?} ours {ours:?}"
            );
        }
    }
}

#[test]
fn the_container_is_level_with_the_forearm_horizontal_and_its_mass_moves_the_com_forward() {
    let m = BodyModel::new(&Subject::median(Sex::Male)).unwrap();
    let c = liftsim::task::Container {
        length_m: 0.61,
        width_m: 0.3,
        height_m: 0.3,
        mass_kg: 15.0,
        grip: liftsim::task::GripPlace::Centre,
        grip_height_m: None,
        grip_offset_m: None,
    };
    let load = HeldLoad::from_container(&m, &c);
    // Elbow flexed 90 degrees with the upper arm hanging: forearm horizontal, pointing forward.
    let mut q = [0.0; JOINT_COUNT];
    q[JointId::Elbow.index()] = std::f64::consts::FRAC_PI_2;
    let st = ChainState::at_rest(&m, &q);
    let (centre, pitch) = st.container_pose(&load);
    assert!(pitch.abs() < 1e-12);
    let grip = st.grip(&m);
    assert!((centre - grip).norm() < 1e-12);
    assert!(grip.x > 0.2 && (grip.y - st.joint_m[JointId::Elbow.index()].y).abs() < 1e-12);
    let without = st.centre_of_mass(&m, None);
    let with = st.centre_of_mass(&m, Some(&load));
    let expected_x =
        (without.x * m.total_mass_kg() + grip.x * c.mass_kg) / (m.total_mass_kg() + c.mass_kg);
    assert!((with.x - expected_x).abs() < 1e-12 && with.x > without.x);
}

#[test]
fn container_jerk_is_the_time_derivative_of_its_acceleration() {
    // A smooth motion of every joint: q_j(t) = a_j sin(w_j t + p_j), with its exact
    // derivatives. The jerk of the box (level and welded) must match a central difference of
    // its acceleration in time.
    let m = BodyModel::new(&Subject::median(Sex::Male)).unwrap();
    let c = liftsim::task::Container {
        length_m: 0.43,
        width_m: 0.28,
        height_m: 0.22,
        mass_kg: 10.5,
        grip: liftsim::task::GripPlace::TopEdges,
        grip_height_m: None,
        grip_offset_m: None,
    };
    let level = HeldLoad::level(&m, &c);
    let welded = HeldLoad::from_container(&m, &c).level_at_forearm_angle(0.4);
    let mut rng = SmallRng::seed_from_u64(7);
    let (a, w, p): ([f64; JOINT_COUNT], [f64; JOINT_COUNT], [f64; JOINT_COUNT]) = (
        std::array::from_fn(|_| rng.random_range(0.3..1.0)),
        std::array::from_fn(|_| rng.random_range(1.0..4.0)),
        std::array::from_fn(|_| rng.random_range(0.0..6.0)),
    );
    let state = |t: f64, order: i32| -> [f64; JOINT_COUNT] {
        std::array::from_fn(|j| {
            let phase = w[j] * t + p[j] + f64::from(order) * std::f64::consts::FRAC_PI_2;
            a[j] * w[j].powi(order) * phase.sin()
        })
    };
    let chain = |t: f64| Chain::<f64>::new(&m, &state(t, 0), &state(t, 1), &state(t, 2));
    let h = 1e-4;
    for load in [level, welded] {
        for k in 0..20 {
            let t = 0.1 * f64::from(k);
            let jerk = chain(t).container_jerk(&m, &load, &state(t, 3));
            let (ap, am) = (
                chain(t + h).container_acceleration(&load),
                chain(t - h).container_acceleration(&load),
            );
            let (fx, fz) = ((ap.x - am.x) / (2.0 * h), (ap.z - am.z) / (2.0 * h));
            let scale = 1.0 + jerk.x.abs().max(jerk.z.abs());
            assert!(
                (jerk.x - fx).abs() < 1e-5 * scale && (jerk.z - fz).abs() < 1e-5 * scale,
                "t = {t}: jerk ({}, {}) vs difference ({fx}, {fz}) m/s^3",
                jerk.x,
                jerk.z
            );
        }
    }
}
