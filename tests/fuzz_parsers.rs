//! Property test of the input parsers: task files (TOML and JSON), plan
//! files and tolerance files, mutated at random (truncated, bytes overwritten, numbers replaced
//! by extreme or non-finite values, lines dropped or repeated), must parse or fail with an
//! error, never panic; a task that parses must also validate or fail cleanly, and one that
//! validates must build its body model.
//!
//! `make test` runs 256 cases per parser; `make fuzz` runs them for a minute or more
//! (`LIFTSIM_FUZZ_CASES`, default 256).

use std::path::Path;

use liftsim::body::BodyModel;
use liftsim::check::Tolerances;
use liftsim::plan::read::parse_plan;
use liftsim::task::Task;
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("LIFTSIM_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}

fn default_task_toml() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("data/tasks/default.toml"))
        .unwrap()
}

fn default_task_json() -> String {
    let t = Task::from_str_with_format(&default_task_toml(), Path::new("t.toml")).unwrap();
    serde_json::to_string_pretty(&t).unwrap()
}

/// A small but valid plan.json (20 frames), made once.
fn plan_text() -> &'static str {
    static TEXT: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    TEXT.get_or_init(|| {
        let mut t = Task::from_str_with_format(&default_task_toml(), Path::new("t.toml")).unwrap();
        t.frames = 20;
        let plan = liftsim::plan::planner::plan_task(&t, &Default::default()).unwrap();
        serde_json::to_string(&liftsim::plan::files::plan_json(&plan).unwrap()).unwrap()
    })
}

/// One mutation of a text.
#[derive(Debug, Clone)]
enum Mutation {
    Truncate(usize),
    Overwrite(usize, String),
    Number(usize, &'static str),
    DropLine(usize),
    RepeatLine(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let numbers = prop::sample::select(vec![
        "nan",
        "inf",
        "-inf",
        "NaN",
        "1e308",
        "-1e308",
        "0",
        "-0.0",
        "-1",
        "1e-320",
        "\"x\"",
        "[]",
        "{}",
        "null",
        "true",
        "99999999999999999999",
    ]);
    prop_oneof![
        any::<usize>().prop_map(Mutation::Truncate),
        (any::<usize>(), "[ -~\n]{0,12}").prop_map(|(i, s)| Mutation::Overwrite(i, s)),
        (any::<usize>(), numbers).prop_map(|(i, n)| Mutation::Number(i, n)),
        any::<usize>().prop_map(Mutation::DropLine),
        any::<usize>().prop_map(Mutation::RepeatLine),
    ]
}

fn floor_char(s: &str, i: usize) -> usize {
    let mut i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn apply(text: &str, m: &Mutation) -> String {
    let n = text.len().max(1);
    match m {
        Mutation::Truncate(i) => text[..floor_char(text, i % n)].to_string(),
        Mutation::Overwrite(i, s) => {
            let a = floor_char(text, i % n);
            let b = floor_char(text, a + s.len());
            format!("{}{}{}", &text[..a], s, &text[b..])
        }
        Mutation::Number(i, with) => {
            // The k-th number literal of the text.
            let starts: Vec<usize> = text
                .char_indices()
                .filter(|(j, c)| {
                    c.is_ascii_digit()
                        && (*j == 0 || !text.as_bytes()[j - 1].is_ascii_alphanumeric())
                })
                .map(|(j, _)| j)
                .collect();
            if starts.is_empty() {
                return text.to_string();
            }
            let a = starts[i % starts.len()];
            let len = text[a..]
                .find(|c: char| !(c.is_ascii_digit() || ".eE+-".contains(c)))
                .unwrap_or(text.len() - a);
            format!("{}{}{}", &text[..a], with, &text[a + len..])
        }
        Mutation::DropLine(i) | Mutation::RepeatLine(i) => {
            let mut lines: Vec<&str> = text.lines().collect();
            if lines.is_empty() {
                return String::new();
            }
            let k = i % lines.len();
            if matches!(m, Mutation::DropLine(_)) {
                lines.remove(k);
            } else {
                lines.insert(k, lines[k]);
            }
            lines.join("\n")
        }
    }
}

fn mutated(text: &str, ms: &[Mutation]) -> String {
    ms.iter().fold(text.to_string(), |t, m| apply(&t, m))
}

fn check_task(text: &str, name: &str) {
    if let Ok(task) = Task::from_str_with_format(text, Path::new(name)) {
        if task.validate().is_ok() {
            BodyModel::new(&task.subject).expect("a validated subject builds its model");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn task_toml_never_panics(ms in prop::collection::vec(mutation(), 1..4)) {
        check_task(&mutated(&default_task_toml(), &ms), "task.toml");
    }

    #[test]
    fn task_json_never_panics(ms in prop::collection::vec(mutation(), 1..4)) {
        check_task(&mutated(&default_task_json(), &ms), "task.json");
    }

    #[test]
    fn plan_json_never_panics(ms in prop::collection::vec(mutation(), 1..4)) {
        let _ = parse_plan(&mutated(plan_text(), &ms), Path::new("plan.json"));
    }

    #[test]
    fn tolerance_files_never_panic(ms in prop::collection::vec(mutation(), 1..4)) {
        let text = "tracking_rms_deg = 1.0\nfeedback_share = 0.035\ncop_m = 0.03\nresting_window = 0.1\n";
        let _ = Tolerances::from_str_with_format(&mutated(text, &ms), Path::new("tol.toml"));
    }
}
