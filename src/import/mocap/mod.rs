//! `liftsim import TRIAL.trc --markers MAP`: a measured lift, as marker trajectories, turned into
//! a plan (and the task it implies) without hand work (docs/motion-capture.md):
//!
//! 1. The `.trc` file ([`trc`]) and the marker map ([`marker_map`]); each role's marker, its
//!    gaps bridged ([`gaps`]) and every coordinate low-passed over the whole recording
//!    ([`markers`]).
//! 2. The sagittal plane ([`plane`]); the segment lengths ([`segments`]); the joint angles at
//!    every frame by planar inverse kinematics ([`ik`]).
//! 3. The lift's window ([`window`]), the box's size and path ([`box_pose`]), the grip
//!    ([`grip`]), the stations ([`stations`]), the subject ([`person`]): the task.
//! 4. The angles over the window read at the task's frames (derivatives from the samples
//!    around each frame, those beyond the window included) and evaluated as any imported
//!    motion ([`crate::import::assemble`]).

pub mod box_pose;
pub mod gaps;
pub mod grip;
pub mod ik;
pub mod marker_map;
pub mod markers;
pub mod person;
pub mod plane;
pub mod record;
pub mod segments;
pub mod stations;
pub mod trc;
pub mod trunk_fit;
pub mod window;

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::body::{Planar, JOINT_COUNT};
use crate::dynamics::BoxPitch;
use crate::error::{Error, Result};
use crate::import::assemble::{imported_plan, StrengthChoice};
use crate::import::differentiate::{states_at, STENCIL};
use crate::import::resample::{even_times, Resampled};
use crate::import::{differentiator_words, ImportRecord, Imported};
use crate::task::{Container, GripPlace, Task};

pub use person::PersonFlags;
pub use record::MocapRecord;

/// The default low-pass cutoff of marker trajectories [Hz]: 6 Hz, as commonly used for lifting
/// kinematics (Winter 2009, section 3.4.4, residual analysis of walking gives about 6 Hz).
pub const DEFAULT_FILTER_HZ: f64 = 6.0;

/// The most frames a plan takes (the task file's limit).
const MAX_FRAMES: usize = 10_000;

/// How to import a trial.
#[derive(Debug, Clone, PartialEq)]
pub struct MocapOptions {
    /// The marker map file.
    pub markers: PathBuf,
    /// Low-pass cutoff of the marker trajectories [Hz].
    pub filter_hz: f64,
    /// A task whose subject (sex, age group, anthropometry, stature, mass where not measured),
    /// container mass, limits and NIOSH parameters are used; its geometry is replaced by the
    /// measured one.
    pub task: Option<Task>,
    /// What the flags say of the person.
    pub person: PersonFlags,
    /// The force-plate file (`--forces`), carried into the record.
    pub forces: Option<PathBuf>,
    /// The plate's timing offset (`--plate-offset-s`) [s], carried into the record.
    pub plate_offset_s: Option<f64>,
    /// With `forces`: fit the trunk's centre of mass to the plate's moment ([`trunk_fit`]).
    pub fit_trunk_com: bool,
    /// The strength model the motion is judged with.
    pub strength: StrengthChoice,
}

/// A trial imported: the plan, its record and the task inferred.
#[derive(Debug, Clone, PartialEq)]
pub struct MocapImported {
    /// The plan and the import record (with `mocap`).
    pub imported: Imported,
    /// The task the trial implies, as the user may edit and plan it (no postures).
    pub task: Task,
}

fn bad(path: &Path, message: String) -> Error {
    Error::BadFile {
        path: path.to_path_buf(),
        message,
    }
}

/// Imports the trial at `path`.
pub fn import_trc(path: &Path, options: &MocapOptions) -> Result<MocapImported> {
    let started = Instant::now();
    let trc = trc::read_trc(path)?;
    let map = marker_map::MarkerMap::from_file(&options.markers)?;
    let map_name = options.markers.display().to_string();
    let tracks = markers::resolve(&trc, &map, &map_name, Some(options.filter_hz))?;
    let mut notes = tracks.notes.clone();
    let plane = plane::find_plane(&tracks, &map, path)?;
    let frame = &plane.frame;
    let n = tracks.time_s.len();

    // Projected body markers and the lengths.
    let chain_markers: Vec<[Planar; 6]> = (0..n)
        .map(|i| std::array::from_fn(|k| frame.planar(&tracks.body.chain[k][i])))
        .collect();
    let distance_3d: Vec<[f64; 5]> = (0..n)
        .map(|i| {
            std::array::from_fn(|k| (tracks.body.chain[k + 1][i] - tracks.body.chain[k][i]).norm())
        })
        .collect();
    let heel: Vec<Planar> = tracks.body.heel.iter().map(|p| frame.planar(p)).collect();
    let toe: Vec<Planar> = tracks.body.toe.iter().map(|p| frame.planar(p)).collect();
    let lengths = segments::measure(
        &chain_markers,
        &distance_3d,
        &heel,
        &toe,
        tracks.body.toe_is_tip,
        map.lab.marker_radius_m,
    );
    if !tracks.body.toe_is_tip {
        notes.push("foot: the forefoot marker is not at the toe tip (the map's body.toe_tip), so the foot's length comes from stature".into());
    }

    // Inverse kinematics over the whole recording.
    let s = &lengths.segments;
    let chain = ik::PlanarChain {
        ankle_height_m: s.ankle_height_m.unwrap_or(0.0),
        lengths_m: [
            s.shank_m.unwrap_or(0.0),
            s.thigh_m.unwrap_or(0.0),
            s.trunk_m.unwrap_or(0.0),
            s.upper_arm_m.unwrap_or(0.0),
            s.forearm_m.unwrap_or(0.0),
        ],
    };
    let fit = ik::solve(&chain, &chain_markers);

    // The box: window, size, path; the task's container where the markers do not give it.
    let box_tracks = tracks.r#box.as_ref().ok_or_else(|| {
        bad(
            path,
            format!(
                "no box markers (the marker map {map_name} has no [box], or the file lacks its lower markers): the lift's window and the box come from them"
            ),
        )
    })?;
    let box_facts = map
        .r#box
        .as_ref()
        .ok_or_else(|| bad(path, "no [box] in the marker map".into()))?;
    let unfiltered = tracks.box_unfiltered.as_ref().unwrap_or(box_tracks);
    let win = window::find_window(
        unfiltered,
        box_tracks,
        options.filter_hz,
        frame,
        &tracks.time_s,
        path,
    )?;
    let size = box_pose::box_size(box_tracks, box_facts);
    let task_box = options.task.as_ref().map(|t| t.container);
    let height_m = match (size.height_m, task_box) {
        (Some(h), _) => h,
        (None, Some(c)) => {
            notes.push(format!("box: height {:.3} m from the task (no upper box marker)", c.height_m));
            c.height_m
        }
        (None, None) => match box_facts.height_m {
            Some(h) => {
                notes.push(format!("box: height {h:.3} m from the marker map (no upper box marker)"));
                h
            }
            None => {
                return Err(bad(
                    path,
                    "the box's height is not marked (no far upper marker): give --task with the container, or box.height_m in the marker map".into(),
                ))
            }
        },
    };
    let length_m = match (size.length_m, task_box) {
        (Some(l), _) => l,
        (None, Some(c)) => c.length_m,
        (None, None) => box_facts.length_m.unwrap_or(size.width_m),
    };
    let mass_kg = match task_box {
        Some(c) => c.mass_kg,
        None => box_facts.mass_kg,
    };
    let path_box = box_pose::box_path(box_tracks, frame, height_m, box_facts.marker_inset_m);
    let (lo, sd) = (win.lift_off_frame, win.set_down_frame);

    // The grip, from the model's wrists over the lift.
    let wrist: Vec<Planar> = (lo..=sd).map(|i| fit.joints[i][5]).collect();
    let forearm: Vec<Planar> = (lo..=sd)
        .map(|i| (fit.joints[i][5] - fit.joints[i][4]).normalize())
        .collect();
    let centre: Vec<Planar> = (lo..=sd).map(|i| path_box.centre_m[i]).collect();
    let pitch: Vec<f64> = (lo..=sd).map(|i| path_box.pitch_rad[i]).collect();
    // The grip's distance beyond the wrist is the hand's: the table's wrist-to-grip share of
    // the forearm, on the measured forearm (Winter 2009: 0.054 of stature beyond a 0.146 one).
    // Fitting it beside the box's offset trades one for the other along the forearm (the
    // forearm turns little over a lift) and puts the hands at the box's top edge, where people
    // hold the middle of its sides.
    let hand_m = {
        let source = options
            .task
            .as_ref()
            .map(|t| t.subject.anthropometry)
            .unwrap_or_default();
        let sex = options
            .person
            .sex
            .or(options.task.as_ref().map(|t| t.subject.sex))
            .unwrap_or(crate::body::Sex::Male);
        let t = crate::body::anthropometry::AnthropometryTable::load(source, sex)?;
        lengths
            .segments
            .forearm_m
            .map(|f| t.grip_from_wrist / t.segments[crate::body::seg::FOREARM].length * f)
    };
    let grip = grip::fit_grip(
        &wrist,
        &forearm,
        &centre,
        &pitch,
        size.width_m,
        height_m,
        hand_m,
    );
    if grip.clamped {
        notes.push(format!(
            "grip: the best fit put the hands outside the box or the grip beyond the hand; clamped to grip_from_wrist {:.3} m, grip_height {:.3} m, grip_offset {:.3} m",
            grip.grip_from_wrist_m, grip.grip_height_m, grip.grip_offset_m
        ));
    }

    // The stance width: the knee joint centres' lateral distance, mirrored about the body's
    // mid-plane (a pelvis pair's midpoint) or else the box's (the box held centred) at lift-off.
    let knee_breadth = map.lab.knee_breadth_m;
    let pelvis_mid = body_mid_plane(&trc, &map.body.mid_plane_pairs, frame, lo);
    let box_mid = box_tracks
        .far_lower_other_side
        .as_ref()
        .map(|other| 0.5 * (frame.point(&box_tracks.far_lower[lo]).y + frame.point(&other[lo]).y));
    let stance_width_m = match (pelvis_mid.as_ref().map(|m| m.1).or(box_mid), knee_breadth) {
        (Some(mid), Some(knee_breadth)) => {
            if let Some((names, _)) = &pelvis_mid {
                notes.push(format!(
                    "stance width: about the body's mid-plane, midway between {} and {}",
                    names[0], names[1]
                ));
            }
            let knee = frame.point(&tracks.body.chain[1][lo]).y;
            let half = (knee - mid).abs() - map.lab.marker_radius_m - 0.5 * knee_breadth;
            Some(2.0 * half.max(0.0))
        }
        _ => {
            notes.push("stance width: not measured (no mid-plane: neither a body.mid_plane_pairs pair nor the box's other-side marker is in the file; or the map's lab.knee_breadth_m is missing): both legs stay on the midline".into());
            None
        }
    };

    let near_lower: Vec<Planar> = path_box.near_lower_m.clone();
    let table = tracks
        .table
        .as_ref()
        .and_then(|t| map.table.as_ref().map(|f| (t, f.marker_inset_m)));
    let (origin, destination, stations_record) = stations::stations(
        &path_box.centre_m,
        &win,
        size.width_m,
        box_facts.marker_inset_m,
        table,
        frame,
        &near_lower,
    );
    for (name, st, measured) in [
        ("origin", &origin, stations_record.origin_underside_m),
        (
            "destination",
            &destination,
            stations_record.destination_underside_m,
        ),
    ] {
        if st.held {
            notes.push(format!(
                "{name}: no table is marked there, so the box is held at rest in the hands, its underside {:.3} m above the floor",
                st.surface_height_m
            ));
        } else if st.surface_height_m == 0.0 && measured != 0.0 {
            notes.push(format!(
                "{name}: the box's underside rests {:.1} mm from the feet's floor, taken as the floor",
                measured * 1000.0
            ));
        } else if st.surface_height_m < 0.0 {
            notes.push(format!(
                "{name}: the box rests {:.3} m below the floor the feet stand on",
                -st.surface_height_m
            ));
        }
    }

    let (subject, person_record) = person::subject(
        &lengths,
        grip.grip_from_wrist_m,
        stance_width_m,
        &options.person,
        options.task.as_ref().map(|t| &t.subject),
        &mut notes,
    )?;
    let duration_s = win.set_down_s - win.lift_off_s;
    let window_samples = sd - lo + 1;
    if window_samples < STENCIL {
        return Err(bad(
            path,
            format!("the lift spans {window_samples} samples; at least {STENCIL} are needed"),
        ));
    }
    let frames = window_samples.clamp(5, MAX_FRAMES);
    let container = Container {
        length_m,
        width_m: size.width_m,
        height_m,
        mass_kg,
        grip: GripPlace::default(),
        grip_height_m: Some(grip.grip_height_m),
        grip_offset_m: Some(grip.grip_offset_m),
    };
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    let task = Task {
        name: format!("{stem} (measured, liftsim import)"),
        duration_s,
        frames,
        subject,
        container,
        origin,
        destination,
        posture: None,
        limits: options
            .task
            .as_ref()
            .map(|t| t.limits.clone())
            .unwrap_or_default(),
        niosh: options.task.as_ref().map(|t| t.niosh).unwrap_or_default(),
        step: None,
    };
    task.validate().map_err(|e| {
        bad(
            path,
            format!("the task inferred from the markers is not valid: {e}"),
        )
    })?;

    // The angles over the window at the task's frames; derivatives from the samples around
    // each frame, beyond the window included.
    let at = even_times(win.lift_off_s, win.set_down_s, frames);
    let states = states_at(&tracks.time_s, &fit.q, &at);
    // The box's pitch in the hands, from its filtered markers, differentiated as the angles.
    let pitch_samples: Vec<[f64; JOINT_COUNT]> = path_box
        .pitch_rad
        .iter()
        .map(|&p| [p, 0.0, 0.0, 0.0, 0.0])
        .collect();
    let held_pitch = states_at(&tracks.time_s, &pitch_samples, &at)
        .iter()
        .map(|[p, pd, pdd, pddd]| BoxPitch {
            angle_rad: p[0],
            rate_rad_s: pd[0],
            acceleration_rad_s2: pdd[0],
            jerk_rad_s3: pddd[0],
        })
        .collect();
    let motion = Resampled {
        duration_s,
        states,
        tau: None,
        evened_for_filter: false,
        held_pitch: Some(held_pitch),
    };
    let mut task = task;
    let mut person_record = person_record;
    let model = crate::plan::limits::task_model(&task)?;
    let mut plan = imported_plan(&task, &model, &motion, options.strength)?;
    // The plate: its offset against the model's vertical force, and the body mass from it
    // where nobody gave one (the plate weighs the person and the box the hands carry).
    let plan_times_in_file: Vec<f64> = at.to_vec();
    let ground_reaction = match &options.forces {
        None => None,
        Some(forces) => {
            let loads = crate::import::forces::read_external_loads(forces)?;
            let offset = match options.plate_offset_s {
                Some(s) => crate::import::forces::PlateOffset::Given(s),
                None => crate::import::forces::PlateOffset::Estimate,
            };
            let record_for = |plan: &crate::plan::planner::Plan, model: &crate::body::BodyModel| {
                let fz: Vec<f64> =
                    crate::check::ground_reaction::planned_ground_reaction(plan, model)
                        .iter()
                        .map(|r| r.force_n[1])
                        .collect();
                crate::import::forces::ground_reaction_record(
                    &loads,
                    frame,
                    &forces.display().to_string(),
                    &plan_times_in_file,
                    &fz,
                    offset,
                    Some(options.filter_hz),
                )
            };
            let mut record = record_for(&plan, &model)?;
            let mass_given = options.person.mass_kg.is_some() || options.task.is_some();
            if !mass_given {
                let mean_fz = record.frames.iter().map(|f| f.force_n[1]).sum::<f64>()
                    / record.frames.len() as f64;
                let mass = mean_fz / crate::dynamics::GRAVITY_M_S2 - task.container.mass_kg;
                notes.push(format!(
                    "subject: body mass {mass:.1} kg from the plate (its mean vertical force over the lift, after the offset, over g, less the {:.1} kg box the hands carry), in place of the {:.1} kg estimated from stature",
                    task.container.mass_kg, task.subject.mass_kg
                ));
                task.subject.mass_kg = mass;
                task.validate().map_err(|e| {
                    bad(
                        path,
                        format!("the body mass from the plate is not valid: {e}"),
                    )
                })?;
                person_record.mass_kg = mass;
                person_record.mass_from = "plate";
                let model = crate::plan::limits::task_model(&task)?;
                plan = imported_plan(&task, &model, &motion, options.strength)?;
                record = record_for(&plan, &model)?;
            }
            if options.fit_trunk_com {
                // The bound: how much the person's hip-to-shoulder distance changed over
                // the lift (the rigid trunk's uncertainty, trunk_fit's notes).
                let trunk: Vec<f64> = distance_3d[lo..=sd.min(n - 1)]
                    .iter()
                    .map(|d| d[2])
                    .collect();
                let bound = trunk.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                    - trunk.iter().cloned().fold(f64::INFINITY, f64::min);
                let (fitted, fit) = trunk_fit::fit_trunk_com(
                    &task,
                    &plan,
                    &record,
                    box_contact_times(&plan),
                    bound,
                )?;
                notes.push(format!(
                    "trunk: centre of mass fitted to the plate's moment (--no-trunk-fit keeps the table's): {:+.1} cm along the hip-to-shoulder line (to {:.3} m above the hip) and {:+.1} cm {} of it, each within the {:.1} cm by which the hip-to-shoulder marker distance changed over the lift; residual moment RMS {:.1} % -> {:.1} % of COM height x peak force",
                    100.0 * fit.along_m,
                    fit.table_along_m + fit.along_m,
                    100.0 * fit.forward_m.abs(),
                    if fit.forward_m >= 0.0 { "ahead" } else { "behind" },
                    100.0 * fit.bound_m,
                    100.0 * fit.before_rms_share,
                    100.0 * fit.after_rms_share
                ));
                task = fitted;
                task.validate().map_err(|e| {
                    bad(
                        path,
                        format!("the trunk's centre of mass fitted to the plate is not valid: {e}"),
                    )
                })?;
                let model = crate::plan::limits::task_model(&task)?;
                plan = imported_plan(&task, &model, &motion, options.strength)?;
                record = record_for(&plan, &model)?;
                record.trunk_com_fit = Some(fit);
            }
            Some(record)
        }
    };
    plan.solve_time_s = started.elapsed().as_secs_f64();
    let box_contact_s = box_contact_times(&plan);

    let box_pitch_rad: Vec<f64> = at
        .iter()
        .map(|&t| {
            let i = tracks.time_s.partition_point(|&x| x < t - 1e-9).min(n - 1);
            path_box.pitch_rad[i]
        })
        .collect();
    let marker_error = ik::marker_error(&fit, lo, sd);
    let upright = (0..n)
        .max_by(|&a, &b| chain_markers[a][3].y.total_cmp(&chain_markers[b][3].y))
        .unwrap_or(0);
    let record = record::MocapRecord::new(record::RecordParts {
        map: &map_name,
        roles: &tracks.roles,
        plane: plane.record.clone(),
        window: win.clone(),
        marker_error,
        gaps: tracks.gaps.clone(),
        lengths,
        grip,
        size,
        box_height_m: height_m,
        person: person_record,
        stations: stations_record,
        upright_frame: upright,
        upright_time_s: tracks.time_s[upright],
        upright_q: fit.q[upright],
        box_pitch_rad,
    });
    for g in &tracks.gaps {
        notes.push(format!(
            "gap bridged: {} ({}) missing {} samples ({:.3} s) from t = {:.3} s, by a cubic through the {} samples each side",
            g.marker, g.role, g.samples, g.duration_s, g.from_s, gaps::FIT_SAMPLES
        ));
    }
    notes.push(format!(
        "inverse kinematics: marker RMS {:.1} mm over the lift (largest {:.1} mm), {:.1} mm over the recording",
        record.marker_error.rms_m * 1e3,
        record.marker_error.max_m * 1e3,
        record.marker_error.recording_rms_m * 1e3
    ));
    let import = ImportRecord {
        source: path.display().to_string(),
        kind: "trc",
        differentiator: differentiator_words(),
        filter_hz: Some(options.filter_hz),
        filter_evened_samples: false,
        resampled_from_frames: window_samples,
        tau_source: "inverse_dynamics",
        time_offset_s: win.lift_off_s,
        duration_s,
        task_duration_s: options
            .task
            .as_ref()
            .map(|t| t.duration_s)
            .unwrap_or(duration_s),
        notes,
        forces_file: options.forces.as_ref().map(|p| p.display().to_string()),
        plate_offset_s: options.plate_offset_s,
        mocap: Some(record),
        ground_reaction,
        box_contact_s,
    };
    Ok(MocapImported {
        imported: Imported {
            plan,
            record: import,
        },
        task,
    })
}

/// The body's mid-plane at frame `at`: the lateral coordinate (`frame`'s y) [m] of the
/// midpoint of the first of `pairs` whose two markers the file has, at the frame nearest `at`
/// where both are seen, with the pair's names.
fn body_mid_plane(
    trc: &trc::Trc,
    pairs: &[[String; 2]],
    frame: &crate::import::sagittal::SagittalFrame,
    at: usize,
) -> Option<([String; 2], f64)> {
    pairs.iter().find_map(|pair| {
        let (a, b) = (trc.marker(&pair[0])?, trc.marker(&pair[1])?);
        let n = a.samples.len().min(b.samples.len());
        (0..n)
            .filter_map(|k| match (a.samples[k], b.samples[k]) {
                (Some(p), Some(q)) => Some((
                    k.abs_diff(at),
                    0.5 * (frame.point(&p).y + frame.point(&q).y),
                )),
                _ => None,
            })
            .min_by_key(|(d, _)| *d)
            .map(|(_, y)| (pair.clone(), y))
    })
}

/// How near its destination surface a measured box's lowest corner must come to rest on it
/// [m]: twice the box markers' 8.4 mm inset (the lowest corner's estimate is that uncertain).
const TOUCH_DOWN_M: f64 = 0.017;

/// When the measured box left its origin (the lift-off, t = 0) and first reached its
/// destination surface (its lowest corner within [`TOUCH_DOWN_M`] of the surface's top, over
/// the surface) in plan time [s]; `None` for a destination held in the hands. A box that
/// slides on the table before it comes to rest touches it from then on.
fn box_contact_times(plan: &crate::plan::planner::Plan) -> Option<[f64; 2]> {
    let d = &plan.task.destination;
    if !d.has_surface() {
        return None;
    }
    let c = &plan.task.container;
    let (hw, hh) = (0.5 * c.width_m, 0.5 * c.height_m);
    let edge_x = d.distance_m - hw - d.edge_inset_m;
    let end = plan.frames.last()?.t_s;
    let touch = plan
        .frames
        .iter()
        .find(|f| {
            let [x, z, p] = f.container;
            let lowest = z - hh * p.cos().abs() - hw * p.sin().abs();
            x > edge_x && lowest <= d.surface_height_m + TOUCH_DOWN_M
        })
        .map_or(end, |f| f.t_s);
    Some([0.0, touch])
}
