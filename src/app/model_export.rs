//! `liftsim model`: write the URDF, MJCF and/or OpenSim model of a subject (and a task's container and
//! workstation) into a folder.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::export::{to_mjcf, to_osim, to_urdf, MjcfOptions, Scene};
use crate::output::write_atomic;

/// Which formats to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelFormat {
    /// URDF only.
    Urdf,
    /// MJCF only.
    Mjcf,
    /// URDF and MJCF.
    Both,
    /// OpenSim 4 (`.osim`) only.
    Osim,
    /// URDF, MJCF and OpenSim.
    All,
}

impl ModelFormat {
    /// Parses `urdf`, `mjcf`, `both` (URDF and MJCF), `osim` or `all`.
    pub fn parse(s: &str) -> Result<ModelFormat> {
        match s {
            "urdf" => Ok(ModelFormat::Urdf),
            "mjcf" => Ok(ModelFormat::Mjcf),
            "both" => Ok(ModelFormat::Both),
            "osim" => Ok(ModelFormat::Osim),
            "all" => Ok(ModelFormat::All),
            other => Err(Error::out_of_range(
                "--format",
                other,
                "use urdf, mjcf, both (urdf and mjcf), osim or all",
            )),
        }
    }
}

/// File name of the URDF inside an output folder.
pub const URDF_FILE: &str = "liftsim.urdf";
/// File name of the MJCF inside an output folder.
pub const MJCF_FILE: &str = "liftsim.xml";
/// File name of the OpenSim model inside an output folder.
pub const OSIM_FILE: &str = "liftsim.osim";

/// Writes the requested formats of `scene` into `dir`; returns the paths written.
pub fn write_models(scene: &Scene, format: ModelFormat, dir: &Path) -> Result<Vec<PathBuf>> {
    // Generate everything first, so that an export error writes nothing.
    let mut files: Vec<(PathBuf, String)> = Vec::new();
    use ModelFormat::*;
    if matches!(format, Urdf | Both | All) {
        files.push((dir.join(URDF_FILE), to_urdf(scene)?));
    }
    if matches!(format, Mjcf | Both | All) {
        files.push((dir.join(MJCF_FILE), to_mjcf(scene, &MjcfOptions::default())));
    }
    if matches!(format, Osim | All) {
        files.push((dir.join(OSIM_FILE), to_osim(scene)));
    }
    for (p, text) in &files {
        write_atomic(p, text.as_bytes())?;
    }
    Ok(files.into_iter().map(|(p, _)| p).collect())
}
