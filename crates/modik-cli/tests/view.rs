//! `modik view` in a real browser: the page it writes is opened by headless
//! Chromium, which must draw every frame asked for without a script error,
//! and whose screenshots at two slider positions must differ where the
//! robot moved. Chromium is found at `$MODIK_CHROMIUM`, else
//! `/usr/bin/chromium`; without it the browser tests say so and pass
//! locally, and fail in CI (`CI=true`, as `.ci/run` sets it), where it must
//! be installed.

#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

const BIN: &str = env!("CARGO_BIN_EXE_modik");

/// The repository's root.
fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A fresh directory of its own (tests run in parallel).
fn fresh_dir(name: &str) -> PathBuf {
    static COUNT: AtomicUsize = AtomicUsize::new(0);
    let n = COUNT.fetch_add(1, Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("modik-view-{}-{n}-{name}", std::process::id()));
    if dir.exists() {
        std::fs::remove_dir_all(&dir).unwrap();
    }
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `modik ARGS` in `dir`; its stderr on failure.
fn view(dir: &Path, args: &[&str]) -> Result<(), String> {
    let output = Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    if output.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&output.stderr).into_owned())
    }
}

/// Runs `modik view ARGS -o NAME` in `dir` and returns the page's path.
fn write_page(dir: &Path, args: &[&str], name: &str) -> PathBuf {
    let mut all = vec!["view"];
    all.extend(args);
    all.extend(["-o", name]);
    view(dir, &all).unwrap();
    dir.join(name)
}

/// Headless Chromium, or `None` outside CI when it is not installed.
///
/// # Panics
/// In CI (`CI=true`) when it is not installed.
fn chromium() -> Option<PathBuf> {
    let path = std::env::var_os("MODIK_CHROMIUM")
        .map_or_else(|| PathBuf::from("/usr/bin/chromium"), PathBuf::from);
    if path.exists() {
        return Some(path);
    }
    let ci = std::env::var("CI").is_ok_and(|v| v == "true");
    assert!(
        !ci,
        "CI=true but {} is missing: .ci/run installs Debian's chromium (apt-get install -y chromium)",
        path.display()
    );
    eprintln!(
        "SKIPPED: no Chromium at {} (set MODIK_CHROMIUM, or apt-get install chromium); in CI this fails",
        path.display()
    );
    None
}

/// Runs headless Chromium once, with a fresh profile, on `page` at
/// `fragment` with the extra `flags`, and returns its standard output.
fn headless(chromium: &Path, page: &Path, fragment: &str, flags: &[&str]) -> String {
    let profile = fresh_dir("profile");
    let page = page.canonicalize().unwrap();
    let output = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--window-size=1000,600",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(flags)
        .arg(format!("file://{}#{fragment}", page.display()))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    std::fs::remove_dir_all(&profile).unwrap();
    String::from_utf8(output.stdout).unwrap()
}

/// The page's DOM after loading it at `fragment` (its script has run to
/// the end; virtual time lets any timers run too).
fn dump_dom(chromium: &Path, page: &Path, fragment: &str) -> String {
    headless(
        chromium,
        page,
        fragment,
        &["--virtual-time-budget=5000", "--dump-dom"],
    )
}

/// The value of `<body>`'s attribute `name` in a dumped DOM.
fn body_attribute<'a>(dom: &'a str, name: &str) -> Option<&'a str> {
    let start = dom.find("<body")?;
    let tag = &dom[start..start + dom[start..].find('>')?];
    let key = format!("{name}=\"");
    let from = tag.find(&key)? + key.len();
    Some(&tag[from..from + tag[from..].find('"')?])
}

/// Whether the page drew exactly `frames` with no script error, or what
/// went wrong.
fn check_drawn(dom: &str, frames: &str) -> Result<(), String> {
    let errors = body_attribute(dom, "data-errors");
    if errors != Some("0") {
        let shown = dom
            .find("<pre id=\"errors\">")
            .map_or("", |i| &dom[i..(i + 300).min(dom.len())]);
        return Err(format!("script errors: {errors:?} {shown}"));
    }
    match body_attribute(dom, "data-frames-drawn") {
        Some(drawn) if drawn == frames => Ok(()),
        other => Err(format!("frames drawn: {other:?}, asked for {frames}")),
    }
}

/// A screenshot of the page at `fragment`, decoded to RGB rows.
fn screenshot(chromium: &Path, page: &Path, fragment: &str, png: &Path) -> (u32, u32, Vec<u8>) {
    let target = format!("--screenshot={}", png.display());
    headless(
        chromium,
        page,
        fragment,
        &["--virtual-time-budget=5000", &target],
    );
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(png).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut pixels).unwrap();
    let channels = info.color_type.samples();
    let rgb = pixels[..info.buffer_size()]
        .chunks(channels)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    (info.width, info.height, rgb)
}

/// The number of slider positions of a page: its drawn samples.
fn slider_positions(page: &Path) -> usize {
    let text = std::fs::read_to_string(page).unwrap();
    let start = text.find("\"drawn\":[").unwrap() + "\"drawn\":[".len();
    let end = start + text[start..].find(']').unwrap();
    text[start..end].split(',').count()
}

/// Pixels of the 3-D view (the left 680 of 1000 columns, above the
/// controls) whose colour differs by more than anti-aliasing noise.
const CHANNEL_NOISE: u8 = 24;

fn differing_pixels(a: &(u32, u32, Vec<u8>), b: &(u32, u32, Vec<u8>)) -> usize {
    assert_eq!((a.0, a.1), (b.0, b.1), "screenshots of one size");
    let (width, height) = (a.0 as usize, a.1 as usize);
    let mut count = 0;
    for y in 0..height * 9 / 10 {
        for x in 0..width * 68 / 100 {
            let i = 3 * (y * width + x);
            let far = (0..3).any(|c| a.2[i + c].abs_diff(b.2[i + c]) > CHANNEL_NOISE);
            count += usize::from(far);
        }
    }
    count
}

/// Distinct colours in the 3-D view: a blank canvas has one.
fn colours(shot: &(u32, u32, Vec<u8>)) -> usize {
    let mut seen = std::collections::BTreeSet::new();
    for p in shot.2.chunks(3) {
        seen.insert([p[0] / 32, p[1] / 32, p[2] / 32]);
    }
    seen.len()
}

#[test]
fn the_page_draws_every_frame_in_a_browser_and_the_robot_moves() {
    let Some(chromium) = chromium() else { return };
    let dir = fresh_dir("simple");
    let page = write_page(&dir, &["--configuration", "1234"], "robot.html");
    let last = slider_positions(&page) - 1;
    let frames = format!("0,50,{last}");
    let dom = dump_dom(&chromium, &page, &format!("frames={frames}"));
    check_drawn(&dom, &frames).unwrap();
    let first = screenshot(&chromium, &page, "frames=0", &dir.join("first.png"));
    let end = screenshot(
        &chromium,
        &page,
        &format!("frames={last}"),
        &dir.join("last.png"),
    );
    // Not blank: the grid, path, tool path, links and joints.
    assert!(colours(&first) >= 6, "{} colours", colours(&first));
    // The robot moved between the two: at least a few hundred pixels of the
    // view differ (its links, joints and the tool path drawn so far).
    let moved = differing_pixels(&first, &end);
    assert!(moved > 500, "{moved} pixels differ");
}

#[test]
fn a_script_error_fails_the_check() {
    let Some(chromium) = chromium() else { return };
    let dir = fresh_dir("throw");
    let page = write_page(
        &dir,
        &["--configuration", "1234", "--points", "50"],
        "robot.html",
    );
    let text = std::fs::read_to_string(&page).unwrap();
    let at = "const data = JSON.parse(";
    assert!(text.contains(at));
    let broken = text.replacen(at, &format!("throw new Error(\"injected\");\n{at}"), 1);
    let broken_page = dir.join("broken.html");
    std::fs::write(&broken_page, broken).unwrap();
    let dom = dump_dom(&chromium, &broken_page, "frames=0");
    let failure = check_drawn(&dom, "0").unwrap_err();
    // The same page without the throw passes: the first test's check.
    assert!(failure.contains("injected"), "{failure}");
}

#[test]
fn arms_urdf_and_catalogs_with_offsets_open_in_a_browser() {
    let Some(chromium) = chromium() else { return };
    let dir = fresh_dir("inputs");
    let pool = repo().join("catalogs/pool-10.toml");
    let ur5 = repo().join("crates/modik-urdf/tests/ur5.urdf");
    let improv = repo().join("crates/modik-timor/tests/data/timor/IMPROV/modules.json");
    let improv_path = repo().join("crates/modik-cli/tests/data/improv-path.csv");
    let (pool, ur5) = (pool.to_str().unwrap(), ur5.to_str().unwrap());
    let (improv, improv_path) = (improv.to_str().unwrap(), improv_path.to_str().unwrap());
    let runs: [(&[&str], &str); 5] = [
        (&["--points", "400"], "arm.html"),
        (&[ur5, "--points", "200"], "ur5.html"),
        (
            &[
                improv,
                "--assembly",
                "1-21-4-21-5-23-101",
                "--path",
                improv_path,
                "--start",
                "-0.26,0.9,1.11,0.17,2.26,1.58",
            ],
            "improv.html",
        ),
        (
            &[pool, "--configuration", "5-6-9", "--curve", "circle"],
            "pool.html",
        ),
        (&["--configuration", "1-2-3"], "three.html"),
    ];
    for (args, name) in runs {
        let page = write_page(&dir, args, name);
        let frames = format!("0,{}", slider_positions(&page) - 1);
        let dom = dump_dom(&chromium, &page, &format!("frames={frames}"));
        check_drawn(&dom, &frames)
            .map_err(|e| format!("{args:?}: {e}"))
            .unwrap();
    }
}

#[test]
fn a_path_of_100000_samples_opens_in_under_two_seconds() {
    let Some(chromium) = chromium() else { return };
    let dir = fresh_dir("large");
    let args = ["--configuration", "1234", "--points", "100000"];
    let page = write_page(&dir, &args, "large.html");
    let bytes = std::fs::metadata(&page).unwrap().len();
    // The page draws at most 2000 samples: under 2 MB whatever the path.
    assert!(bytes < 2_000_000, "{bytes} bytes");
    let started = Instant::now();
    // No virtual time here: the page's own clock says when it was drawn.
    let dom = headless(&chromium, &page, "frames=0,1000", &["--dump-dom"]);
    let wall = started.elapsed();
    check_drawn(&dom, "0,1000").unwrap();
    let ready_ms: f64 = body_attribute(&dom, "data-ready-ms")
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        ready_ms < 2000.0,
        "drawn {ready_ms} ms after navigation ({wall:?} with the browser's start)"
    );
    assert!(
        dom.contains("Drawing 2000 of 100000 samples"),
        "the panel says it decimates"
    );
}

#[test]
fn bad_input_gets_one_line_naming_it_and_no_page() {
    let dir = fresh_dir("bad");
    std::fs::write(dir.join("p.csv"), "0,0,0\n0.1,0,0\n0.2,0,0\n").unwrap();
    let refused: [(&[&str], &str); 5] = [
        (
            &[
                "view",
                "missing.toml",
                "--configuration",
                "12",
                "-o",
                "x.html",
            ],
            "cannot read missing.toml",
        ),
        (
            &["view", "--configuration", "19", "-o", "x.html"],
            "--configuration 19",
        ),
        (
            &[
                "view",
                "--configuration",
                "12",
                "--path",
                "p.csv",
                "-o",
                "p.csv",
            ],
            "--out p.csv is the same file as --path p.csv",
        ),
        (
            &[
                "view",
                "--configuration",
                "12",
                "--start",
                "sideways",
                "-o",
                "x.html",
            ],
            "--start: 'sideways' is not a number",
        ),
        (&["view", "--points", "1", "-o", "x.html"], "--points"),
    ];
    for (args, needle) in refused {
        let message = view(&dir, args).unwrap_err();
        assert!(message.contains(needle), "{args:?}: {message}");
        assert_eq!(message.trim().lines().count(), 1, "{message}");
        assert!(!dir.join("x.html").exists());
    }
    assert_eq!(
        std::fs::read_to_string(dir.join("p.csv")).unwrap(),
        "0,0,0\n0.1,0,0\n0.2,0,0\n"
    );
    // Options of the other kind of input are a bad command line.
    let output = Command::new(BIN)
        .args([
            "view",
            "--configuration",
            "12",
            "--base",
            "b",
            "-o",
            "x.html",
        ])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
}

#[test]
fn rank_view_writes_the_best_configurations_page() {
    let dir = fresh_dir("rank");
    let args = ["--curve", "circle", "--points", "60"];
    let mut rank = vec![
        "rank",
        "-q",
        "--top",
        "3",
        "--json",
        "r.json",
        "--view",
        "best.html",
    ];
    rank.extend(args);
    view(&dir, &rank).unwrap();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("r.json")).unwrap()).unwrap();
    let label = json["results"][0]["label"].as_str().unwrap();
    let bare = label.trim_matches(|c| c == '(' || c == ')');
    let mut direct = vec!["--configuration", bare];
    direct.extend(args);
    let page = write_page(&dir, &direct, "direct.html");
    let best = std::fs::read_to_string(dir.join("best.html")).unwrap();
    assert!(best.contains(&format!("{label} of")), "{label}");
    assert_eq!(best, std::fs::read_to_string(page).unwrap());
}
