//! The SQP's starting guesses, made one at a time as the search asks for them (the first
//! usually solves): motions through via postures that carry the box around the tables' front
//! edges (a local method cannot find its way around an edge from a path that cuts through
//! it), then the plain blend of the two end postures.

use crate::error::Result;
use crate::plan::initial_guess::{motion_through, ViaPoint};
use crate::plan::motion::MotionBasis;
use crate::plan::posture::{predict_via_posture, PostureGoal};
use crate::plan::sqp::SqpStatus;
use crate::plan::strategy::end_postures::Angles;

/// A starting guess: the motion's parameters [rad] and the via postures it passes, each with
/// its time [s].
pub(crate) type Guess = (Vec<f64>, Vec<(Angles, f64)>);

/// The guesses of one lift, in order. Each via posture is predicted once: the paths share
/// points.
pub(crate) struct Guesses<'p, F> {
    paths: Vec<Vec<ViaPoint>>,
    /// The goal of a via posture holding the container's centre at a point `(x, z)` [m].
    via_goal: F,
    basis: MotionBasis,
    initial: Angles,
    final_: Angles,
    predicted: Vec<((f64, f64), Option<Angles>)>,
    next_path: usize,
    blend_made: bool,
    _goal: std::marker::PhantomData<PostureGoal<'p>>,
}

impl<'p, F: Fn((f64, f64)) -> PostureGoal<'p>> Guesses<'p, F> {
    /// The guesses from `initial` to `final_` [rad] in `basis` through the via `paths`, each
    /// via posture predicted for `via_goal(centre)`.
    pub(crate) fn new(
        paths: Vec<Vec<ViaPoint>>,
        via_goal: F,
        basis: MotionBasis,
        initial: Angles,
        final_: Angles,
    ) -> Self {
        Guesses {
            paths,
            via_goal,
            basis,
            initial,
            final_,
            predicted: Vec::new(),
            next_path: 0,
            blend_made: false,
            _goal: std::marker::PhantomData,
        }
    }

    /// The via posture [rad] with the container's centre at `centre` [m]; `None` where none
    /// reaches it.
    fn via_posture(&mut self, centre: (f64, f64)) -> Result<Option<Angles>> {
        if let Some((_, q)) = self.predicted.iter().find(|(c, _)| *c == centre) {
            return Ok(*q);
        }
        let p = predict_via_posture(&(self.via_goal)(centre))?;
        let q = (p.status == SqpStatus::Solved).then_some(p.q);
        self.predicted.push((centre, q));
        Ok(q)
    }

    /// The next guess; `None` after the blend, the last.
    pub(crate) fn next_guess(&mut self) -> Result<Option<Guess>> {
        while self.next_path < self.paths.len() {
            let points = std::mem::take(&mut self.paths[self.next_path]);
            self.next_path += 1;
            let mut via = Vec::new();
            for v in &points {
                if let Some(q) = self.via_posture(v.centre_m)? {
                    via.push((q, v.t_s));
                }
            }
            if !via.is_empty() {
                let x = motion_through(&self.basis, &self.initial, &self.final_, &via);
                return Ok(Some((x, via)));
            }
        }
        if self.blend_made {
            return Ok(None);
        }
        self.blend_made = true;
        Ok(Some((vec![0.0; self.basis.param_count()], Vec::new())))
    }
}
