//! The command examples of README.md and docs/*.md, run as they are written, and the pages'
//! links.
//!
//! In a fenced `sh` block, every line that starts with `liftsim ` is a command (a line ending
//! in `\` goes on in the next). A page's commands run in order, in a scratch folder of the
//! page's own that mirrors the repository root (each of its entries linked, but not `out/` and
//! `target/`): the shipped files (`data/`, `models/`) resolve as from the root, and every output
//! (`out/...`) stays in the scratch folder. A command must exit with the code that its trailing
//! comment gives (`# exit 1`), 0 otherwise. A block right after the line
//! `<!-- docs-test: file NAME -->` is first written to NAME in the scratch folder, so that a
//! page can show a file and then use it. Besides commands, an `sh` block may hold only comments
//! and `make` or `cargo` lines, which are shown, not run: an example that must not run (it takes
//! long or needs other tools) goes in a `text` block.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The longest a single example may run before it is stopped and fails.
const TIMEOUT: Duration = Duration::from_secs(120);

/// The marker that names the file a page's next fenced block is written to.
const FILE_MARKER: &str = "<!-- docs-test: file ";

/// The subcommands that the README shows one runnable example of.
const SUBCOMMANDS: [&str; 11] = [
    "model", "plan", "simulate", "check", "niosh", "report", "compare", "import", "sweep", "batch",
    "demo",
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// README.md and every docs/*.md, in name order.
fn pages() -> Vec<PathBuf> {
    let mut docs: Vec<PathBuf> = fs::read_dir(root().join("docs"))
        .expect("docs/ exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    let mut all = vec![root().join("README.md")];
    all.extend(docs);
    all
}

/// One step of a page's examples.
#[derive(Debug)]
enum Step {
    /// Write `content` to `name` in the scratch folder.
    Write {
        line: usize,
        name: String,
        content: String,
    },
    /// Run `args` (after `liftsim`), expecting exit code `exit`.
    Run {
        line: usize,
        text: String,
        args: Vec<String>,
        exit: i32,
    },
}

/// The steps of one page, or the problems that keep its examples from being run.
fn parse_page(text: &str) -> Result<Vec<Step>, Vec<String>> {
    let mut steps = Vec::new();
    let mut errors = Vec::new();
    let lines: Vec<&str> = text.lines().collect();
    let mut pending_file: Option<(usize, String)> = None;
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i].trim();
        let n = i + 1;
        if let Some(rest) = line.strip_prefix(FILE_MARKER) {
            match rest.strip_suffix("-->") {
                Some(name) if !name.trim().is_empty() => {
                    pending_file = Some((n, name.trim().to_string()))
                }
                _ => errors.push(format!("{n}: a file marker reads `{FILE_MARKER}NAME -->`")),
            }
            i += 1;
            continue;
        }
        let Some(lang) = line.strip_prefix("```") else {
            if !line.is_empty() {
                if let Some((m, _)) = pending_file.take() {
                    errors.push(format!(
                        "{m}: a file marker must come right before a fenced block"
                    ));
                }
            }
            i += 1;
            continue;
        };
        let lang = lang.trim().to_string();
        let start = i + 1;
        let mut end = start;
        while end < lines.len() && lines[end].trim() != "```" {
            end += 1;
        }
        if end == lines.len() {
            errors.push(format!("{n}: the fenced block is not closed"));
            break;
        }
        let body = &lines[start..end];
        if let Some((_, name)) = pending_file.take() {
            let mut content = body.join("\n");
            content.push('\n');
            steps.push(Step::Write {
                line: n,
                name,
                content,
            });
        } else if lang == "sh" {
            parse_sh_block(body, start, &mut steps, &mut errors);
        }
        i = end + 1;
    }
    if let Some((m, _)) = pending_file {
        errors.push(format!("{m}: a file marker with no block after it"));
    }
    if errors.is_empty() {
        Ok(steps)
    } else {
        Err(errors)
    }
}

/// The commands of one `sh` block, whose first line is line `first + 1` of the page.
fn parse_sh_block(body: &[&str], first: usize, steps: &mut Vec<Step>, errors: &mut Vec<String>) {
    let mut k = 0;
    while k < body.len() {
        let n = first + k + 1;
        let mut logical = body[k].trim_end().to_string();
        while logical.ends_with('\\') && k + 1 < body.len() {
            logical.pop();
            k += 1;
            logical.push(' ');
            logical.push_str(body[k].trim());
        }
        k += 1;
        let trimmed = logical.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        if trimmed.starts_with("make ") || trimmed.starts_with("cargo ") {
            continue;
        }
        if !trimmed.starts_with("liftsim ") {
            errors.push(format!(
                "{n}: `{trimmed}` in an sh block is neither a liftsim command nor a comment: \
                 put it in a text block"
            ));
            continue;
        }
        let (command, comment) = split_comment(trimmed);
        let exit = match comment.and_then(|c| c.trim().strip_prefix("exit ")) {
            Some(code) => match code.split_whitespace().next().and_then(|c| c.parse().ok()) {
                Some(c) => c,
                None => {
                    errors.push(format!("{n}: `# exit` needs an exit code, e.g. `# exit 1`"));
                    continue;
                }
            },
            None => 0,
        };
        match split_words(command) {
            Ok(words) => steps.push(Step::Run {
                line: n,
                text: command.trim().to_string(),
                args: words[1..].to_vec(),
                exit,
            }),
            Err(e) => errors.push(format!("{n}: {e}")),
        }
    }
}

/// The command and its trailing comment (after ` #` outside quotes).
fn split_comment(line: &str) -> (&str, Option<&str>) {
    let mut quote: Option<char> = None;
    let mut prev = ' ';
    for (at, c) in line.char_indices() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if c == '\'' || c == '"' => quote = Some(c),
            None if c == '#' && prev.is_whitespace() => {
                return (&line[..at], Some(&line[at + 1..]))
            }
            None => {}
        }
        prev = c;
    }
    (line, None)
}

/// Words split at spaces, with '...' and "..." quoting; shell syntax beyond that is refused.
fn split_words(command: &str) -> Result<Vec<String>, String> {
    let mut words = Vec::new();
    let mut word = String::new();
    let mut in_word = false;
    let mut quote: Option<char> = None;
    for c in command.chars() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => word.push(c),
            None => match c {
                '\'' | '"' => {
                    quote = Some(c);
                    in_word = true;
                }
                c if c.is_whitespace() => {
                    if in_word {
                        words.push(std::mem::take(&mut word));
                        in_word = false;
                    }
                }
                '$' | '|' | '>' | '<' | ';' | '&' | '`' | '(' | ')' => {
                    return Err(format!(
                        "`{command}` uses shell syntax (`{c}`) the test does not run: put it in a \
                         text block"
                    ))
                }
                c => {
                    word.push(c);
                    in_word = true;
                }
            },
        }
    }
    if quote.is_some() {
        return Err(format!("`{command}` has an unclosed quote"));
    }
    if in_word {
        words.push(word);
    }
    Ok(words)
}

/// A word with one `*` in its last path component, expanded against the scratch folder.
fn expand_glob(word: &str, cwd: &Path) -> Result<Vec<String>, String> {
    if !word.contains('*') {
        return Ok(vec![word.to_string()]);
    }
    let (dir, pattern) = match word.rfind('/') {
        Some(at) => (&word[..at], &word[at + 1..]),
        None => ("", word),
    };
    let (prefix, suffix) = match pattern.split_once('*') {
        Some((p, s)) if !dir.contains('*') && !s.contains('*') => (p, s),
        _ => {
            return Err(format!(
                "`{word}`: only one `*`, in the last path component, is supported"
            ))
        }
    };
    let mut names: Vec<String> = fs::read_dir(cwd.join(dir))
        .map_err(|e| format!("`{word}`: {e}"))?
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| {
            n.len() >= prefix.len() + suffix.len() && n.starts_with(prefix) && n.ends_with(suffix)
        })
        .collect();
    names.sort();
    if names.is_empty() {
        return Err(format!("`{word}` matches nothing"));
    }
    Ok(names
        .into_iter()
        .map(|n| {
            if dir.is_empty() {
                n
            } else {
                format!("{dir}/{n}")
            }
        })
        .collect())
}

/// A fresh folder that mirrors the repository root, without `out/` and `target/`.
fn scratch(page: &Path) -> PathBuf {
    let stem = page.file_stem().unwrap().to_string_lossy();
    let dir = std::env::temp_dir().join(format!("liftsim-docs-{stem}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    for entry in fs::read_dir(root()).unwrap() {
        let entry = entry.unwrap();
        let name = entry.file_name();
        if name == "out" || name == "target" || name == ".git" {
            continue;
        }
        std::os::unix::fs::symlink(entry.path(), dir.join(&name)).unwrap();
    }
    dir
}

/// The last lines of a file, for a failure message.
fn tail(path: &Path) -> String {
    let text = fs::read_to_string(path).unwrap_or_default();
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(15)..].join("\n")
}

/// Runs one page's steps; returns how many commands ran and the failures.
fn run_page(page: &Path, steps: &[Step]) -> (usize, Vec<String>) {
    let name = page.strip_prefix(root()).unwrap().display().to_string();
    let cwd = scratch(page);
    let mut failures = Vec::new();
    let mut ran = 0;
    for (k, step) in steps.iter().enumerate() {
        match step {
            Step::Write {
                line,
                name: file,
                content,
            } => {
                let path = cwd.join(file);
                if path.symlink_metadata().is_ok() {
                    failures.push(format!(
                        "{name}:{line}: the file `{file}` would overwrite a repository file"
                    ));
                    break;
                }
                fs::create_dir_all(path.parent().unwrap()).unwrap();
                fs::write(&path, content).unwrap();
            }
            Step::Run {
                line,
                text,
                args,
                exit,
            } => {
                let mut expanded = Vec::new();
                for a in args {
                    match expand_glob(a, &cwd) {
                        Ok(words) => expanded.extend(words),
                        Err(e) => failures.push(format!("{name}:{line}: {e}")),
                    }
                }
                let out = cwd.join(format!(".step-{k}.stdout"));
                let err = cwd.join(format!(".step-{k}.stderr"));
                let start = Instant::now();
                let mut child = Command::new(env!("CARGO_BIN_EXE_liftsim"))
                    .args(&expanded)
                    .current_dir(&cwd)
                    .stdin(Stdio::null())
                    .stdout(fs::File::create(&out).unwrap())
                    .stderr(fs::File::create(&err).unwrap())
                    .spawn()
                    .unwrap();
                let status = loop {
                    if let Some(s) = child.try_wait().unwrap() {
                        break Some(s);
                    }
                    if start.elapsed() > TIMEOUT {
                        let _ = child.kill();
                        let _ = child.wait();
                        break None;
                    }
                    std::thread::sleep(Duration::from_millis(10));
                };
                ran += 1;
                let secs = start.elapsed().as_secs_f64();
                println!("{name}:{line}: {text} ({secs:.2} s)");
                match status.map(|s| s.code()) {
                    None => failures.push(format!(
                        "{name}:{line}: `{text}` ran longer than {} s: shorten it or show it in a text block",
                        TIMEOUT.as_secs()
                    )),
                    Some(code) if code == Some(*exit) => {}
                    Some(code) => failures.push(format!(
                        "{name}:{line}: `{text}` exited with {} where the page expects {exit}\n\
                         --- stdout (end)\n{}\n--- stderr (end)\n{}",
                        code.map_or("a signal".to_string(), |c| c.to_string()),
                        tail(&out),
                        tail(&err)
                    )),
                }
            }
        }
    }
    if failures.is_empty() {
        let _ = fs::remove_dir_all(&cwd);
    } else {
        failures.push(format!("{name}: its files are kept in {}", cwd.display()));
    }
    (ran, failures)
}

#[test]
fn every_example_command_of_the_readme_and_the_docs_runs_as_shown() {
    let mut failures = Vec::new();
    let mut total = 0;
    for page in pages() {
        let text = fs::read_to_string(&page).unwrap();
        let name = page.strip_prefix(root()).unwrap().display().to_string();
        match parse_page(&text) {
            Err(errors) => failures.extend(errors.into_iter().map(|e| format!("{name}:{e}"))),
            Ok(steps) => {
                let (ran, f) = run_page(&page, &steps);
                total += ran;
                failures.extend(f);
            }
        }
    }
    println!("{total} commands run");
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    assert!(
        total >= 40,
        "only {total} example commands found: is the parser broken?"
    );
}

#[test]
fn the_readme_shows_one_runnable_example_of_every_subcommand() {
    let text = fs::read_to_string(root().join("README.md")).unwrap();
    let shown: BTreeSet<String> = parse_page(&text)
        .expect("the README's examples parse")
        .iter()
        .filter_map(|s| match s {
            Step::Run { args, .. } => args.first().cloned(),
            Step::Write { .. } => None,
        })
        .collect();
    for sub in SUBCOMMANDS {
        assert!(
            shown.contains(sub),
            "the README has no runnable example of `liftsim {sub}`"
        );
    }
}

/// A heading's anchor as GitHub makes it: lower case, spaces to hyphens, punctuation dropped.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// The anchors of a page's headings (outside fenced blocks).
fn anchors(text: &str) -> BTreeSet<String> {
    let mut fenced = false;
    let mut set = BTreeSet::new();
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
        } else if !fenced && line.starts_with('#') {
            set.insert(slug(line.trim_start_matches('#')));
        }
    }
    set
}

/// The targets of a page's `[text](target)` links (outside fenced blocks), with line numbers.
fn links(text: &str) -> Vec<(usize, String)> {
    let mut fenced = false;
    let mut found = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        let mut rest = line;
        while let Some(at) = rest.find("](") {
            let after = &rest[at + 2..];
            match after.find(')') {
                Some(end) => {
                    found.push((i + 1, after[..end].to_string()));
                    rest = &after[end..];
                }
                None => break,
            }
        }
    }
    found
}

#[test]
fn every_link_of_the_readme_and_the_docs_leads_to_a_file_and_heading_that_exist() {
    let mut broken = Vec::new();
    for page in pages() {
        let text = fs::read_to_string(&page).unwrap();
        let name = page.strip_prefix(root()).unwrap().display().to_string();
        for (line, target) in links(&text) {
            if target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            let (file, anchor) = match target.split_once('#') {
                Some((f, a)) => (f, Some(a)),
                None => (target.as_str(), None),
            };
            let path = if file.is_empty() {
                page.clone()
            } else {
                page.parent().unwrap().join(file)
            };
            if !path.exists() {
                broken.push(format!(
                    "{name}:{line}: `{target}`: no file {}",
                    path.display()
                ));
                continue;
            }
            if let Some(anchor) = anchor {
                let target_text = fs::read_to_string(&path).unwrap_or_default();
                if !anchors(&target_text).contains(anchor) {
                    broken.push(format!(
                        "{name}:{line}: `{target}`: no heading with that anchor"
                    ));
                }
            }
        }
    }
    assert!(broken.is_empty(), "{}", broken.join("\n"));
}

#[test]
fn the_parser_finds_commands_exit_codes_files_and_refuses_what_it_cannot_run() {
    let page = "<!-- docs-test: file a.toml -->\n```toml\nx = 1\n```\n\n```sh\n# a comment\n\
                liftsim plan a.toml \\\n    -o out/a   # exit 1\nmake demo\n```\n\n```text\nliftsim batch big\n```\n";
    let steps = parse_page(page).unwrap();
    assert_eq!(steps.len(), 2, "{steps:?}");
    match &steps[0] {
        Step::Write { name, content, .. } => {
            assert_eq!((name.as_str(), content.as_str()), ("a.toml", "x = 1\n"))
        }
        s => panic!("{s:?}"),
    }
    match &steps[1] {
        Step::Run {
            args, exit, line, ..
        } => {
            assert_eq!(args, &["plan", "a.toml", "-o", "out/a"]);
            assert_eq!((*exit, *line), (1, 8));
        }
        s => panic!("{s:?}"),
    }
    for bad in [
        "```sh\nls out\n```\n",
        "```sh\nliftsim plan $TASK\n```\n",
        "```sh\nliftsim plan a > b\n```\n",
        "```sh\nliftsim plan a   # exit one\n```\n",
        "<!-- docs-test: file a.toml -->\ntext\n```toml\n```\n",
        "```sh\nliftsim plan a\n",
    ] {
        assert!(parse_page(bad).is_err(), "accepted: {bad}");
    }
}
