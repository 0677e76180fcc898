//! The plane shapes of the checks: the box's and a surface's rectangles, the foot's outline,
//! the shank's at an ankle angle, and where a convex outline lies within a band of heights.

use crate::body::{BodyModel, JointId, Planar};
use crate::export::mjcf::FOOT_CONTACT_RADIUS_M;
use crate::export::scene::SURFACE_THICKNESS_M;
use crate::task::{Container, Station, Task};

/// Below this two shapes only touch [m]: a box resting on a surface is not inside it.
pub const TOUCH_M: f64 = 1e-6;

/// Largest step between the sampled ankle angles [rad] (1 deg): no point of the shank is more
/// than 4 mm from where it is at the nearest sample, the margin its outline is shrunk by.
const ANKLE_STEP_RAD: f64 = std::f64::consts::PI / 180.0;

/// A point `(x forward, z up)` [m].
pub type Pt = (f64, f64);

/// A level rectangle `[x0, x1] x [z0, z1]` [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub x0: f64,
    pub x1: f64,
    pub z0: f64,
    pub z1: f64,
}

impl Rect {
    /// The container at rest at `st` (held or on its surface): `width_m` is its depth along x.
    pub fn of_box(c: &Container, st: &Station) -> Rect {
        let z0 = st.surface_height_m.max(0.0);
        Rect {
            x0: st.distance_m - 0.5 * c.width_m,
            x1: st.distance_m + 0.5 * c.width_m,
            z0,
            z1: z0 + c.height_m,
        }
    }

    /// The table or shelf top at `st`, `None` for the floor or a box held in the air.
    pub fn of_surface(c: &Container, st: &Station) -> Option<Rect> {
        st.has_surface().then(|| {
            let x0 = st.front_edge_x_m(c);
            Rect {
                x0,
                x1: x0 + st.surface_depth_m,
                z0: st.surface_height_m - SURFACE_THICKNESS_M,
                z1: st.surface_height_m,
            }
        })
    }

    /// Whether the two share more than a boundary.
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 - TOUCH_M
            && o.x0 < self.x1 - TOUCH_M
            && self.z0 < o.z1 - TOUCH_M
            && o.z0 < self.z1 - TOUCH_M
    }

    /// Whether they overlap along x.
    pub fn overlaps_in_x(&self, o: &Rect) -> bool {
        self.x0 < o.x1 - TOUCH_M && o.x0 < self.x1 - TOUCH_M
    }

    /// Whether the segment from `p` to `q` passes through the rectangle's inside (Liang-Barsky
    /// clipping): along an edge or through a corner it does not.
    pub fn crossed_by(&self, p: Pt, q: Pt) -> bool {
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        for (from, step, lo, hi) in [
            (p.0, q.0 - p.0, self.x0 + TOUCH_M, self.x1 - TOUCH_M),
            (p.1, q.1 - p.1, self.z0 + TOUCH_M, self.z1 - TOUCH_M),
        ] {
            if lo >= hi {
                return false;
            }
            if step.abs() < 1e-15 {
                if from <= lo || from >= hi {
                    return false;
                }
                continue;
            }
            let (a, b) = ((lo - from) / step, (hi - from) / step);
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
            if t0 >= t1 {
                return false;
            }
        }
        true
    }

    /// The length of the shortest path from `a` to `b` that keeps out of the rectangle [m]: the
    /// straight line, or around its corners (shortest paths past a convex polygon bend only at
    /// its corners; Dijkstra over the six points).
    pub fn path_around(&self, a: Pt, b: Pt) -> f64 {
        let p = [
            a,
            b,
            (self.x0, self.z0),
            (self.x1, self.z0),
            (self.x1, self.z1),
            (self.x0, self.z1),
        ];
        let mut dist = [f64::INFINITY; 6];
        let mut done = [false; 6];
        dist[0] = 0.0;
        while let Some(i) = (0..6)
            .filter(|&i| !done[i] && dist[i].is_finite())
            .min_by(|&i, &j| dist[i].total_cmp(&dist[j]))
        {
            done[i] = true;
            for j in (0..6).filter(|&j| !done[j] && !self.crossed_by(p[i], p[j])) {
                let d = dist[i] + (p[j].0 - p[i].0).hypot(p[j].1 - p[i].1);
                dist[j] = dist[j].min(d);
            }
        }
        dist[1]
    }

    /// Whether this rectangle shares more than a boundary with the convex `outline`.
    pub fn meets(&self, outline: &[Pt]) -> bool {
        x_range_in_band(outline, self.z0 + TOUCH_M, self.z1 - TOUCH_M)
            .is_some_and(|(lo, hi)| hi > self.x0 + TOUCH_M && lo < self.x1 - TOUCH_M)
    }
}

/// The x-range of a convex outline (vertices in order around it) between the heights `z0` and
/// `z1`, `None` where it does not reach them. The outline cut by the band is convex, with
/// corners at the outline's corners inside the band and where its edges cross the band's lines.
pub fn x_range_in_band(outline: &[Pt], z0: f64, z1: f64) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, &(xa, za)) in outline.iter().enumerate() {
        let (xb, zb) = outline[(i + 1) % outline.len()];
        let mut take = |x: f64| {
            lo = lo.min(x);
            hi = hi.max(x);
        };
        if (z0..=z1).contains(&za) {
            take(xa);
        }
        for z in [z0, z1] {
            if (za - z) * (zb - z) < 0.0 {
                take(xa + (xb - xa) * (z - za) / (zb - za));
            }
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// The foot's sagittal outline, fixed on the floor: the hull of its heel and toe contact
/// spheres (those of the exports) and the ankle joint. Bone and flesh fill it in every person,
/// so a box that enters it stands in the foot.
pub fn foot_outline(model: &BodyModel) -> [Pt; 7] {
    let f = &model.foot;
    let r = FOOT_CONTACT_RADIUS_M;
    [
        (f.heel_x_m + r, 0.0),
        (f.toe_x_m - r, 0.0),
        (f.toe_x_m, r),
        (f.toe_x_m - r, 2.0 * r),
        (0.0, f.ankle_height_m),
        (f.heel_x_m + r, 2.0 * r),
        (f.heel_x_m, r),
    ]
}

/// The ankle's range of motion for `task` [rad]: the model's, with the task's `[limits.ankle]`
/// (a model from [`crate::plan::limits::task_model`] already has them).
pub fn ankle_range(model: &BodyModel, task: &Task) -> (f64, f64) {
    let range = &model.joint(JointId::Ankle).range;
    let o = task.limits.get(JointId::Ankle.name());
    (
        o.and_then(|o| o.min_deg)
            .map_or(range.min_rad, f64::to_radians),
        o.and_then(|o| o.max_deg)
            .map_or(range.max_rad, f64::to_radians),
    )
}

/// The ankle's range sampled at most [`ANKLE_STEP_RAD`] apart, from plantarflexion (shank back)
/// to dorsiflexion, and how far any point of the shank moves from its nearest sample [m]:
/// by that much the shank's outline is shrunk when an overlap must hold at every angle.
pub fn ankle_samples(model: &BodyModel, task: &Task) -> (impl Iterator<Item = f64>, f64) {
    let (lo, hi) = ankle_range(model, task);
    let n = (((hi - lo) / ANKLE_STEP_RAD).ceil() as usize).max(1);
    let step = (hi - lo) / n as f64;
    let shank = &model.segments[crate::body::seg::SHANK];
    let moves = shank.collision_axis_m().1.norm() * 0.5 * step;
    ((0..=n).map(move |k| lo + k as f64 * step), moves)
}

/// The shank's collision axis (that of the exports and the planner) at ankle angle `q` [rad],
/// in the world, and its radius [m].
fn shank_axis(model: &BodyModel, q: f64) -> (Planar, Planar, f64) {
    let shank = &model.segments[crate::body::seg::SHANK];
    let ankle = Planar::new(0.0, model.foot.ankle_height_m);
    // A joint angle turns its child by axis_sign * q about +y: x' = c x + s z, z' = c z - s x.
    let (s, c) = (JointId::Ankle.axis_sign() * q).sin_cos();
    let world = |p: Planar| ankle + Planar::new(c * p.x + s * p.y, c * p.y - s * p.x);
    let (from, to) = shank.collision_axis_m();
    (world(from), world(to), shank.radius_m)
}

/// A hexagon inside the shank's capsule at ankle angle `q`, everywhere within `radius - shrink`
/// of its axis: a box that meets it meets the shank at every angle `shrink` of motion away.
pub fn shank_core(model: &BodyModel, q: f64, shrink: f64) -> [Pt; 6] {
    let (a, b, r) = shank_axis(model, q);
    let rho = (r - shrink).max(0.0);
    let u = (b - a).normalize() * rho;
    let n = Planar::new(-u.y, u.x);
    [a - u, a + n, b + n, b + u, b - n, a - n].map(|p| (p.x, p.y))
}

/// A rectangle holding the shank's capsule at ankle angle `q`: a box clear of it is clear of the
/// shank.
pub fn shank_bound(model: &BodyModel, q: f64) -> [Pt; 4] {
    let (a, b, r) = shank_axis(model, q);
    let u = (b - a).normalize() * r;
    let n = Planar::new(-u.y, u.x);
    [a - u + n, b + u + n, b + u - n, a - u - n].map(|p| (p.x, p.y))
}

/// Whether the shank meets every one of `boxes` at every ankle angle of the task's range.
/// Certain: the shank's outline is shrunk by how far it moves between samples.
pub fn shank_always_meets(model: &BodyModel, task: &Task, boxes: &[Rect]) -> bool {
    let (angles, moves) = ankle_samples(model, task);
    // From the shank leaning back, where a box in front is clear first.
    angles.into_iter().all(|q| {
        let core = shank_core(model, q, moves);
        boxes.iter().all(|b| b.meets(&core))
    })
}

/// The least x of a box's near face [m], between the heights `z0` and `z1`, that clears the
/// shank at one of the sampled ankle angles (then [`shank_always_meets`] is false), and that
/// angle [rad]. `None` when the shank never reaches those heights.
pub fn shank_clearing_x(model: &BodyModel, task: &Task, z0: f64, z1: f64) -> Option<(f64, f64)> {
    let (angles, _) = ankle_samples(model, task);
    angles
        .filter_map(|q| x_range_in_band(&shank_bound(model, q), z0, z1).map(|(_, hi)| (hi, q)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

/// The least x of a box's near face [m], between the heights `z0` and `z1`, that clears the
/// foot; `None` when the foot does not reach those heights.
pub fn foot_clearing_x(model: &BodyModel, z0: f64, z1: f64) -> Option<f64> {
    x_range_in_band(&foot_outline(model), z0, z1).map(|(_, hi)| hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::seg;
    use crate::dynamics::ChainState;

    fn task(stature: f64) -> (BodyModel, Task) {
        let mut t = crate::task::default_task().unwrap();
        t.subject.stature_m = stature;
        (crate::plan::limits::task_model(&t).unwrap(), t)
    }

    #[test]
    fn workstation_the_shank_axis_is_the_kinematics_one() {
        let (model, _) = task(1.755);
        let (from, to) = model.segments[seg::SHANK].collision_axis_m();
        for deg in [-50.0, -10.0, 0.0, 20.0, 45.0_f64] {
            let q = deg.to_radians();
            let chain = ChainState::at_rest(&model, &[q, 0.3, 0.2, 0.1, 0.4]);
            let (a, b, _) = shank_axis(&model, q);
            assert!((chain.point(seg::SHANK, from) - a).norm() < 1e-12, "{deg}");
            assert!((chain.point(seg::SHANK, to) - b).norm() < 1e-12, "{deg}");
        }
        // Dorsiflexion leans the shank forward.
        assert!(shank_axis(&model, 0.3).1.x > 0.0);
    }

    #[test]
    fn workstation_band_ranges_of_a_square_and_a_diamond() {
        let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        assert_eq!(x_range_in_band(&square, 0.2, 0.4), Some((0.0, 1.0)));
        assert_eq!(x_range_in_band(&square, 1.5, 2.0), None);
        let diamond = [(0.0, -1.0), (1.0, 0.0), (0.0, 1.0), (-1.0, 0.0)];
        let (lo, hi) = x_range_in_band(&diamond, 0.5, 2.0).unwrap();
        assert!((lo + 0.5).abs() < 1e-12 && (hi - 0.5).abs() < 1e-12);
        let r = Rect {
            x0: 0.4,
            x1: 0.6,
            z0: 0.5,
            z1: 0.7,
        };
        assert!(r.meets(&diamond));
        assert!(
            !Rect { x0: 0.5, ..r }.meets(&diamond),
            "touching is not meeting"
        );
    }

    #[test]
    fn workstation_the_shortest_way_around_a_slab() {
        let slab = Rect {
            x0: 0.0,
            x1: 1.0,
            z0: 0.0,
            z1: 0.1,
        };
        // In the clear: straight.
        assert!((slab.path_around((-1.0, 0.5), (2.0, 0.5)) - 3.0).abs() < 1e-12);
        // From under to over: around the nearer end.
        let d = slab.path_around((0.1, -0.1), (0.1, 0.2));
        let expect = 0.1f64.hypot(0.1) + 0.1 + 0.1f64.hypot(0.1);
        assert!((d - expect).abs() < 1e-12, "{d} vs {expect}");
        assert!(slab.crossed_by((0.5, -1.0), (0.5, 1.0)));
        assert!(!slab.crossed_by((0.0, 0.0), (1.0, 0.0)), "along an edge");
    }

    #[test]
    fn workstation_the_foot_outline_is_convex_and_inside_heel_toe_and_ankle() {
        for stature in [1.2, 1.5, 1.755, 2.2] {
            let (model, _) = task(stature);
            let p = foot_outline(&model);
            for i in 0..p.len() {
                let (a, b, c) = (p[i], p[(i + 1) % p.len()], p[(i + 2) % p.len()]);
                let cross = (b.0 - a.0) * (c.1 - b.1) - (b.1 - a.1) * (c.0 - b.0);
                assert!(cross > 0.0, "{stature}: turn at {b:?}");
            }
        }
    }

    #[test]
    fn workstation_the_shank_core_lies_in_the_capsule_and_the_bound_holds_it() {
        let (model, t) = task(1.755);
        let (_, moves) = ankle_samples(&model, &t);
        assert!(moves > 0.0 && moves < 0.005, "{moves}");
        let q = 0.2;
        let (a, b, r) = shank_axis(&model, q);
        let seg_dist = |p: Planar| {
            let s = ((p - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
            (p - (a + (b - a) * s)).norm()
        };
        for (x, z) in shank_core(&model, q, moves) {
            assert!(seg_dist(Planar::new(x, z)) <= r - moves + 1e-12);
        }
        let bound = shank_bound(&model, q);
        let (lo, hi) = x_range_in_band(&bound, -1.0, 3.0).unwrap();
        assert!(lo <= a.x.min(b.x) - r + 1e-12 && hi >= a.x.max(b.x) + r - 1e-12);
    }

    #[test]
    fn workstation_a_task_ankle_limit_narrows_the_sweep() {
        let (model, mut t) = task(1.755);
        t.limits.insert(
            "ankle".into(),
            crate::task::JointLimitOverride {
                min_deg: Some(-5.0),
                ..Default::default()
            },
        );
        let (lo, hi) = ankle_range(&model, &t);
        assert!((lo - (-5.0_f64).to_radians()).abs() < 1e-12);
        assert_eq!(hi, model.joint(JointId::Ankle).range.max_rad);
    }
}
