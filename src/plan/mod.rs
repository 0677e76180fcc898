//! Planning a lift: the parametrised joint trajectories of Hsiang & Ayoub (1994), the
//! objective and named constraints, and the solvers.

pub mod between_frames;
pub mod collision;
pub mod continuous_time;
pub mod diagnosis;
pub mod dp;
pub mod files;
pub mod initial_guess;
pub mod limits;
pub mod motion;
pub mod planner;
pub mod posture;
pub mod problem;
pub mod read;
pub mod sqp;
pub mod step;
pub(crate) mod strategy;
pub mod suggest;
pub mod task_change;
pub mod two_phase;
pub mod workstation;
