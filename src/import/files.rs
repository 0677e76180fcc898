//! An imported plan's files: `plan.json` as [`crate::plan::files::plan_json`] writes a plan,
//! with one field added, `import` ([`super::ImportRecord`]), then `plan.sto` and `plan.csv`
//! as for a plan; all written atomically.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::error::{Error, Result};
use crate::import::Imported;
use crate::output::write_files_atomic;
use crate::plan::files::{plan_csv, plan_json, plan_sto};

/// `plan.json` of an imported plan.
pub fn imported_plan_json(imported: &Imported) -> Result<Value> {
    let mut json = plan_json(&imported.plan)?;
    let record = serde_json::to_value(&imported.record)
        .map_err(|e| Error::Export(format!("import record: {e}")))?;
    if let Some(o) = json.as_object_mut() {
        o.insert("import".into(), record);
    }
    Ok(json)
}

/// Writes `plan.json`, `plan.sto` and `plan.csv` of `imported` into `dir`; returns their paths.
pub fn write_imported(imported: &Imported, dir: &Path) -> Result<Vec<PathBuf>> {
    let json = serde_json::to_string_pretty(&imported_plan_json(imported)?)
        .map_err(|e| Error::Export(format!("plan.json: {e}")))?;
    write_files_atomic(
        dir,
        &[
            ("plan.json", json),
            ("plan.sto", plan_sto(&imported.plan)),
            ("plan.csv", plan_csv(&imported.plan)),
        ],
    )
}
