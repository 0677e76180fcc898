//! `models/` holds the generated URDF, MJCF and OpenSim models of the 50th-percentile man and woman; this test
//! fails when they are out of date with the generator (regenerate with `make models`).

use liftsim::app::model_export::{MJCF_FILE, OSIM_FILE, URDF_FILE};
use liftsim::body::{BodyModel, Sex, Subject};
use liftsim::export::build_scene;
use liftsim::export::{to_mjcf, to_osim, to_urdf, MjcfOptions};

#[test]
fn committed_models_match_the_generator() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    for (dir, sex) in [("male_50th", Sex::Male), ("female_50th", Sex::Female)] {
        let scene = build_scene(BodyModel::new(&Subject::median(sex)).unwrap(), None);
        for (file, fresh) in [
            (URDF_FILE, to_urdf(&scene).unwrap()),
            (MJCF_FILE, to_mjcf(&scene, &MjcfOptions::default())),
            (OSIM_FILE, to_osim(&scene)),
        ] {
            let path = root.join(dir).join(file);
            let committed = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("{}: {e}; run `make models`", path.display()));
            assert!(
                committed == fresh,
                "{} is out of date with the generator: run `make models` and commit",
                path.display()
            );
        }
    }
}
