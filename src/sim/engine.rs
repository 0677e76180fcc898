//! A safe, liftsim-shaped wrapper around a MuJoCo model and its data: load an MJCF or URDF,
//! address joints by name, and ask for inverse dynamics, the mass matrix and body poses.

use std::path::Path;

use mujoco_rs::prelude::*;

use crate::body::{JointId, JOINT_COUNT};
use crate::error::{Error, Result};
use crate::sim::wrist::{forearm_pitch, Wrist};

/// One active contact: the two geoms, the penetration and the force.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactInfo {
    /// Name of the first geom.
    pub geom1: String,
    /// Name of the second geom.
    pub geom2: String,
    /// Signed distance [m] (negative: penetration).
    pub distance_m: f64,
    /// Contact point in the world [m].
    pub position_m: [f64; 3],
    /// Normal force [N] (the contact frame's first component).
    pub normal_force_n: f64,
    /// Magnitude of the tangential (friction) force [N]: the norm of the contact frame's
    /// second and third force components.
    pub tangential_force_n: f64,
    /// The contact's sliding friction coefficient `mu` [-].
    pub friction_mu: f64,
    /// Contact normal in the world (the contact frame's first axis, from geom1 to geom2).
    pub normal: [f64; 3],
}

/// A loaded MuJoCo model with one data buffer, and the qpos/dof address of each liftsim joint.
pub struct Engine {
    data: MjData<Box<MjModel>>,
    qpos_adr: [usize; JOINT_COUNT],
    dof_adr: [usize; JOINT_COUNT],
    /// qpos (= dof) addresses of the free foot's root joints `root_x`, `root_z`, `root_pitch`,
    /// when the model has them.
    root_adr: Option<[(usize, usize); 3]>,
    /// The container's hinge and wrist motor, when the model has them.
    wrist: Option<Wrist>,
    /// The joints' planned accelerations for the next step [rad/s^2], which the wrist turns
    /// into its inertial torque ([`Engine::set_planned_acceleration`]).
    planned_qdd: Option<[f64; JOINT_COUNT]>,
    /// The box's absolute pitch the wrist holds [rad], its rate [rad/s] and acceleration
    /// [rad/s^2]: zero (level) unless a measured motion turns the box
    /// ([`Engine::set_box_pitch`]).
    box_pitch: [f64; 3],
}

impl std::fmt::Debug for Engine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Engine")
            .field("nq", &self.nq())
            .field("nv", &self.nv())
            .finish()
    }
}

impl Engine {
    /// Loads an MJCF document.
    pub fn from_mjcf(xml: &str) -> Result<Engine> {
        let model = MjModel::from_xml_string(xml)
            .map_err(|e| Error::Mujoco(format!("could not load the MJCF: {e}")))?;
        Engine::wrap(model)
    }

    /// Loads an MJCF document in which only the named geoms keep their contact bits: every
    /// other geom collides with nothing (e.g. foot-floor contacts only, to tell a plan's
    /// dynamics apart from its collisions).
    pub fn from_mjcf_with_contacts_only(xml: &str, geoms: &[&str]) -> Result<Engine> {
        let mut model = MjModel::from_xml_string(xml)
            .map_err(|e| Error::Mujoco(format!("could not load the MJCF: {e}")))?;
        let keep: Vec<bool> = (0..model.ffi().ngeom as usize)
            .map(|i| {
                model
                    .id_to_name(MjtObjBase::mjOBJ_GEOM, i)
                    .is_some_and(|n| geoms.contains(&n))
            })
            .collect();
        for (i, k) in keep.iter().enumerate() {
            if !k {
                model.geom_contype_mut()[i] = 0;
                model.geom_conaffinity_mut()[i] = 0;
            }
        }
        Engine::wrap(model)
    }

    /// Loads an MJCF or URDF file (MuJoCo's own URDF importer).
    pub fn from_file(path: &Path) -> Result<Engine> {
        let model = MjModel::from_xml(path)
            .map_err(|e| Error::Mujoco(format!("could not load {}: {e}", path.display())))?;
        Engine::wrap(model)
    }

    /// Loads an MJCF or URDF file with contacts disabled: the model for inverse-dynamics
    /// checks, where the only support is the fixed base (a URDF's collision geometry would
    /// otherwise touch itself, since URDF cannot filter contacts).
    pub fn from_file_without_contacts(path: &Path) -> Result<Engine> {
        let mut model = MjModel::from_xml(path)
            .map_err(|e| Error::Mujoco(format!("could not load {}: {e}", path.display())))?;
        model.opt_mut().disableflags |= MjtDisableBit::mjDSBL_CONTACT as i32;
        Engine::wrap(model)
    }

    fn wrap(model: MjModel) -> Result<Engine> {
        let mut qpos_adr = [0; JOINT_COUNT];
        let mut dof_adr = [0; JOINT_COUNT];
        for j in JointId::ALL {
            let id = model
                .name_to_id(MjtObjBase::mjOBJ_JOINT, j.name())
                .ok_or_else(|| {
                    Error::Mujoco(format!("the model has no joint named '{}'", j.name()))
                })?;
            qpos_adr[j.index()] = model.jnt_qposadr()[id] as usize;
            dof_adr[j.index()] = model.jnt_dofadr()[id] as usize;
        }
        let root_ids: Vec<Option<usize>> = ["root_x", "root_z", "root_pitch"]
            .iter()
            .map(|n| model.name_to_id(MjtObjBase::mjOBJ_JOINT, n))
            .collect();
        let root_adr = if root_ids.iter().all(Option::is_some) {
            let adr = |k: usize| {
                let id = root_ids[k].expect("checked above");
                (
                    model.jnt_qposadr()[id] as usize,
                    model.jnt_dofadr()[id] as usize,
                )
            };
            Some([adr(0), adr(1), adr(2)])
        } else {
            None
        };
        let wrist = Wrist::find(&model);

        let data = MjData::try_new(Box::new(model))
            .map_err(|e| Error::Mujoco(format!("mj_makeData failed: {e}")))?;
        Ok(Engine {
            data,
            qpos_adr,
            dof_adr,
            root_adr,
            wrist,
            planned_qdd: None,
            box_pitch: [0.0; 3],
        })
    }

    /// The underlying MuJoCo model.
    pub fn model(&self) -> &MjModel {
        self.data.model()
    }

    /// The velocity (dof) address of the named joint, if the model has it.
    pub fn dof_of(&self, joint: &str) -> Option<usize> {
        let id = self.model().name_to_id(MjtObjBase::mjOBJ_JOINT, joint)?;
        Some(self.model().jnt_dofadr()[id] as usize)
    }

    /// Number of position coordinates.
    pub fn nq(&self) -> usize {
        self.model().ffi().nq as usize
    }

    /// Number of degrees of freedom.
    pub fn nv(&self) -> usize {
        self.model().ffi().nv as usize
    }

    /// Sum of all body masses [kg].
    pub fn total_mass_kg(&self) -> f64 {
        self.model().body_mass().iter().sum()
    }

    /// Mass of the named body [kg], if it exists.
    pub fn body_mass_kg(&self, name: &str) -> Option<f64> {
        let id = self.model().name_to_id(MjtObjBase::mjOBJ_BODY, name)?;
        Some(self.model().body_mass()[id])
    }

    /// Lower and upper limit of a liftsim joint [rad].
    pub fn joint_range(&self, j: JointId) -> [f64; 2] {
        let id = self
            .model()
            .name_to_id(MjtObjBase::mjOBJ_JOINT, j.name())
            .expect("checked at load");
        self.model().jnt_range()[id]
    }

    /// Sets the five joint angles [rad] and velocities [rad/s]; every other coordinate keeps its
    /// reference value (the root at the origin) and zero velocity.
    pub fn set_state(&mut self, q: &[f64; JOINT_COUNT], qd: &[f64; JOINT_COUNT]) {
        self.data.reset();
        for j in 0..JOINT_COUNT {
            self.data.qpos_mut()[self.qpos_adr[j]] = q[j];
            self.data.qvel_mut()[self.dof_adr[j]] = qd[j];
        }
        // A box on its hinge is held level, as the planner assumes.
        // The root is at its reference pose here, so the forearm's pitch is the joints' alone.
        if let Some(w) = self.wrist {
            let [pitch, rate, _] = self.box_pitch;
            self.data.qpos_mut()[w.qpos_adr()] = w.level_angle(forearm_pitch(q)) + pitch;
            self.data.qvel_mut()[w.dof_adr()] = -forearm_pitch(qd) + rate;
        }
    }

    /// MuJoCo's `mj_inverse` at `(q, qd, qdd)` with every other dof's acceleration zero:
    /// the generalized force of each liftsim joint [N m] and the whole `qfrc_inverse` vector.
    pub fn inverse(
        &mut self,
        q: &[f64; JOINT_COUNT],
        qd: &[f64; JOINT_COUNT],
        qdd: &[f64; JOINT_COUNT],
    ) -> ([f64; JOINT_COUNT], Vec<f64>) {
        self.set_state(q, qd);
        for v in self.data.qacc_mut().iter_mut() {
            *v = 0.0;
        }
        for j in 0..JOINT_COUNT {
            self.data.qacc_mut()[self.dof_adr[j]] = qdd[j];
        }
        if let Some(w) = self.wrist {
            self.data.qacc_mut()[w.dof_adr()] = -forearm_pitch(qdd) + self.box_pitch[2];
        }
        self.data.inverse();
        let all = self.data.qfrc_inverse().to_vec();
        let tau = std::array::from_fn(|j| all[self.dof_adr[j]]);
        (tau, all)
    }

    /// The joint-space mass matrix restricted to the five liftsim joints [kg m^2].
    pub fn mass_matrix(&mut self, q: &[f64; JOINT_COUNT]) -> [[f64; JOINT_COUNT]; JOINT_COUNT] {
        self.set_state(q, &[0.0; JOINT_COUNT]);
        self.data.forward();
        let nv = self.nv();
        let mut full = vec![0.0; nv * nv];
        self.data.full_m(&mut full).expect("buffer sized nv*nv");
        std::array::from_fn(|r| {
            std::array::from_fn(|c| full[self.dof_adr[r] * nv + self.dof_adr[c]])
        })
    }

    /// World position of the named body's frame origin [m] at posture `q` (after `mj_forward`).
    pub fn body_position(&mut self, name: &str, q: &[f64; JOINT_COUNT]) -> Option<[f64; 3]> {
        let id = self.model().name_to_id(MjtObjBase::mjOBJ_BODY, name)?;
        self.set_state(q, &[0.0; JOINT_COUNT]);
        self.data.forward();
        let p = self.data.xpos()[id];
        Some(p)
    }

    /// Names of all bodies, in MuJoCo's order (world first).
    pub fn body_names(&self) -> Vec<String> {
        let m = self.model();
        (0..m.ffi().nbody as usize)
            .map(|i| {
                m.id_to_name(MjtObjBase::mjOBJ_BODY, i)
                    .unwrap_or("")
                    .to_string()
            })
            .collect()
    }

    /// Sets the motor controls [N m] in joint order (the MJCF's motors have gear 1, so a
    /// control is a joint torque).
    pub fn set_ctrl(&mut self, tau: &[f64; JOINT_COUNT]) {
        self.data.ctrl_mut()[..JOINT_COUNT].copy_from_slice(tau);
    }

    /// Sets one generalized coordinate by index (root joints, for example).
    pub fn set_qpos_at(&mut self, index: usize, value: f64) {
        self.data.qpos_mut()[index] = value;
    }

    /// The joints' planned accelerations over the next steps [rad/s^2] (`None`: none, the
    /// joints held): the wrist keeps the box level against them.
    pub fn set_planned_acceleration(&mut self, qdd: Option<[f64; JOINT_COUNT]>) {
        self.planned_qdd = qdd;
    }

    /// The box's absolute pitch that the wrist holds from now on [rad], with its rate [rad/s]
    /// and acceleration [rad/s^2] (default zero: level); [`Engine::set_state`] and
    /// [`Engine::inverse`] put the box's hinge at it too. For measured motions, whose boxes
    /// pitch in the hands.
    pub fn set_box_pitch(&mut self, pitch: [f64; 3]) {
        self.box_pitch = pitch;
    }

    /// Advances the simulation by one time step.
    pub fn step(&mut self) {
        if let Some(w) = self.wrist {
            let root_pitch = self.root_adr.map(|a| a[2]);
            w.hold_level(
                &mut self.data,
                root_pitch,
                (&self.qpos_adr, &self.dof_adr),
                self.planned_qdd.as_ref(),
                self.box_pitch,
            );
        }
        self.data.step();
    }

    /// Recomputes all derived quantities (positions, contacts, forces) for the current state.
    pub fn forward(&mut self) {
        self.data.forward();
    }

    /// Simulation time [s].
    pub fn time_s(&self) -> f64 {
        self.data.ffi().time
    }

    /// Integration time step [s].
    pub fn timestep_s(&self) -> f64 {
        self.model().opt().timestep
    }

    /// All generalized coordinates.
    pub fn qpos(&self) -> &[f64] {
        self.data.qpos()
    }

    /// All generalized velocities.
    pub fn qvel(&self) -> &[f64] {
        self.data.qvel()
    }

    /// The five liftsim joint angles [rad].
    pub fn joint_angles(&self) -> [f64; JOINT_COUNT] {
        std::array::from_fn(|j| self.data.qpos()[self.qpos_adr[j]])
    }

    /// The five liftsim joint velocities [rad/s].
    pub fn joint_velocities(&self) -> [f64; JOINT_COUNT] {
        std::array::from_fn(|j| self.data.qvel()[self.dof_adr[j]])
    }

    /// Active contacts after the last step or forward pass.
    pub fn contacts(&self) -> Vec<ContactInfo> {
        let m = self.model();
        let name = |id: i32| {
            m.id_to_name(MjtObjBase::mjOBJ_GEOM, id as usize)
                .unwrap_or("")
                .to_string()
        };
        self.data
            .contact()
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let f = self.data.contact_force(i);
                ContactInfo {
                    geom1: name(c.geom1),
                    geom2: name(c.geom2),
                    distance_m: c.dist,
                    position_m: c.pos,
                    normal_force_n: f[0],
                    tangential_force_n: f[1].hypot(f[2]),
                    friction_mu: c.mu,
                    normal: [c.frame[0], c.frame[1], c.frame[2]],
                }
            })
            .collect()
    }

    /// Centre of mass [m] of the named body and all its descendants, as of the last step or
    /// forward pass (MuJoCo's `subtree_com`); `None` when there is no such body. For the
    /// `foot` body of a liftsim model this is the whole body's centre of mass with the
    /// container.
    pub fn subtree_com(&self, body: &str) -> Option<[f64; 3]> {
        let id = self.model().name_to_id(MjtObjBase::mjOBJ_BODY, body)?;
        Some(self.data.subtree_com()[id])
    }

    /// Sets the five joint angles [rad] and velocities [rad/s] without touching any other
    /// coordinate, velocity, the time or the controls (unlike [`Engine::set_state`]).
    pub fn set_joint_state(&mut self, q: &[f64; JOINT_COUNT], qd: &[f64; JOINT_COUNT]) {
        for j in 0..JOINT_COUNT {
            self.data.qpos_mut()[self.qpos_adr[j]] = q[j];
            self.data.qvel_mut()[self.dof_adr[j]] = qd[j];
        }
    }

    /// Sets the velocity of every coordinate besides the five liftsim joints (the root, the
    /// container's hinge) to zero [m/s, rad/s].
    pub fn stop_other_coordinates(&mut self) {
        let nv = self.nv();
        for i in 0..nv {
            if !self.dof_adr.contains(&i) {
                self.data.qvel_mut()[i] = 0.0;
            }
        }
    }

    /// The free foot's root pose (`root_x` [m], `root_z` [m], `root_pitch` [rad]), or `None`
    /// for a model without root joints (a welded foot).
    pub fn root_pose(&self) -> Option<[f64; 3]> {
        let adr = self.root_adr?;
        Some(std::array::from_fn(|k| self.data.qpos()[adr[k].0]))
    }

    /// The free foot's root velocities (`root_x`, `root_z` [m/s], `root_pitch` [rad/s]), or
    /// `None` for a model without root joints.
    pub fn root_velocity(&self) -> Option<[f64; 3]> {
        let adr = self.root_adr?;
        Some(std::array::from_fn(|k| self.data.qvel()[adr[k].1]))
    }

    /// Sets the root joints' velocities (`root_x`, `root_z` [m/s], `root_pitch` [rad/s]); does
    /// nothing for a model without root joints.
    pub fn set_root_velocity(&mut self, v: &[f64; 3]) {
        if let Some(adr) = self.root_adr {
            for k in 0..3 {
                self.data.qvel_mut()[adr[k].1] = v[k];
            }
        }
    }

    /// Sets the simulation time [s] (e.g. back to 0 after a settling phase).
    pub fn set_time_s(&mut self, t: f64) {
        // SAFETY: `time` is a plain f64 field of mjData that no wrapper invariant depends on;
        // writing it cannot invalidate any pointer or buffer size.
        unsafe {
            self.data.ffi_mut().time = t;
        }
    }

    /// Control range [N m] of the motor of joint `j` (the MJCF's motors are in joint order);
    /// `None` when that motor is not control-limited.
    pub fn ctrl_range(&self, j: JointId) -> Option<[f64; 2]> {
        let m = self.model();
        if j.index() >= m.ffi().nu as usize || !m.actuator_ctrllimited()[j.index()] {
            return None;
        }
        Some(m.actuator_ctrlrange()[j.index()])
    }

    /// Whether every coordinate and velocity is finite (a diverged simulation is not).
    pub fn state_is_finite(&self) -> bool {
        self.data
            .qpos()
            .iter()
            .chain(self.data.qvel())
            .all(|v| v.is_finite())
    }

    /// Number of actuators.
    pub fn actuator_count(&self) -> usize {
        self.model().ffi().nu as usize
    }
}
