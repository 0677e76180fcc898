//! What the command-line tool does, as library functions (the binary only parses arguments).

pub mod batch;
pub mod compare;
pub mod demo;
pub mod diagnosis_text;
pub mod import;
pub mod model_export;
pub mod niosh_report;
pub mod report;
pub mod simulate;
pub mod step;
pub mod subject_source;
pub mod summary;
pub mod sweep;
