//! A readable summary of a body model: segments, joints, and how MuJoCo sees the exports.

use std::fmt::Write;

use crate::body::{BodyModel, JointId, JOINT_COUNT};
use crate::dynamics::{inverse_dynamics, ChainState, HeldLoad};
use crate::sim::Engine;

/// The segment and joint tables of `model` (SI units; angles in degrees, labelled).
pub fn model_tables(model: &BodyModel) -> String {
    let s = &model.subject;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Subject: {} {} years, stature {:.3} m, mass {:.1} kg, anthropometry {}",
        s.sex.name(),
        s.age_group.name(),
        s.stature_m,
        s.mass_kg,
        s.anthropometry.name()
    );
    let _ = writeln!(
        out,
        "\nSegments (both sides lumped; COM in the segment frame, origin at the proximal joint)"
    );
    let _ = writeln!(
        out,
        "  {:<16} {:>9} {:>9} {:>17} {:>12}",
        "segment", "length m", "mass kg", "COM (x, z) m", "Iyy kg m^2"
    );
    for seg in &model.segments {
        let _ = writeln!(
            out,
            "  {:<16} {:>9.4} {:>9.3} {:>8.4} {:>8.4} {:>12.5}",
            seg.name,
            seg.length_m,
            seg.mass_kg,
            seg.com_m.x,
            seg.com_m.y,
            seg.inertia_yy()
        );
    }
    let _ = writeln!(
        out,
        "  {:<16} {:>9} {:>9.3}",
        "total",
        "",
        model.total_mass_kg()
    );
    let _ = writeln!(
        out,
        "\nJoints (positive = flexion; ankle positive = dorsiflexion; peak strength of both sides)"
    );
    let _ = writeln!(
        out,
        "  {:<9} {:>5} {:>20} {:>16} {:>15} {:>12}",
        "joint", "axis", "range deg", "flexion N m", "extension N m", "vmax rad/s"
    );
    for j in JointId::ALL {
        let jt = model.joint(j);
        let _ = writeln!(
            out,
            "  {:<9} {:>5} {:>9.1} .. {:>6.1} {:>16.1} {:>15.1} {:>12.2}",
            j.name(),
            if j.axis_sign() > 0.0 { "+y" } else { "-y" },
            jt.range.min_rad.to_degrees(),
            jt.range.max_rad.to_degrees(),
            jt.strength.flexion_nm,
            jt.strength.extension_nm,
            jt.strength.max_velocity_rad_s
        );
    }
    let f = &model.foot;
    let _ = writeln!(
        out,
        "\nFoot support: heel x = {:.3} m, toe x = {:.3} m, ankle height {:.3} m (origin on the floor under the ankle)",
        f.heel_x_m, f.toe_x_m, f.ankle_height_m
    );
    out
}

/// The upright posture's whole-body centre of mass, ground force and centre of pressure,
/// with the load if any.
pub fn standing_statics(model: &BodyModel, load: Option<&HeldLoad>) -> String {
    let q = [0.0; JOINT_COUNT];
    let st = ChainState::at_rest(model, &q);
    let com = st.centre_of_mass(model, load);
    let id = inverse_dynamics(model, load, &q, &q, &q);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "  centre of mass x = {:.4} m, z = {:.4} m; vertical ground force {:.1} N; centre of pressure x = {:.4} m",
        com.x, com.y, id.ground_force_n.y, id.cop_x_m
    );
    out
}

/// How MuJoCo loaded an export: bodies, degrees of freedom, actuators and the total mass
/// against `expected_mass_kg`.
pub fn engine_line(label: &str, engine: &Engine, expected_mass_kg: f64) -> String {
    format!(
        "  {label:<5} {} bodies, {} dofs, {} actuators, total mass {:.4} kg (expected {:.4} kg, difference {:.1e})",
        engine.body_names().len() - 1,
        engine.nv(),
        engine.actuator_count(),
        engine.total_mass_kg(),
        expected_mass_kg,
        (engine.total_mass_kg() - expected_mass_kg).abs()
    )
}

/// The low back of a plan in one line: the peak L5/S1 compression and when, against NIOSH's
/// 3,400 N and 6,400 N, the second model's peak beside it.
pub fn back_line(plan: &crate::plan::planner::Plan) -> String {
    if plan.frames.is_empty() {
        // A lift refused before its solve (a posture or the workstation) has no motion.
        return "L5/S1 compression: not computed: the lift has no motion (it was refused before \
                it was planned; see why above)"
            .into();
    }
    crate::back::BackSummary::of(plan.frames.iter().map(|f| (f.t_s, f.back))).line()
}
