//! Reading a motion from a liftsim `plan.json`, a CSV file or an OpenSim `.mot`/`.sto` file.
//!
//! The file kind follows the extension (`.json`, `.csv`, `.mot`, `.sto`). Every defect is an
//! [`Error::BadFile`] that names the file and says how to fix it.
//!
//! - **plan.json**: the frames' `t` and `q` (radians), read with [`crate::plan::read`].
//! - **CSV**: a header row, then one row per sample, separated by commas (or tabs or
//!   semicolons, whichever the header uses); lines starting with `#` are comments. One column is
//!   the time in seconds (`time`, `t`, `t_s` or `time_s`); joint columns are named as in
//!   [`super::columns`]. Each joint column declares its unit by a `_deg`/`_rad` suffix, or
//!   `--units` gives the unit of the columns without one; a column with neither is refused.
//!   Other columns are ignored (a note lists them).
//! - **OpenSim storage**: header lines up to `endheader`, then the column labels (`time` and
//!   coordinates) and the rows. The header's `inDegrees=yes|no` gives the unit; without it
//!   (old SIMM headers), `--units` must.

use std::path::Path;

use crate::body::{JointId, JOINT_COUNT};
use crate::compare::columns::{
    coordinate_name, is_time_column, parse_column, AngleColumn, AngleUnit, ColumnKind, Coordinate,
    OpenSimModel, Side,
};
use crate::compare::motion::{JointSeries, Motion, MotionKind};
use crate::error::{Error, Result};
use crate::plan::read::read_plan;

/// What the user declared for files that do not say it themselves.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// Unit of joint columns that declare none (no `_deg`/`_rad` suffix, no `inDegrees`).
    pub units: Option<AngleUnit>,
    /// The OpenSim model family of OpenSim-named columns; needed for `knee_angle_*`.
    pub opensim_model: Option<OpenSimModel>,
}

impl ReadOptions {
    /// The options of the command-line flags `--units` (`deg` | `rad`) and `--opensim-model`
    /// (`gait2392` | `rajagopal`); an unknown value is bad input naming its flag.
    pub fn from_flags(units: Option<&str>, opensim_model: Option<&str>) -> Result<ReadOptions> {
        Ok(ReadOptions {
            units: units
                .map(|u| {
                    AngleUnit::parse(u)
                        .ok_or_else(|| Error::out_of_range("--units", u, "give deg or rad"))
                })
                .transpose()?,
            opensim_model: opensim_model
                .map(|m| {
                    OpenSimModel::parse(m).ok_or_else(|| {
                        Error::out_of_range("--opensim-model", m, "give gait2392 or rajagopal")
                    })
                })
                .transpose()?,
        })
    }
}

/// Reads a motion from `path`; the kind follows the extension.
pub fn read_motion(path: &Path, options: &ReadOptions) -> Result<Motion> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "json" => motion_from_plan(path),
        "csv" | "mot" | "sto" => {
            let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
            if ext == "csv" {
                parse_csv(&text, path, options)
            } else {
                parse_storage(&text, path, options)
            }
        }
        _ => Err(Error::BadFile {
            path: path.to_path_buf(),
            message: "unknown file kind: give a liftsim plan (.json), a CSV file (.csv) or an \
                      OpenSim storage file (.mot or .sto)"
                .into(),
        }),
    }
}

/// The planned angles of a `plan.json`.
pub fn motion_from_plan(path: &Path) -> Result<Motion> {
    let plan = read_plan(path)?;
    let time_s = plan.frames.iter().map(|f| f.t).collect();
    let joints = JointId::ALL.map(|j| {
        Some(JointSeries {
            values_rad: plan.frames.iter().map(|f| f.q[j.index()]).collect(),
            origin: "planned q [rad]".into(),
        })
    });
    Motion::new(path, MotionKind::Plan, time_s, joints, Vec::new())
}

fn bad(path: &Path, message: String) -> Error {
    Error::BadFile {
        path: path.to_path_buf(),
        message,
    }
}

/// The numbers of a CSV or OpenSim storage file before its columns are interpreted: the column
/// labels and the rows, each with its line in the file (for messages that point at a cell).
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// What kind of file.
    pub kind: MotionKind,
    /// Column labels, as the header gives them.
    pub labels: Vec<String>,
    /// The header's line in the file (1-based).
    pub header_line: usize,
    /// The rows, one value per label.
    pub rows: Vec<Vec<f64>>,
    /// Each row's line in the file (1-based).
    pub lines: Vec<usize>,
    /// The unit a storage header's `inDegrees` gives, if any.
    pub file_unit: Option<AngleUnit>,
}

impl Table {
    /// The table without the columns at `indices` (labels and values).
    pub fn without_columns(&self, indices: &[usize]) -> Table {
        let keep = |i: &usize| !indices.contains(i);
        let pick = |v: &[f64]| -> Vec<f64> {
            v.iter()
                .enumerate()
                .filter(|(i, _)| keep(i))
                .map(|(_, x)| *x)
                .collect()
        };
        Table {
            labels: self
                .labels
                .iter()
                .enumerate()
                .filter(|(i, _)| keep(i))
                .map(|(_, l)| l.clone())
                .collect(),
            rows: self.rows.iter().map(|r| pick(r)).collect(),
            ..self.clone()
        }
    }
}

/// Reads the table of a `.csv`, `.mot` or `.sto` file (the kind follows the extension).
pub fn read_table(path: &Path) -> Result<Table> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    match ext.as_str() {
        "csv" => parse_csv_table(&text, path),
        "mot" | "sto" => parse_storage_table(&text, path),
        _ => Err(bad(
            path,
            "not a table: give a CSV file (.csv) or an OpenSim storage file (.mot or .sto)".into(),
        )),
    }
}

/// Parses CSV text (see the module documentation); `path` names the file in messages.
pub fn parse_csv(text: &str, path: &Path, options: &ReadOptions) -> Result<Motion> {
    motion_from_table(&parse_csv_table(text, path)?, path, options)
}

/// The table of CSV text (see the module documentation); `path` names the file in messages.
pub fn parse_csv_table(text: &str, path: &Path) -> Result<Table> {
    let mut lines = text
        .trim_start_matches('\u{feff}')
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (h, header) = lines.next().ok_or_else(|| {
        bad(
            path,
            "the file is empty: expected a header row (time and joint columns) and data rows"
                .into(),
        )
    })?;
    let sep = [',', '\t', ';']
        .into_iter()
        .find(|c| header.contains(*c))
        .unwrap_or(',');
    let labels: Vec<String> = header.split(sep).map(|s| s.trim().to_string()).collect();
    let (mut rows, mut numbers) = (Vec::new(), Vec::new());
    for (n, line) in lines {
        rows.push(parse_row(
            line.split(sep),
            labels.len(),
            n + 1,
            h + 1,
            path,
        )?);
        numbers.push(n + 1);
    }
    Ok(Table {
        kind: MotionKind::Csv,
        labels,
        header_line: h + 1,
        rows,
        lines: numbers,
        file_unit: None,
    })
}

/// Parses OpenSim storage text (see the module documentation); `path` names the file.
pub fn parse_storage(text: &str, path: &Path, options: &ReadOptions) -> Result<Motion> {
    motion_from_table(&parse_storage_table(text, path)?, path, options)
}

/// The table of OpenSim storage text (see the module documentation); `path` names the file.
pub fn parse_storage_table(text: &str, path: &Path) -> Result<Table> {
    if text.trim().is_empty() {
        return Err(bad(path, "the file is empty".into()));
    }
    let mut lines = text.trim_start_matches('\u{feff}').lines().enumerate();
    let mut in_degrees = None;
    let mut ended = false;
    let mut last = 0;
    for (n, line) in lines.by_ref() {
        last = n + 1;
        let l = line.trim();
        if l.eq_ignore_ascii_case("endheader") {
            ended = true;
            break;
        }
        if let Some((k, v)) = l.split_once('=') {
            if k.trim().eq_ignore_ascii_case("indegrees") {
                in_degrees = Some(match v.trim().to_ascii_lowercase().as_str() {
                    "yes" | "true" => AngleUnit::Degrees,
                    "no" | "false" => AngleUnit::Radians,
                    other => {
                        let column = line.find('=').map_or(1, |i| i + 2);
                        return Err(bad(
                            path,
                            format!(
                                "line {}, column {column}: inDegrees={other} is neither yes nor no",
                                n + 1
                            ),
                        ));
                    }
                });
            }
        }
    }
    if !ended {
        return Err(bad(
            path,
            format!(
                "no `endheader` line (the file ends at line {last}): an OpenSim storage file \
                 has header lines, `endheader`, then the column labels and the rows"
            ),
        ));
    }
    let mut body = lines.filter(|(_, l)| !l.trim().is_empty());
    let (h, header) = body.next().ok_or_else(|| {
        bad(
            path,
            format!("no column labels after `endheader` (line {last})"),
        )
    })?;
    let labels: Vec<String> = if header.contains('\t') {
        header.split('\t').map(|s| s.trim().to_string()).collect()
    } else {
        header.split_whitespace().map(str::to_string).collect()
    };
    let (mut rows, mut numbers) = (Vec::new(), Vec::new());
    for (n, line) in body {
        rows.push(parse_row(
            line.split_whitespace(),
            labels.len(),
            n + 1,
            h + 1,
            path,
        )?);
        numbers.push(n + 1);
    }
    Ok(Table {
        kind: MotionKind::Storage,
        labels,
        header_line: h + 1,
        rows,
        lines: numbers,
        file_unit: in_degrees,
    })
}

fn parse_row<'a>(
    cells: impl Iterator<Item = &'a str>,
    expected: usize,
    line: usize,
    header_line: usize,
    path: &Path,
) -> Result<Vec<f64>> {
    let cells: Vec<&str> = cells.map(str::trim).collect();
    if cells.len() != expected {
        let (column, what) = if cells.len() < expected {
            (cells.len() + 1, "a value is missing")
        } else {
            (expected + 1, "a value is one too many")
        };
        return Err(bad(
            path,
            format!(
                "line {line}, column {column}: {what}: the line has {} values, the header \
                 (line {header_line}) names {expected} columns",
                cells.len()
            ),
        ));
    }
    cells
        .iter()
        .enumerate()
        .map(|(i, c)| match c.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(bad(
                path,
                format!(
                    "line {line}, column {}: `{c}` is not a finite number",
                    i + 1
                ),
            )),
        })
        .collect()
}

/// A joint angle column found in the header, with its resolved unit.
#[derive(Clone, Copy)]
struct Found {
    index: usize,
    column: AngleColumn,
    unit: AngleUnit,
}

/// The motion of a table: its time column and joint angle columns (see the module
/// documentation); `path` names the file in messages.
pub fn motion_from_table(table: &Table, path: &Path, options: &ReadOptions) -> Result<Motion> {
    let (kind, labels, rows, file_unit) = (table.kind, &table.labels, &table.rows, table.file_unit);
    let times: Vec<usize> = (0..labels.len())
        .filter(|&i| is_time_column(&labels[i]))
        .collect();
    let time_col = match times.as_slice() {
        [i] => *i,
        [] => {
            return Err(bad(
                path,
                format!(
                    "line {}: no time column: name one column `time` (or `t`, `t_s`, `time_s`), \
                     in seconds; the columns are {}",
                    table.header_line,
                    labels.join(", ")
                ),
            ))
        }
        _ => {
            return Err(bad(
                path,
                format!(
                    "more than one time column ({}): keep one",
                    times
                        .iter()
                        .map(|&i| labels[i].as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ))
        }
    };
    if rows.is_empty() {
        return Err(bad(path, "no data rows after the header".into()));
    }
    for k in 1..rows.len() {
        let (t, before) = (rows[k][time_col], rows[k - 1][time_col]);
        if t <= before {
            return Err(bad(
                path,
                format!(
                    "line {}, column {} (`{}`): time {t} s does not increase (line {} has {before} \
                     s); times must be strictly increasing",
                    table.lines[k],
                    time_col + 1,
                    labels[time_col],
                    table.lines[k - 1]
                ),
            ));
        }
    }
    let mut found = Vec::new();
    let mut ignored = Vec::new();
    for (i, label) in labels.iter().enumerate() {
        if i == time_col {
            continue;
        }
        let Some(column) = parse_column(label) else {
            ignored.push(label.as_str());
            continue;
        };
        let unit = match (column.unit, file_unit, options.units) {
            (Some(u), Some(f), _) if u != f => {
                return Err(bad(
                    path,
                    format!(
                        "line {}, column {}: column `{label}` says {} but the header says \
                         inDegrees={}: rename the column or fix the header",
                        table.header_line,
                        i + 1,
                        u.name(),
                        if f == AngleUnit::Degrees { "yes" } else { "no" }
                    ),
                ))
            }
            (Some(u), _, _) | (None, Some(u), _) | (None, None, Some(u)) => u,
            (None, None, None) => {
                let fix = if kind == MotionKind::Storage {
                    "the header has no inDegrees line: add inDegrees=yes or inDegrees=no, or \
                     pass --units deg|rad"
                        .to_string()
                } else {
                    format!("name it `{label}_deg` or `{label}_rad`, or pass --units deg|rad")
                };
                return Err(bad(
                    path,
                    format!(
                        "line {}, column {}: column `{label}` does not say its unit: {fix}",
                        table.header_line,
                        i + 1
                    ),
                ));
            }
        };
        found.push(Found {
            index: i,
            column,
            unit,
        });
    }
    let mut notes = Vec::new();
    if !ignored.is_empty() {
        let shown: Vec<&str> = ignored.iter().take(6).copied().collect();
        notes.push(format!(
            "{} column(s) that are no joint angle were ignored: {}{}",
            ignored.len(),
            shown.join(", "),
            if ignored.len() > shown.len() {
                ", ..."
            } else {
                ""
            }
        ));
    }
    let time_s: Vec<f64> = rows.iter().map(|r| r[time_col]).collect();
    let mut joints: [Option<JointSeries>; JOINT_COUNT] = Default::default();
    for j in JointId::ALL {
        joints[j.index()] = resolve_joint(j, &found, labels, rows, options, path, &mut notes)?;
    }
    Motion::new(path, kind, time_s, joints, notes)
}

/// The joint's angles from the columns found (its liftsim column, or its OpenSim coordinates
/// converted by the table of [`super::columns`]), or `None` when the file does not give the
/// joint; `notes` records the choices made (side, missing lumbar spine, ignored columns).
fn resolve_joint(
    j: JointId,
    found: &[Found],
    labels: &[String],
    rows: &[Vec<f64>],
    options: &ReadOptions,
    path: &Path,
    notes: &mut Vec<String>,
) -> Result<Option<JointSeries>> {
    let liftsim: Vec<&Found> = found
        .iter()
        .filter(|f| f.column.kind == ColumnKind::Liftsim(j))
        .collect();
    let opensim: Vec<(Coordinate, Side, &Found)> = found
        .iter()
        .filter_map(|f| match f.column.kind {
            ColumnKind::OpenSim(c, s) if c.joint() == j => Some((c, s, f)),
            _ => None,
        })
        .collect();
    let names = |fs: &[&Found]| {
        fs.iter()
            .map(|f| format!("`{}`", labels[f.index]))
            .collect::<Vec<_>>()
            .join(" and ")
    };
    let series = |terms: &[(&Found, f64)], origin: String| JointSeries {
        values_rad: rows
            .iter()
            .map(|r| {
                terms
                    .iter()
                    .map(|(f, s)| s * f.unit.to_radians(r[f.index]))
                    .sum()
            })
            .collect(),
        origin,
    };
    if liftsim.len() > 1 {
        return Err(bad(
            path,
            format!("{} both give the {j}: keep one", names(&liftsim)),
        ));
    }
    if let Some(f) = liftsim.first() {
        let primary: Vec<&Found> = opensim
            .iter()
            .filter(|(c, _, _)| *c != Coordinate::LumbarExtension)
            .map(|(_, _, f)| *f)
            .collect();
        if !primary.is_empty() {
            return Err(bad(
                path,
                format!(
                    "`{}` and {} both give the {j}: keep one",
                    labels[f.index],
                    names(&primary)
                ),
            ));
        }
        if opensim
            .iter()
            .any(|(c, _, _)| *c == Coordinate::LumbarExtension)
        {
            notes.push(format!(
                "lumbar_extension ignored: `{}` already gives liftsim's lumped hip",
                labels[f.index]
            ));
        }
        let origin = format!("{} [{}]", labels[f.index], f.unit.name());
        return Ok(Some(series(&[(f, 1.0)], origin)));
    }
    // OpenSim columns: the primary coordinate, right side preferred.
    let mut pick = |c: Coordinate| -> Result<Option<(&Found, Side)>> {
        let mut on_side: Vec<(Side, &Found)> = opensim
            .iter()
            .filter(|(cc, _, _)| *cc == c)
            .map(|(_, s, f)| (*s, *f))
            .collect();
        on_side.sort_by_key(|(s, _)| *s);
        for w in on_side.windows(2) {
            if w[0].0 == w[1].0 {
                return Err(bad(
                    path,
                    format!(
                        "`{}` and `{}` both give {}: keep one",
                        labels[w[0].1.index],
                        labels[w[1].1.index],
                        coordinate_name(c, w[0].0)
                    ),
                ));
            }
        }
        if on_side.len() > 1 {
            notes.push(format!(
                "{j}: {} used, {} ignored (the model is symmetric)",
                coordinate_name(c, on_side[0].0),
                coordinate_name(c, on_side[1].0)
            ));
        }
        Ok(on_side.first().map(|(s, f)| (*f, *s)))
    };
    let primary = match j {
        JointId::Ankle => Coordinate::AnkleAngle,
        JointId::Knee => Coordinate::KneeAngle,
        JointId::Hip => Coordinate::HipFlexion,
        JointId::Shoulder => Coordinate::ArmFlex,
        JointId::Elbow => Coordinate::ElbowFlex,
    };
    let lumbar = pick(Coordinate::LumbarExtension)?;
    let Some((f, side)) = pick(primary)? else {
        if let (JointId::Hip, Some((l, _))) = (j, lumbar) {
            notes.push(format!(
                "`{}` ignored: without hip_flexion_r (or _l) there is no hip angle",
                labels[l.index]
            ));
        }
        return Ok(None);
    };
    let name = coordinate_name(primary, side);
    let unit = f.unit.name();
    match j {
        JointId::Knee => {
            let model = options.opensim_model.ok_or_else(|| {
                bad(
                    path,
                    format!(
                        "`{}`: the knee's sign depends on the OpenSim model (flexion is \
                         negative in gait2392, gait2354 and Hamner 2010, positive in Rajagopal \
                         2015): pass --opensim-model gait2392|rajagopal",
                        labels[f.index]
                    ),
                )
            })?;
            let sign = model.knee_sign();
            let origin = format!(
                "{}{name} [{unit}] ({})",
                if sign < 0.0 { "-" } else { "" },
                model.name()
            );
            Ok(Some(series(&[(f, sign)], origin)))
        }
        JointId::Hip => match lumbar {
            Some((l, _)) => {
                let origin = if l.unit == f.unit {
                    format!("{name} - lumbar_extension [{unit}]")
                } else {
                    format!("{name} [{unit}] - lumbar_extension [{}]", l.unit.name())
                };
                Ok(Some(series(&[(f, 1.0), (l, -1.0)], origin)))
            }
            None => {
                notes.push(format!(
                    "hip = {name} alone: no lumbar_extension column, so the trunk's flexion on \
                     the pelvis (part of liftsim's lumped hip) is missing"
                ));
                Ok(Some(series(&[(f, 1.0)], format!("{name} [{unit}]"))))
            }
        },
        _ => Ok(Some(series(&[(f, 1.0)], format!("{name} [{unit}]")))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: &str = "test.csv";

    fn csv(text: &str, options: &ReadOptions) -> Result<Motion> {
        parse_csv(text, Path::new(P), options)
    }

    fn msg(r: Result<Motion>) -> String {
        r.unwrap_err().to_string()
    }

    #[test]
    fn csv_units_by_suffix_or_option() {
        let m = csv(
            "time,knee_deg,hip_rad,note\n0,90,0.5,1\n1,0,0.25,2\n",
            &ReadOptions::default(),
        )
        .unwrap();
        assert_eq!(m.time_s, vec![0.0, 1.0]);
        let k = m.joint(JointId::Knee).unwrap();
        assert!((k.values_rad[0] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(m.joint(JointId::Hip).unwrap().values_rad, vec![0.5, 0.25]);
        assert!(m.joint(JointId::Ankle).is_none());
        assert!(m.notes[0].contains("note"), "{:?}", m.notes);
        let e = msg(csv("t_s,knee\n0,1\n1,2\n", &ReadOptions::default()));
        assert!(e.contains("knee_deg") && e.contains("--units"), "{e}");
        let deg = ReadOptions {
            units: Some(AngleUnit::Degrees),
            ..Default::default()
        };
        let m = csv(
            "\u{feff}# comment\r\nt_s;knee\r\n\r\n0;180\r\n1;0\r\n",
            &deg,
        )
        .unwrap();
        assert!(
            (m.joint(JointId::Knee).unwrap().values_rad[0] - std::f64::consts::PI).abs() < 1e-15
        );
    }

    #[test]
    fn csv_defects_name_the_problem() {
        let o = ReadOptions {
            units: Some(AngleUnit::Radians),
            ..Default::default()
        };
        for (text, expect) in [
            ("", "empty"),
            ("knee\n1\n2\n", "no time column"),
            ("time,knee\n", "no data rows"),
            ("time,knee\n0,1\n", "at least 2"),
            ("time,knee\n0,1\n0,2\n", "does not increase"),
            ("time,knee\n0,1\n1,x\n", "not a finite number"),
            ("time,knee\n0,1\n1\n", "has 1 values"),
            ("time,frame\n0,1\n1,2\n", "no joint angle column"),
            ("time,knee,knee_deg\n0,1,1\n1,2,2\n", "keep one"),
            ("time,t,knee\n0,0,1\n1,1,2\n", "more than one time column"),
            ("time,knee,knee_angle_r\n0,1,1\n1,2,2\n", "keep one"),
        ] {
            let e = msg(csv(text, &o));
            assert!(e.contains(expect), "{text:?}: {e}");
            assert!(e.starts_with(P), "{e}");
        }
    }

    #[test]
    fn storage_in_degrees_and_opensim_signs() {
        let text = "Coordinates\nversion=1\ninDegrees=yes\nendheader\n\
                    time\thip_flexion_r\tlumbar_extension\tknee_angle_r\tknee_angle_l\tankle_angle_r\tarm_flex_l\telbow_flex_r\tpelvis_tilt\n\
                    0.5\t30\t-10\t-60\t-50\t5\t20\t90\t3\n\
                    0.6\t40\t-20\t-70\t-55\t6\t25\t80\t4\n";
        let g = ReadOptions {
            opensim_model: Some(OpenSimModel::Gait2392),
            ..Default::default()
        };
        let m = parse_storage(text, Path::new("x.mot"), &g).unwrap();
        let deg = |j: JointId| -> Vec<f64> {
            m.joint(j)
                .unwrap()
                .values_rad
                .iter()
                .map(|v| (v.to_degrees() * 1e9).round() / 1e9)
                .collect()
        };
        assert_eq!(deg(JointId::Hip), vec![40.0, 60.0]);
        assert_eq!(deg(JointId::Knee), vec![60.0, 70.0]);
        assert_eq!(deg(JointId::Ankle), vec![5.0, 6.0]);
        assert_eq!(deg(JointId::Shoulder), vec![20.0, 25.0]);
        assert_eq!(deg(JointId::Elbow), vec![90.0, 80.0]);
        assert!(m.notes.iter().any(|n| n.contains("knee_angle_l ignored")));
        assert_eq!(
            m.joint(JointId::Knee).unwrap().origin,
            "-knee_angle_r [deg] (gait2392)"
        );
        let r = ReadOptions {
            opensim_model: Some(OpenSimModel::Rajagopal),
            ..Default::default()
        };
        let m = parse_storage(text, Path::new("x.mot"), &r).unwrap();
        assert!((m.joint(JointId::Knee).unwrap().values_rad[0].to_degrees() + 60.0).abs() < 1e-9);
        let e = parse_storage(text, Path::new("x.mot"), &ReadOptions::default()).unwrap_err();
        assert!(e.to_string().contains("--opensim-model"), "{e}");
    }

    #[test]
    fn storage_units_come_from_the_header_or_the_option() {
        let rad = "Moco\ninDegrees=no\nendheader\ntime /jointset/knee_r/knee_angle_r/value /jointset/knee_r/knee_angle_r/speed\n0 0.5 1\n1 0.25 1\n";
        let r = ReadOptions {
            opensim_model: Some(OpenSimModel::Rajagopal),
            ..Default::default()
        };
        let m = parse_storage(rad, Path::new("s.sto"), &r).unwrap();
        assert_eq!(m.joint(JointId::Knee).unwrap().values_rad, vec![0.5, 0.25]);
        let simm = "first trial\nnRows=2\nendheader\ntime\tknee\n0\t10\n1\t20\n";
        let e = parse_storage(simm, Path::new("s.mot"), &ReadOptions::default()).unwrap_err();
        assert!(e.to_string().contains("inDegrees"), "{e}");
        let d = ReadOptions {
            units: Some(AngleUnit::Degrees),
            ..Default::default()
        };
        let m = parse_storage(simm, Path::new("s.mot"), &d).unwrap();
        assert!((m.joint(JointId::Knee).unwrap().values_rad[1] - 20f64.to_radians()).abs() < 1e-15);
        for (text, expect) in [
            ("a\nb\n", "endheader"),
            (
                "inDegrees=maybe\nendheader\ntime\tknee\n",
                "neither yes nor no",
            ),
            ("inDegrees=yes\nendheader\n", "no column labels"),
            (
                "inDegrees=yes\nendheader\ntime\tknee_rad\n0\t1\n1\t2\n",
                "says rad",
            ),
        ] {
            let e = parse_storage(text, Path::new("s.sto"), &d).unwrap_err();
            assert!(e.to_string().contains(expect), "{text:?}: {e}");
        }
    }
}
