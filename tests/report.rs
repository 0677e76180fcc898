//! `liftsim report` on the default task: the page is self-contained and holds every figure and
//! table, and headless Chromium (Debian's `chromium`; `.ci/run` installs it when missing)
//! renders it without console errors into a screenshot that is not blank.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use liftsim::app::demo::default_task;
use liftsim::app::report::run_report;
use liftsim::body::JointId;
use liftsim::plan::files::write_plan;
use liftsim::plan::planner::{plan_task, PlanOptions};
use liftsim::plan::read::read_plan;

fn chromium() -> PathBuf {
    let path = std::env::var_os("PATH").unwrap_or_default();
    for name in ["chromium", "chromium-browser"] {
        for dir in std::env::split_paths(&path) {
            let p = dir.join(name);
            if p.is_file() {
                return p;
            }
        }
    }
    panic!(
        "this test needs headless Chromium to render the report, and `chromium` is not on PATH: \
         install Debian's package with `apt-get install -y chromium` (.ci/run installs it when \
         it is missing)"
    );
}

/// Runs headless Chromium on `url` with `args` (own profile folder, a time limit); returns
/// (stdout, stderr).
fn run_chromium(url: &str, args: &[&str], work: &Path) -> (String, String) {
    let profile = work.join(format!("profile-{}", args.len()));
    let mut child = Command::new(chromium())
        .args([
            "--headless=new",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--no-first-run",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .arg(url)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start chromium");
    // Drain both pipes on threads so a full pipe cannot stall Chromium.
    let mut out = child.stdout.take().expect("stdout");
    let mut err = child.stderr.take().expect("stderr");
    let t_out = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = std::io::Read::read_to_string(&mut out, &mut s);
        s
    });
    let t_err = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = std::io::Read::read_to_string(&mut err, &mut s);
        s
    });
    let started = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait for chromium") {
            break s;
        }
        if started.elapsed() > Duration::from_secs(180) {
            let _ = child.kill();
            panic!("chromium did not finish within 180 s on {url}");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let (o, e) = (t_out.join().unwrap(), t_err.join().unwrap());
    assert!(
        status.success(),
        "chromium failed ({status}) on {url}:\n{e}"
    );
    (o, e)
}

/// Console messages Chromium logged (the page has no script: any message is an error, e.g. a
/// resource that failed to load).
fn console_messages(stderr: &str) -> Vec<&str> {
    stderr
        .lines()
        .filter(|l| l.contains(":CONSOLE") || l.contains("Uncaught"))
        .collect()
}

/// Takes a screenshot of `url` at `width` x `height` px (no console message while it renders)
/// and returns its pixels as RGB triples.
fn screenshot_rgb(url: &str, width: u32, height: u32, work: &Path) -> Vec<[u8; 3]> {
    let shot = work.join(format!("shot-{width}x{height}.png"));
    let (_, err) = run_chromium(
        url,
        &[
            &format!("--screenshot={}", shot.display()),
            &format!("--window-size={width},{height}"),
        ],
        work,
    );
    assert!(
        console_messages(&err).is_empty(),
        "console: {:?}",
        console_messages(&err)
    );
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&shot).expect("the screenshot was written"),
    ));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (width, height));
    let channels = info.color_type.samples();
    assert!(channels >= 3, "{:?}", info.color_type);
    buf[..info.buffer_size()]
        .chunks(channels)
        .map(|p| [p[0], p[1], p[2]])
        .collect()
}

fn expected_ids() -> Vec<String> {
    let mut ids: Vec<String> = [
        "task",
        "subject-table",
        "task-table",
        "plan",
        // The default plan's limits are held between its frames as well as at them.
        "between-frames",
        "filmstrip",
        "animation",
        "balance",
        "container-path",
        "check-table",
        "check-joints",
        "niosh-table",
        "niosh-verdict",
        "back",
        "back-peak",
        "back-compression",
    ]
    .map(String::from)
    .to_vec();
    for j in JointId::ALL {
        for f in ["angle", "torque", "utilisation"] {
            ids.push(format!("{f}-{}", j.name()));
        }
    }
    ids
}

#[test]
fn report_of_the_default_task_renders_in_chromium() {
    let work = std::env::temp_dir().join(format!("liftsim-report-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    let plan_dir = work.join("plan");
    let task = default_task().unwrap();
    let plan = plan_task(&task, &PlanOptions::default()).unwrap();
    assert!(plan.is_solved(), "{}", plan.status);
    write_plan(&plan, &plan_dir).unwrap();
    let plan_json = plan_dir.join("plan.json");

    // Without a simulation beside the plan the page says so, and still has the plan's figures.
    let bare = work.join("bare");
    let out = run_report(&plan_json, false, &bare).unwrap();
    assert!(
        out.ends_with(&format!("Report: {}\n", bare.join("report.html").display())),
        "{out}"
    );
    let page = std::fs::read_to_string(bare.join("report.html")).unwrap();
    assert!(page.contains(r#"id="no-simulation""#) && page.contains(r#"id="no-check""#));
    assert!(page.contains(r#"id="filmstrip""#) && page.contains(r#"id="angle-hip""#));
    assert!(!page.contains("realized (MuJoCo)"));
    // A planned lift has no measured ground reaction: no such section.
    assert!(!page.contains(r#"id="ground-reaction""#));

    // With --check: simulated and checked, realized curves and the check table.
    let dir = work.join("report");
    let out = run_report(&plan_json, true, &dir).unwrap();
    let report = dir.join("report.html");
    assert!(
        out.ends_with(&format!("Report: {}\n", report.display())),
        "{out}"
    );
    assert!(plan_dir.join("check.json").is_file() && plan_dir.join("sim.csv").is_file());
    let page = std::fs::read_to_string(&report).unwrap();

    // Self-contained: no script, no external resource (the only URL is the SVG namespace).
    assert!(!page.contains("<script"));
    assert!(!page.contains("src=") && !page.contains("href=") && !page.contains("@import"));
    let urls = page.matches("http").count();
    assert_eq!(urls, page.matches("http://www.w3.org/2000/svg").count());
    for id in expected_ids() {
        assert!(
            page.contains(&format!(r#"id="{id}""#)),
            "the page has no #{id}"
        );
    }
    assert!(!page.contains(r#"id="no-simulation""#));
    // One planned and one realized angle curve per joint.
    for j in JointId::ALL {
        let id = format!(r#"id="angle-{}""#, j.name());
        let start = page.find(&id).unwrap();
        let chart = &page[start..start + page[start..].find("</svg>").unwrap()];
        assert_eq!(chart.matches(r#"data-series="planned""#).count(), 1, "{id}");
        assert_eq!(
            chart.matches(r#"data-series="realized (MuJoCo)""#).count(),
            1,
            "{id}"
        );
    }
    // The filmstrip's eight frames and the NIOSH result.
    let film = &page[page.find(r#"id="filmstrip""#).unwrap()..];
    let film = &film[..film.find("</svg>").unwrap()];
    assert_eq!(film.matches(r#"class="frame""#).count(), 8);
    assert!(page.contains("RWL [kg]") && page.contains("LI = load / RWL"));
    assert!(page.contains("tracking.rms") && page.contains("balance.support_margin"));
    // What plan.json says of the plan's limits between its frames, the page says too.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&plan_json).unwrap()).unwrap();
    let words = json
        .pointer("/between_frames/words")
        .and_then(|w| w.as_str())
        .expect("the default plan's limits were held between its frames");
    assert!(
        words.contains("holds every limit between its frames too"),
        "between frames: {words}"
    );
    assert!(
        page.contains(r#"id="between-frames""#)
            && page.contains(&liftsim::export::xml::escape(words))
    );

    // The low back: the peak compression and when, as plan.json has it, and its chart with
    // both of NIOSH's limits.
    let back = liftsim::back::BackSummary::of(plan.frames.iter().map(|f| (f.t_s, f.back)));
    let peak_text = format!(
        "Peak compression <b>{:.0} N at t = {:.2} s</b>",
        back.peak_compression_n, back.peak_compression_t_s
    );
    assert!(page.contains(&peak_text), "{peak_text}");
    let chart = &page[page.find(r#"id="back-compression""#).unwrap()..];
    let chart = &chart[..chart.find("</svg>").unwrap()];
    for label in ["NIOSH action limit 3,400 N", "NIOSH upper limit 6,400 N"] {
        assert!(chart.contains(label), "{label}");
    }

    let url = format!("file://{}", report.display());
    // The DOM Chromium built holds every figure.
    let (dom, err) = run_chromium(&url, &["--dump-dom"], &work);
    for id in expected_ids() {
        assert!(
            dom.contains(&format!(r#"id="{id}""#)),
            "Chromium's DOM has no #{id}"
        );
    }
    assert!(dom.matches("<polyline").count() >= 3 * 5 + 2);
    assert!(
        console_messages(&err).is_empty(),
        "console: {:?}",
        console_messages(&err)
    );

    // The screenshot is not blank: many non-white pixels, and the planned blue among them.
    let px = screenshot_rgb(&url, 1200, 3000, &work);
    let (mut non_white, mut blue) = (0usize, 0usize);
    let mut sum = 0.0;
    let mut sum2 = 0.0;
    for p in &px {
        let (r, g, b) = (p[0] as i32, p[1] as i32, p[2] as i32);
        if r < 235 || g < 235 || b < 235 {
            non_white += 1;
        }
        // #1f5fbf, the planned curves and the body.
        if (r - 0x1f).abs() < 40 && (g - 0x5f).abs() < 40 && (b - 0xbf).abs() < 40 {
            blue += 1;
        }
        let l = (r + g + b) as f64 / 3.0;
        sum += l;
        sum2 += l * l;
    }
    let count = px.len() as f64;
    let variance = sum2 / count - (sum / count).powi(2);
    assert!(
        non_white as f64 > 0.03 * count,
        "only {non_white} non-white pixels of {count}"
    );
    assert!(blue > 5000, "only {blue} pixels of the planned blue");
    assert!(variance > 100.0, "luminance variance {variance}");

    // The animation file is a valid standalone SVG document with its SMIL animations.
    let anim = dir.join("animation.svg");
    let text = std::fs::read_to_string(&anim).unwrap();
    assert!(text.starts_with("<?xml") && text.contains("<animate "));
    let (dom, err) = run_chromium(
        &format!("file://{}", anim.display()),
        &["--dump-dom"],
        &work,
    );
    assert!(
        !dom.contains("parsererror"),
        "animation.svg is not well-formed XML:\n{dom}"
    );
    assert!(dom.contains(r#"id="animation""#));
    assert!(
        console_messages(&err).is_empty(),
        "console: {:?}",
        console_messages(&err)
    );
    let _ = std::fs::remove_dir_all(&work);
}

/// A plan with a measured ground reaction (here its own inverse dynamics' reaction, 8 % heavier
/// and read with a given 0.1 s plate offset): the page shows the measured and the model's
/// vertical force and centre of pressure, and states the offset. No browser needed.
#[test]
fn report_of_a_plan_with_a_measured_ground_reaction_shows_it() {
    use liftsim::check::ground_reaction::model_ground_reaction;
    use liftsim::import::forces::{GroundReactionFrame, GroundReactionRecord};

    let work = std::env::temp_dir().join(format!("liftsim-report-grf-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    let plan_dir = work.join("plan");
    let plan = plan_task(&default_task().unwrap(), &PlanOptions::default()).unwrap();
    write_plan(&plan, &plan_dir).unwrap();
    let plan_json = plan_dir.join("plan.json");
    let input = read_plan(&plan_json).unwrap();
    let model = liftsim::plan::limits::task_model(&input.task).unwrap();
    let record = GroundReactionRecord {
        source: "trial_grf.mot".into(),
        plates: vec!["ground_force_".into(), "1_ground_force_".into()],
        plate_sample_hz: Some(100.0),
        time_offset_s: 0.1,
        offset_source: "given".into(),
        correlation: Some(0.97),
        offset_search_s: None,
        filter_hz: Some(6.0),
        notes: vec!["a note of the import".into()],
        frames: model_ground_reaction(&input, &model)
            .iter()
            .map(|m| GroundReactionFrame {
                t: m.t,
                force_n: [1.08 * m.force_n[0], 1.08 * m.force_n[1]],
                cop_x_m: Some(m.cop_x_m + 0.01),
                moment_y_nm: 1.08 * m.moment_y_nm,
            })
            .collect(),
        trunk_com_fit: None,
    };
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&plan_json).unwrap()).unwrap();
    json["import"] = serde_json::json!({ "ground_reaction": record });
    std::fs::write(&plan_json, json.to_string()).unwrap();

    let out = work.join("report");
    run_report(&plan_json, false, &out).unwrap();
    let page = std::fs::read_to_string(out.join("report.html")).unwrap();
    for id in [
        "ground-reaction",
        "ground-reaction-offset",
        "ground-reaction-residuals",
        "ground-reaction-force",
        "ground-reaction-cop",
    ] {
        assert!(page.contains(&format!(r#"id="{id}""#)), "no #{id}");
    }
    for id in ["ground-reaction-force", "ground-reaction-cop"] {
        let start = page.find(&format!(r#"id="{id}""#)).unwrap();
        let chart = &page[start..start + page[start..].find("</svg>").unwrap()];
        for series in [
            "measured (force plate)",
            "model (inverse dynamics of the plan)",
        ] {
            let tag = format!(r#"data-series="{series}""#);
            assert_eq!(chart.matches(&tag).count(), 1, "{id}: {series}");
        }
    }
    let offset = &page[page.find(r#"id="ground-reaction-offset""#).unwrap()..];
    let offset = &offset[..offset.find("</p>").unwrap()];
    assert!(
        offset.contains("+100.0 ms") && offset.contains("given"),
        "{offset}"
    );
    assert!(
        offset.contains("2 plates, summed") && offset.contains("6 Hz"),
        "{offset}"
    );
    // 8 % heavier everywhere: the vertical residual's largest is 8 % of the measured peak
    // over 1.08, 7.4 %.
    assert!(page.contains("(7.4 %)"), "the residual figures");
    assert!(page.contains("a note of the import"));
    let _ = std::fs::remove_dir_all(&work);
}

/// The page of a lift with a step (data/tasks/step/floor_to_shoulder.toml, checked for the
/// report): Chromium builds it with its sections and the whole lift in the room, logs nothing,
/// and its screenshot is not blank.
#[test]
fn report_of_a_lift_with_a_step_renders_in_chromium() {
    use liftsim::app::step::run_step_report;
    use liftsim::plan::step::{plan_step, read_step_plan, write_step_plan};
    let work = std::env::temp_dir().join(format!("liftsim-step-report-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let task = liftsim::task::Task::from_file(&root.join("data/tasks/step/floor_to_shoulder.toml"))
        .unwrap();
    let plan = plan_step(&task, &PlanOptions::default()).unwrap();
    assert!(plan.is_solved(), "{:?}", plan.status_detail());
    let plan_dir = work.join("plan");
    write_step_plan(&plan, &plan_dir).unwrap();
    let file = read_step_plan(&plan_dir.join("plan.json"))
        .unwrap()
        .unwrap();
    let out_dir = work.join("report");
    let out = run_step_report(&file, true, &out_dir).unwrap();
    assert!(out.contains("check: PASS"), "{out}");
    let page = out_dir.join("report.html");
    let url = format!("file://{}", page.display());
    let (dom, err) = run_chromium(&url, &["--dump-dom"], &work);
    for id in [
        "step",
        "step-words",
        "step-lifts",
        "room",
        "filmstrip",
        "step-path",
        "step-check",
        "step-check-table",
    ] {
        assert!(
            dom.contains(&format!(r#"id="{id}""#)),
            "Chromium's DOM has no #{id}"
        );
    }
    // Both lifts checked and passed, and the step's own checks.
    assert_eq!(
        dom.matches(r#"<td class="pass">PASS</td>"#).count(),
        2 + 3,
        "{dom}"
    );
    assert!(
        console_messages(&err).is_empty(),
        "console: {:?}",
        console_messages(&err)
    );
    let px = screenshot_rgb(&url, 1200, 1400, &work);
    let non_white = px.iter().filter(|p| p.iter().any(|&c| c < 235)).count();
    let count = px.len();
    assert!(
        non_white * 33 > count,
        "only {non_white} non-white pixels of {count}"
    );
    let _ = std::fs::remove_dir_all(&work);
}
