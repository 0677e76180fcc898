//! `liftsim model --format osim`: the OpenSim model loads in OpenSim 4.6,
//! has the subject's mass, liftsim's coordinates in liftsim's order and sign, actuators whose
//! optimal force is the joint's strength, puts the container where liftsim puts it, and its
//! inverse dynamics reproduces liftsim's. OpenSim comes from PyPI (`pip install
//! opensim==4.6`); the Python that has it is `LIFTSIM_OPENSIM_PYTHON`, else the `make peers`
//! environment, else `python3`. Where none has it, the OpenSim part is skipped with a message.

use std::path::{Path, PathBuf};
use std::process::Command;

use liftsim::body::{BodyModel, JointId, JOINT_COUNT};
use liftsim::dynamics::{inverse_dynamics, ChainState, HeldLoad};
use liftsim::task::Task;
use serde_json::{json, Value};

fn opensim_python() -> Option<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let candidates: Vec<PathBuf> = std::env::var_os("LIFTSIM_OPENSIM_PYTHON")
        .map(PathBuf::from)
        .into_iter()
        .chain([
            root.join("bench/.venv/opensim/bin/python"),
            PathBuf::from("python3"),
        ])
        .collect();
    candidates.into_iter().find(|py| {
        Command::new(py)
            .args(["-c", "import opensim"])
            .output()
            .is_ok_and(|o| o.status.success())
    })
}

fn temp_dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("liftsim-osim-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn the_osim_model_loads_in_opensim_and_reproduces_liftsims_dynamics() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = temp_dir();
    // The default task with the box held at its centre: the .osim export welds the box to the
    // forearm, which carries a level box exactly only when it is held at its centre (held by
    // its top edges, the weld would turn the box's offset with the forearm).
    let mut centred = Task::from_file(&root.join("data/tasks/default.toml")).unwrap();
    centred.container.grip = liftsim::task::GripPlace::Centre;
    let task_path = dir.join("centred_task.json");
    std::fs::write(&task_path, serde_json::to_string(&centred).unwrap()).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_liftsim"))
        .args(["model", "--format", "osim", "-o"])
        .arg(&dir)
        .arg("--task")
        .arg(&task_path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let osim = dir.join("liftsim.osim");
    let text = std::fs::read_to_string(&osim).unwrap();
    for j in JointId::ALL {
        assert!(text.contains(&format!(r#"<Coordinate name="{}">"#, j.name())));
    }

    let Some(python) = opensim_python() else {
        eprintln!(
            "skipped the OpenSim part: no Python with the `opensim` module (pip install \
             opensim==4.6, or set LIFTSIM_OPENSIM_PYTHON)"
        );
        std::fs::remove_dir_all(&dir).unwrap();
        return;
    };

    let task = Task::from_file(&task_path).unwrap();
    let model = BodyModel::new(&task.subject).unwrap();
    let load = HeldLoad::level(&model, &task.container);
    // States spread over the range of motion, moving and accelerating.
    let states: Vec<[[f64; JOINT_COUNT]; 3]> = (0..6)
        .map(|k| {
            let s = k as f64 / 5.0;
            std::array::from_fn(|part| {
                std::array::from_fn(|j| {
                    let r = model.joint(JointId::ALL[j]).range;
                    match part {
                        0 => {
                            r.min_rad
                                + (0.2 + 0.6 * ((s + 0.37 * j as f64) % 1.0))
                                    * (r.max_rad - r.min_rad)
                        }
                        1 => 1.5 * (s - 0.5) * (1.0 + j as f64 * 0.3),
                        _ => 8.0 * (0.5 - s) + j as f64,
                    }
                })
            })
        })
        .collect();
    let states_json = json!({
        "states": states.iter().map(|[q, qd, qdd]| json!({"q": q, "qd": qd, "qdd": qdd})).collect::<Vec<_>>()
    });
    let states_path = dir.join("states.json");
    std::fs::write(&states_path, states_json.to_string()).unwrap();
    let plan = liftsim::plan::planner::plan_task(&task, &Default::default()).unwrap();
    liftsim::plan::files::write_plan(&plan, &dir).unwrap();
    let result_path = dir.join("opensim.json");
    let run = Command::new(&python)
        .arg(root.join("tests/osim/check_osim.py"))
        .arg(&osim)
        .arg(&states_path)
        .arg(&result_path)
        .arg(dir.join("plan.sto"))
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "OpenSim could not use the model:\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let r: Value = serde_json::from_str(&std::fs::read_to_string(&result_path).unwrap()).unwrap();

    let mass = model.total_mass_kg() + task.container.mass_kg;
    let got = r["mass_kg"].as_f64().unwrap();
    assert!((got - mass).abs() < 1e-9 * mass, "{got} vs {mass}");
    let names: Vec<&str> = r["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    let ours: Vec<&str> = JointId::ALL.iter().map(|j| j.name()).collect();
    assert_eq!(names, ours);
    // The plan's .sto opens on this model: its columns are the model's coordinates.
    let columns: Vec<&str> = r["sto_columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(columns, ours);
    assert_eq!(r["sto_in_degrees"], "yes");
    assert_eq!(r["sto_rows"].as_u64().unwrap() as usize, plan.frames.len());
    for j in JointId::ALL {
        let f = r["optimal_force_nm"][j.name()].as_f64().unwrap();
        assert!((f - model.joint(j).strength.effort_nm()).abs() < 1e-9);
    }

    let mut worst = 0.0_f64;
    for ([q, qd, qdd], row) in states.iter().zip(r["states"].as_array().unwrap()) {
        let id = inverse_dynamics(&model, Some(&load), q, qd, qdd);
        let tau: Vec<f64> = row["tau_nm"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let scale = id.tau_nm.iter().fold(1.0_f64, |m, t| m.max(t.abs()));
        for j in 0..JOINT_COUNT {
            worst = worst.max((tau[j] - id.tau_nm[j]).abs() / scale);
        }
        // The container where liftsim's kinematics puts it: OpenSim (x, y, z) = liftsim (x, z, -y).
        let (centre, _) = ChainState::at_rest(&model, q).container_pose(&load);
        let p: Vec<f64> = row["container_m"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert!(
            (p[0] - centre.x).abs() < 1e-9 && (p[1] - centre.y).abs() < 1e-9 && p[2].abs() < 1e-12,
            "{p:?} vs {centre:?}"
        );
    }
    eprintln!("OpenSim inverse dynamics vs liftsim: largest relative difference {worst:.2e}");
    assert!(worst < 1e-9, "{worst}");
    std::fs::remove_dir_all(&dir).unwrap();
}
