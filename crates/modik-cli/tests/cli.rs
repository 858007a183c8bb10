//! Drives the built `modik` binary as a user would.

#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use modik_mapping::{LimitPolicy, NamedCurve, StepSolver, TrackingMode};
use modik_modular::{Catalog, Format, JointStart, Placement};
use modik_path::{CurvedSinusoid, Path as TaskPath, Sampling};
use modik_search::{FollowMethod, SearchSettings, SortKey, search};
use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_modik");

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("modik-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn modik(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

fn stdout(output: &Output) -> String {
    String::from_utf8(output.stdout.clone()).unwrap()
}

fn stderr(output: &Output) -> String {
    String::from_utf8(output.stderr.clone()).unwrap()
}

#[track_caller]
fn assert_success(output: &Output) {
    assert!(
        output.status.success(),
        "exit {:?}, stderr: {}",
        output.status.code(),
        stderr(output)
    );
}

/// Runs a command that must fail on bad input: exit code 1, and one line
/// on stderr that contains every one of `needles`.
#[track_caller]
fn assert_bad_input(dir: &Path, args: &[&str], needles: &[&str]) {
    let output = modik(dir, args);
    assert_eq!(
        output.status.code(),
        Some(1),
        "{args:?}: {}",
        stderr(&output)
    );
    let message = stderr(&output);
    assert_eq!(
        message.lines().count(),
        1,
        "{args:?}: not one line: {message}"
    );
    assert!(message.starts_with("error: "), "{message}");
    for needle in needles {
        assert!(
            message.contains(needle),
            "{args:?}: `{needle}` missing from {message}"
        );
    }
}

#[test]
fn readme_walkthrough_works_as_written() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md")).unwrap();
    let start = readme.find("<!-- walkthrough:start -->").unwrap();
    let end = readme.find("<!-- walkthrough:end -->").unwrap();
    let block = &readme[start..end];
    let script = block
        .split_once("```sh\n")
        .and_then(|(_, rest)| rest.split_once("```"))
        .map(|(script, _)| script)
        .unwrap();
    let dir = scratch("walkthrough");
    let bin_dir = Path::new(BIN).parent().unwrap();
    let path_var = std::env::join_paths(std::iter::once(bin_dir.to_path_buf()).chain(
        std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default()),
    ))
    .unwrap();
    let output = Command::new("sh")
        .arg("-ec")
        .arg(script)
        .env("PATH", path_var)
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_success(&output);
    let printed = stdout(&output);
    // Step 4: a table of the best 5 of 64 configurations, feasibility
    // first: the first row follows the path.
    assert!(printed.contains("64 configurations"), "{printed}");
    assert!(
        printed.contains("on path.csv (7 points), by feasible"),
        "{printed}"
    );
    let first_row = printed
        .lines()
        .find(|line| line.trim_start().starts_with("1 "))
        .unwrap();
    assert!(first_row.contains(" yes "), "{first_row}");
    // Step 5: every configuration, by cost, every one verified.
    let document: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("ranking.json")).unwrap()).unwrap();
    assert_eq!(document["schema"], "modik-rank/4");
    assert_eq!(document["placement"], "absolute");
    assert_eq!(document["sort_by"], "cost");
    assert_eq!(document["tolerance_m"], 1e-6);
    let results = document["results"].as_array().unwrap();
    assert_eq!(results.len(), 64);
    assert!(results.iter().any(|r| r["label"] == "(1234)"));
    let costs: Vec<f64> = results
        .iter()
        .map(|r| r["verified"]["cost"].as_f64().unwrap())
        .collect();
    assert!(costs.is_sorted(), "{costs:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A Timor module database of the timor crate's test data.
fn timor_database(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../modik-timor/tests/data/timor")
        .join(name)
        .join("modules.json")
}

/// The max error of `track`'s summary line (`… mean error A m, max B m …`).
fn summary_max_m(summary: &str) -> f64 {
    summary
        .split("max ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .unwrap()
        .parse()
        .unwrap()
}

#[test]
fn a_timor_assembly_is_an_arm_that_tracks_its_own_path() {
    let dir = scratch("timor-track");
    let improv = timor_database("IMPROV");
    let db = modik_timor::Database::from_path(&improv).unwrap();
    let assembly = modik_timor::Assembly::parse(&db, "1-21-4-21-5-23-101").unwrap();
    let chain = assembly.chain(&db).unwrap();
    assert_eq!(chain.dof(), 6);
    // The committed path is the one its header says the assembly draws: a
    // straight joint motion from a start away from the singularities (all
    // joints at zero stretch the arm straight up), one of Timor's own
    // forward-kinematics cases. Written with 17 digits, it reads back to
    // the last bit of what the chain computes here, up to the round-off
    // of about thirty products (FK_ROUND_OFF_M).
    const FK_ROUND_OFF_M: f64 = 1e-15;
    let start = [-0.26, 0.9, 1.11, 0.17, 2.26, 1.58];
    let direction = [0.3, -0.2, 0.4, 0.1, -0.3, 0.2];
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/improv-path.csv");
    let path = TaskPath::read_csv_file(&file).unwrap();
    assert_eq!(path.point_count(), 51);
    for (k, point) in path.points().iter().enumerate() {
        let s = k as f64 / 50.0;
        let q: Vec<f64> = start
            .iter()
            .zip(direction)
            .map(|(a, d)| a + d * s)
            .collect();
        let p = chain.forward_kinematics(&q).translation.vector;
        assert!((p - point.coords).norm() <= FK_ROUND_OFF_M, "point {k}");
    }
    std::fs::copy(&file, dir.join("path.csv")).unwrap();
    let improv = improv.to_str().unwrap();
    for assembly in ["1-21-4-21-5-23-101", "1,21,4,21,5,23,101"] {
        let output = modik(
            &dir,
            &[
                "track",
                improv,
                "--assembly",
                assembly,
                "--path",
                "path.csv",
                "--start",
                "-0.26,0.9,1.11,0.17,2.26,1.58",
                "-o",
                "q.csv",
            ],
        );
        assert_success(&output);
        let summary = stderr(&output);
        assert!(
            summary.contains("assembly 1-21-4-21-5-23-101")
                && summary.contains("tracked 51 samples"),
            "{summary}"
        );
        // Newton's method reaches every sample to its 1e-9 m tolerance.
        assert!(summary_max_m(&summary) <= 1e-9, "{summary}");
    }
    // From its default start (every joint at zero, stretched straight up)
    // the arm cannot take Newton's first step; from a free start it
    // follows the path, from a start solution of its own.
    let arm = ["track", improv, "--assembly", "1-21-4-21-5-23-101"];
    let output = modik(&dir, &[&arm[..], &["--path", "path.csv"]].concat());
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    assert!(stderr(&output).contains("sample 0:"), "{}", stderr(&output));
    let output = modik(
        &dir,
        &[
            &arm[..],
            &["--path", "path.csv", "--start", "free", "-o", "q.csv"],
        ]
        .concat(),
    );
    assert_success(&output);
    let summary = stderr(&output);
    assert!(summary.contains("(free start: start "), "{summary}");
    assert!(summary_max_m(&summary) <= 1e-9, "{summary}");
    assert_bad_input(
        &dir,
        &[&arm[..], &["--path", "path.csv", "--start", "lower"]].concat(),
        &["--start: 'lower' is not a number (expected free or comma-separated"],
    );
    assert_bad_input(
        &dir,
        &["track", "--increments-from", "(1234)", "--start", "free"],
        &["--start free does not apply with --increments-from"],
    );
    let toml = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../catalogs/pool-10.toml");
    let toml = toml.to_str().unwrap();
    assert_bad_input(
        &dir,
        &["track", improv, "--path", "path.csv"],
        &["is a Timor module database", "--assembly"],
    );
    assert_bad_input(
        &dir,
        &[
            "track",
            improv,
            "--assembly",
            "1-21-9-101",
            "--path",
            "path.csv",
        ],
        &["modules.json", "no module '9'", "'1-21-9-101'"],
    );
    assert_bad_input(
        &dir,
        &[
            "track",
            improv,
            "--assembly",
            "1-101-21",
            "--path",
            "path.csv",
        ],
        &["modules.json"],
    );
    assert_bad_input(
        &dir,
        &["track", toml, "--assembly", "1-21", "--path", "path.csv"],
        &["--assembly", "Timor module database"],
    );
    assert_bad_input(
        &dir,
        &["track", "--assembly", "1-21", "--path", "path.csv"],
        &["--assembly", "Timor module database"],
    );
}

#[test]
fn default_rank_equals_the_library_ranking_and_its_json() {
    let dir = scratch("default");
    let output = modik(&dir, &["rank", "--json", "out.json"]);
    assert_success(&output);

    let path =
        TaskPath::from_curve(&CurvedSinusoid::paper(), &Sampling::Step { dt: 0.001 }).unwrap();
    let catalog = Catalog::simple_robot();
    let library = search(&catalog, &path, &SearchSettings::for_catalog(&catalog)).unwrap();
    assert_eq!(library.results.len(), 64);

    let document: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out.json")).unwrap()).unwrap();
    let expected: Value =
        serde_json::from_str(&serde_json::to_string(&library.results).unwrap()).unwrap();
    assert_eq!(document["results"], expected);
    assert_eq!(document["configurations"], 64);
    assert_eq!(document["path"]["points"], 1048);

    // The table lists the same configurations in the same order.
    let table = stdout(&output);
    let labels: Vec<&str> = table
        .lines()
        .skip(2)
        .map(|line| line.split_whitespace().nth(1).unwrap())
        .collect();
    let library_labels: Vec<&str> = library
        .results
        .iter()
        .map(|r| r.evaluation.label.as_str())
        .collect();
    assert_eq!(labels, library_labels);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn ranking_is_identical_on_one_and_two_threads() {
    let dir = scratch("threads");
    for threads in ["1", "2"] {
        let out = format!("rank-{threads}.json");
        let args = [
            "rank",
            "--curve",
            "planar-sinusoid",
            "--method",
            "simple-ik",
            "--threads",
            threads,
            "--json",
            &out,
        ];
        assert_success(&modik(&dir, &args));
    }
    let one = std::fs::read_to_string(dir.join("rank-1.json")).unwrap();
    let two = std::fs::read_to_string(dir.join("rank-2.json")).unwrap();
    assert_eq!(one, two);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn csv_output_has_one_row_per_configuration() {
    let dir = scratch("csv");
    let output = modik(
        &dir,
        &[
            "rank",
            "--top",
            "7",
            "--sort-by",
            "mean-error",
            "--dt",
            "0.01",
            "--csv",
            "r.csv",
        ],
    );
    assert_success(&output);
    let text = std::fs::read_to_string(dir.join("r.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with(
            "rank,label,method,cost,cost_actuation,cost_inertia,cost_error,mean_error_m,max_error_m"
        ),
        "{header}"
    );
    assert_eq!(lines.count(), 7);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn catalog_files_read_back_as_the_built_ins() {
    let dir = scratch("catalog");
    let listing = modik(&dir, &["catalog"]);
    assert_success(&listing);
    for name in ["simple-robot", "three-stage-robot", "arm"] {
        assert!(stdout(&listing).contains(name));
    }
    for (name, built_in) in [
        ("simple-robot", Catalog::simple_robot()),
        ("three-stage-robot", Catalog::three_stage_robot()),
    ] {
        let toml = modik(&dir, &["catalog", name]);
        assert_success(&toml);
        assert_eq!(Catalog::from_toml_str(&stdout(&toml)).unwrap(), built_in);
        let json = modik(&dir, &["catalog", name, "--format", "json"]);
        assert_success(&json);
        assert_eq!(Catalog::from_json_str(&stdout(&json)).unwrap(), built_in);
    }
    assert_success(&modik(&dir, &["catalog", "arm", "--out", "arm.toml"]));
    let arm =
        modik_mapping::chain_from_toml(&std::fs::read_to_string(dir.join("arm.toml")).unwrap());
    assert_eq!(arm.unwrap(), modik_mapping::paper_arm());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn track_writes_the_trajectory_with_diagnostics() {
    let dir = scratch("track");
    assert_success(&modik(
        &dir,
        &["catalog", "arm", "--format", "json", "--out", "arm.json"],
    ));
    let output = modik(
        &dir,
        &[
            "track",
            "arm.json",
            "--curve",
            "arm-sinusoid",
            "--points",
            "50",
            "--out",
            "q.csv",
        ],
    );
    assert_success(&output);
    let text = std::fs::read_to_string(dir.join("q.csv")).unwrap();
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_owned)
        .collect();
    for column in [
        "sample",
        "position_error_m",
        "condition_number",
        "t",
        "target_x_m",
        "q1_rad",
        "q6_rad",
    ] {
        assert!(
            header.iter().any(|h| h == column),
            "{column} missing from {header:?}"
        );
    }
    let error_column = header.iter().position(|h| h == "position_error_m").unwrap();
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 50);
    for row in &rows {
        // Newton stops below 1e-9 m at every sample.
        assert!(row[error_column].parse::<f64>().unwrap() < 1e-9, "{row:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_gives_one_line_naming_the_file_and_exit_code_1() {
    let dir = scratch("bad");
    let write = |name: &str, text: &str| std::fs::write(dir.join(name), text).unwrap();
    write("malformed.toml", "name = \"x\"\nmodules = [\n");
    write("malformed.json", "{\"modules\": [}");
    write("empty.toml", "name = \"empty\"\nmodules = []\n");
    write(
        "nan.toml",
        "[[modules]]\nlabel = \"1\"\nkind = \"prismatic\"\naxes = [[1.0, 0.0, 0.0]]\nmass_kg = nan\n",
    );
    write("one.csv", "x,y,z\n1,2,3\n");
    write("nan.csv", "x,y,z\n1,2,3\n1,nan,3\n");
    write("short.csv", "x,y\n1,2\n");
    write(
        "arm.toml",
        "[[elements]]\ntype = \"revolute\"\nname = \"q1\"\naxis = [0.0, 0.0, 0.0]\n",
    );
    write("arm.json", "[");

    assert_bad_input(
        &dir,
        &["rank", "missing.toml"],
        &["missing.toml", "cannot read"],
    );
    assert_bad_input(
        &dir,
        &["rank", "pool.yaml"],
        &["pool.yaml", "unknown catalog format"],
    );
    assert_bad_input(
        &dir,
        &["rank", "malformed.toml"],
        &["malformed.toml", "line 2", "unclosed array"],
    );
    assert_bad_input(
        &dir,
        &["rank", "malformed.json"],
        &["malformed.json", "line 1", "expected value"],
    );
    assert_bad_input(
        &dir,
        &["rank", "empty.toml"],
        &["empty.toml", "at least one module"],
    );
    assert_bad_input(
        &dir,
        &["rank", "nan.toml"],
        &["nan.toml", "mass_kg", "not finite"],
    );
    assert_bad_input(
        &dir,
        &["rank", "--path", "missing.csv"],
        &["missing.csv", "cannot read"],
    );
    assert_bad_input(
        &dir,
        &["rank", "--path", "one.csv"],
        &["one.csv", "at least 2 points, got 1"],
    );
    assert_bad_input(
        &dir,
        &["rank", "--path", "nan.csv"],
        &["nan.csv", "line 3", "\"nan\" is not a finite number"],
    );
    assert_bad_input(
        &dir,
        &["rank", "--path", "short.csv"],
        &["short.csv", "expected 3 fields"],
    );
    assert_bad_input(
        &dir,
        &["rank", "--points", "1"],
        &["--points", "at least 2 points, got 1"],
    );
    assert_bad_input(&dir, &["rank", "--dt", "-1"], &["--dt", "dt = -1"]);
    assert_bad_input(
        &dir,
        &["rank", "--weight-error", "-2"],
        &["weight `error`", "-2"],
    );
    assert_bad_input(
        &dir,
        &["rank", "--method", "planar"],
        &["curved-sinusoid", "not planar"],
    );
    assert_bad_input(
        &dir,
        &["rank", "--json", "no/such/dir/out.json"],
        &["no/such/dir/out.json"],
    );
    assert_bad_input(&dir, &["track", "arm.toml"], &["arm.toml", "axis"]);
    assert_bad_input(&dir, &["track", "arm.json"], &["arm.json", "json"]);
    assert_bad_input(
        &dir,
        &["track", "--start", "1,2"],
        &["2 values", "6 joints"],
    );
    assert!(!dir.join("no").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_bad_command_line_exits_with_2() {
    let dir = scratch("usage");
    let output = modik(&dir, &["rank", "--sort-by", "speed"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("unknown sort key 'speed'"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Every option that names a library choice lists the library's names in
/// `--help` and refuses another name with the library's message.
#[test]
fn choices_are_the_librarys_names() {
    let dir = scratch("choices");
    let listed = |command: &str, option: &str, names: &[&str]| {
        let help = stdout(&modik(&dir, &[command, "--help"]));
        let line = help
            .lines()
            .skip_while(|line| !line.contains(option))
            .find(|line| line.contains("possible values"))
            .unwrap_or_else(|| panic!("{command} {option}: no possible values in\n{help}"));
        assert!(
            line.contains(&format!("[possible values: {}]", names.join(", "))),
            "{command} {option}: {line}"
        );
        let output = modik(&dir, &[command, option, "nonsense"]);
        assert_eq!(output.status.code(), Some(2), "{command} {option}");
        let message = stderr(&output);
        assert!(
            message.contains("unknown") && message.contains("'nonsense'"),
            "{message}"
        );
        assert!(message.contains(names[names.len() - 1]), "{message}");
    };
    let methods: Vec<_> = FollowMethod::ALL.iter().map(FollowMethod::name).collect();
    let starts: Vec<_> = JointStart::ALL
        .iter()
        .filter_map(JointStart::name)
        .collect();
    listed("rank", "--method", &methods);
    listed("rank", "--placement", &Placement::ALL.map(Placement::name));
    listed("rank", "--start", &starts);
    listed("rank", "--sort-by", &SortKey::ALL.map(SortKey::name));
    listed("rank", "--curve", &NamedCurve::ALL.map(NamedCurve::name));
    listed(
        "track",
        "--mode",
        &TrackingMode::ALL.map(TrackingMode::name),
    );
    listed(
        "track",
        "--limits",
        &LimitPolicy::ALL.map(LimitPolicy::name),
    );
    listed("track", "--solver", &StepSolver::ALL.map(StepSolver::name));
    listed("catalog", "--format", &Format::ALL.map(Format::name));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn track_maps_a_configuration_s_increments_onto_the_arm() {
    let dir = scratch("pipeline");
    let output = modik(
        &dir,
        &[
            "track",
            "--increments-from",
            "(1234)",
            "--dt",
            "0.01",
            "-o",
            "arm.csv",
        ],
    );
    assert_success(&output);
    let text = std::fs::read_to_string(dir.join("arm.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(
        header.contains("angle_sum_error_rad") && header.contains("q6_rad"),
        "{header}"
    );
    assert_eq!(lines.count(), 105);
    assert!(
        stderr(&output).contains("(1234)'s tool path"),
        "{}",
        stderr(&output)
    );
    // Both errors are reported: the arm's against the configuration's tool
    // path, and the configuration's own against the path, in the CSV's
    // last column and the summary line. (1234) follows the arm sinusoid to
    // round-off; (14) has no joint for the path's third dimension and
    // misses it by about 25 cm, which the arm's error does not show.
    for (label, own_max_m) in [("(1234)", 0.0..1e-9), ("(14)", 0.2..0.3)] {
        let output = modik(
            &dir,
            &[
                "track",
                "--increments-from",
                label,
                "--dt",
                "0.01",
                "-o",
                "own.csv",
            ],
        );
        assert_success(&output);
        let text = std::fs::read_to_string(dir.join("own.csv")).unwrap();
        let header = text.lines().next().unwrap();
        assert!(header.ends_with(",configuration_error_m"), "{header}");
        let own: Vec<f64> = text
            .lines()
            .skip(1)
            .map(|line| line.rsplit(',').next().unwrap().parse().unwrap())
            .collect();
        assert_eq!(own.len(), 105);
        let max = own.iter().copied().fold(0.0, f64::max);
        let mean = own.iter().sum::<f64>() / own.len() as f64;
        assert!(own_max_m.contains(&max), "{label}: own max error {max} m");
        let summary = format!(
            "{label} itself follows arm-sinusoid at dt = 0.01 to mean {mean:.3e} m, max {max:.3e} m"
        );
        assert!(
            stderr(&output).contains(&summary),
            "{summary}\n{}",
            stderr(&output)
        );
    }
    // A configuration without the rotary module has no turns to map.
    let output = modik(
        &dir,
        &["track", "--increments-from", "(123)", "--dt", "0.01"],
    );
    assert!(!output.status.success());
    assert!(
        stderr(&output).contains("no rotary_zx module"),
        "{}",
        stderr(&output)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A reader that closes the pipe early (`modik rank | head -c 10`)
/// ends the program quietly with the status of SIGPIPE, not a panic.
#[test]
fn a_closed_stdout_ends_quietly_with_the_sigpipe_status() {
    use std::process::Stdio;
    let dir = scratch("closed-stdout");
    let mut child = Command::new(BIN)
        .args(["rank", "--points", "50"])
        .current_dir(&dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let output = child.wait_with_output().unwrap();
    assert_eq!(
        output.status.code(),
        Some(141),
        "stderr: {}",
        stderr(&output)
    );
    assert_eq!(stderr(&output), "");
}

/// A full disk behind `> /dev/full` is an error message, exit 1.
#[test]
fn a_full_stdout_is_an_error_message() {
    let dir = scratch("full-stdout");
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return; // No /dev/full on this system: nothing to test.
    };
    let output = Command::new(BIN)
        .args(["rank", "--points", "20"])
        .current_dir(&dir)
        .stdout(full)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1), "stderr: {}", stderr(&output));
    let message = stderr(&output);
    assert!(
        message.starts_with("error: cannot write to standard output"),
        "{message}"
    );
    assert_eq!(message.lines().count(), 1, "{message}");
}

/// A label longer than `format!`'s width limit (u16::MAX) is
/// printed in the table, not a panic.
#[test]
fn a_label_of_65534_characters_is_printed() {
    let dir = scratch("long-label");
    let catalog = stdout(&modik(&dir, &["catalog", "simple-robot"]));
    let long = "x".repeat(65_534);
    let catalog = catalog.replacen("label = \"1\"", &format!("label = \"{long}\""), 1);
    std::fs::write(dir.join("long.toml"), catalog).unwrap();
    let output = modik(&dir, &["rank", "long.toml", "--points", "20", "--top", "3"]);
    assert_success(&output);
    assert!(stdout(&output).contains(&long));
}

/// Finite range ends whose width overflows are refused at load,
/// naming the file, module and range (they used to panic in the split).
#[test]
fn a_range_too_wide_to_subtract_is_refused() {
    let dir = scratch("wide-range");
    let catalog = stdout(&modik(&dir, &["catalog", "three-stage-robot"]));
    let first = catalog.find("ranges = [[").unwrap();
    let end = first + catalog[first..].find('\n').unwrap();
    let catalog = format!(
        "{}ranges = [[-1e308, 1e308]]{}",
        &catalog[..first],
        &catalog[end..]
    );
    std::fs::write(dir.join("wide.toml"), catalog).unwrap();
    assert_bad_input(
        &dir,
        &["rank", "wide.toml", "--points", "20", "--start", "middle"],
        &["wide.toml", "ranges", "too wide"],
    );
}

/// An error's cause is printed once, not once in the message and
/// again as its source.
#[test]
fn a_missing_path_file_is_named_once_with_its_cause() {
    let dir = scratch("missing-path");
    for command in ["rank", "track"] {
        let output = modik(&dir, &[command, "--path", "missing.csv"]);
        assert_eq!(
            output.status.code(),
            Some(1),
            "{command}: {}",
            stderr(&output)
        );
        let message = stderr(&output);
        assert_eq!(
            message.matches("os error 2").count(),
            1,
            "{command}: {message}"
        );
        assert!(message.contains("missing.csv"), "{message}");
    }
}

/// An output that is an input (by identity, not by name) or two
/// outputs on one file are refused before any work, and the input survives.
#[test]
fn an_output_onto_an_input_or_another_output_is_refused() {
    let dir = scratch("clobber");
    let catalog = stdout(&modik(&dir, &["catalog", "simple-robot"]));
    std::fs::write(dir.join("pool.toml"), &catalog).unwrap();
    std::fs::write(dir.join("tp.csv"), "0,0,0\n1,0,0\n1,1,0\n").unwrap();
    let arm = stdout(&modik(&dir, &["catalog", "arm"]));
    std::fs::write(dir.join("arm.toml"), &arm).unwrap();
    for (args, needles) in [
        (
            vec!["rank", "pool.toml", "--json", "./pool.toml"],
            ["--json", "same file"],
        ),
        (
            vec!["rank", "pool.toml", "--path", "tp.csv", "--csv", "tp.csv"],
            ["--csv", "same file"],
        ),
        (
            vec![
                "rank", "--points", "20", "--json", "x.out", "--csv", "x.out",
            ],
            ["--csv", "--json"],
        ),
        (
            vec!["track", "arm.toml", "-o", "arm.toml"],
            ["--out", "same file"],
        ),
        (
            vec!["track", "--path", "tp.csv", "-o", "tp.csv"],
            ["--out", "same file"],
        ),
    ] {
        assert_bad_input(&dir, &args, &needles);
    }
    assert_eq!(
        std::fs::read_to_string(dir.join("pool.toml")).unwrap(),
        catalog
    );
    assert_eq!(std::fs::read_to_string(dir.join("arm.toml")).unwrap(), arm);
    assert_eq!(
        std::fs::read_to_string(dir.join("tp.csv")).unwrap(),
        "0,0,0\n1,0,0\n1,1,0\n"
    );
    assert!(!dir.join("x.out").exists());
}

/// A run interrupted by SIGINT, at whatever moment, leaves no
/// hidden temporary file behind (a 54 MB one was left before). The delays
/// span the computation and the write of a ~60 MB result.
#[test]
fn an_interrupted_run_leaves_no_temporary_file() {
    let dir = scratch("interrupted");
    // Each signal that ends a run, at times through the run and its write
    // (exit 128 + the signal's number).
    let signals = [
        ("INT", 2),
        ("TERM", 15),
        ("HUP", 1),
        ("QUIT", 3),
        ("USR1", 10),
        ("USR2", 12),
    ];
    for (k, delay_ms) in [200, 500, 700, 900, 1100, 1300].into_iter().enumerate() {
        let (signal, number) = signals[k % signals.len()];
        let mut child = Command::new(BIN)
            .args(["track", "--points", "150000", "-o", "big.csv"])
            .current_dir(&dir)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(delay_ms));
        let _ = Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status();
        let status = child.wait().unwrap();
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|name| name.ends_with(".tmp"))
            .collect();
        assert!(
            leftovers.is_empty(),
            "SIG{signal} after {delay_ms} ms ({status:?}): {leftovers:?}"
        );
        assert!(
            status.success() || status.code() == Some(128 + number),
            "SIG{signal} after {delay_ms} ms: {status:?}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--top 0` printed an empty table and exited 0; it is a bad
/// command line.
#[test]
fn top_zero_is_refused() {
    let dir = scratch("top-zero");
    let output = modik(&dir, &["rank", "--top", "0"]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    assert!(stderr(&output).contains("--top"), "{}", stderr(&output));
    assert_eq!(stdout(&output), "");
}

/// ESC and BEL in a catalog's name or labels reached the
/// terminal; they are printed escaped.
#[test]
fn control_characters_in_names_are_escaped_in_the_table() {
    let dir = scratch("control");
    let catalog = stdout(&modik(&dir, &["catalog", "simple-robot"]))
        .replacen(
            "name = \"simple robot (Fig. 2)\"",
            "name = \"bell\\u0007 \\u001b[31mred\"",
            1,
        )
        .replacen("label = \"1\"", "label = \"a\\u001b[2J\"", 1);
    std::fs::write(dir.join("control.toml"), catalog).unwrap();
    let output = modik(
        &dir,
        &["rank", "control.toml", "--points", "20", "--top", "5"],
    );
    assert_success(&output);
    let text = stdout(&output);
    assert!(
        !text.contains('\u{1b}') && !text.contains('\u{7}'),
        "{text:?}"
    );
    assert!(text.contains("bell\\u{7} \\u{1b}[31mred"), "{text}");
}

/// The rows of a `modik track` CSV: the header and the records.
fn track_rows(file: &Path) -> (Vec<String>, Vec<csv::StringRecord>) {
    let text = std::fs::read_to_string(file).unwrap();
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_owned)
        .collect();
    (header, reader.records().map(Result::unwrap).collect())
}

fn column(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap()
}

/// `track` reported joint limits and never enforced
/// them. An arm whose q3 is limited to 1.405 rad tracks the arm path with
/// q3 held at the limit by default; `--limits report` is the old behaviour
/// (q3 beyond its limit, flagged), `--limits reject` stops there.
#[test]
fn track_enforces_an_arms_limits_by_default() {
    let dir = scratch("limits");
    let arm = stdout(&modik(&dir, &["catalog", "arm"])).replacen(
        "name = \"q3\"",
        "name = \"q3\"\nlimits_rad = [-1.0, 1.405]",
        1,
    );
    std::fs::write(dir.join("arm.toml"), arm).unwrap();
    // The built-in arm's start on its path; a file's arm starts at 0.
    let start = modik_mapping::PAPER_ARM_Q_START
        .map(|q| q.to_string())
        .join(",");
    let path = [
        "--curve",
        "arm-sinusoid",
        "--dt",
        "0.001",
        "--start",
        &start,
    ];
    let run = |limits: Option<&str>, out: &str| {
        let mut args = vec!["track", "arm.toml", "-o", out];
        args.extend(path);
        if let Some(limits) = limits {
            args.extend(["--limits", limits]);
        }
        modik(&dir, &args)
    };
    assert_success(&run(None, "enforced.csv"));
    let (header, rows) = track_rows(&dir.join("enforced.csv"));
    let (q3, held, error) = (
        column(&header, "q3_rad"),
        column(&header, "joints_held"),
        column(&header, "position_error_m"),
    );
    assert!(rows.iter().all(|r| r[q3].parse::<f64>().unwrap() <= 1.405));
    assert!(rows.iter().any(|r| r[held] == *"1"));
    // The other five joints still reach every target to Newton's tolerance.
    assert!(rows.iter().all(|r| r[error].parse::<f64>().unwrap() < 1e-9));

    assert_success(&run(Some("report"), "reported.csv"));
    let (header, rows) = track_rows(&dir.join("reported.csv"));
    let q3 = column(&header, "q3_rad");
    assert!(rows.iter().any(|r| r[q3].parse::<f64>().unwrap() > 1.405));

    let output = run(Some("reject"), "rejected.csv");
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    let message = stderr(&output);
    assert!(message.contains("joint 2 ('q3')"), "{message}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A sample that fails discarded the samples before
/// it; they are written, the failure named, and the exit status is 1. A
/// slide limited to 0.5 m cannot reach x = 0.6 m (sample 6).
#[test]
fn a_failed_sample_keeps_the_samples_before_it() {
    let dir = scratch("partial");
    std::fs::write(
        dir.join("slides.toml"),
        r#"
[[elements]]
type = "prismatic"
name = "x"
axis = [1.0, 0.0, 0.0]
limits_m = [0.0, 0.5]

[[elements]]
type = "prismatic"
name = "y"
axis = [0.0, 1.0, 0.0]
"#,
    )
    .unwrap();
    let points: String = (0..=10)
        .map(|k| format!("{},0,0\n", 0.1 * f64::from(k)))
        .collect();
    std::fs::write(dir.join("line.csv"), points).unwrap();
    std::fs::write(dir.join("q.csv"), "old contents").unwrap();
    let output = modik(
        &dir,
        &["track", "slides.toml", "--path", "line.csv", "-o", "q.csv"],
    );
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    let message = stderr(&output);
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(
        message.contains("sample 6: with 'x' held at its limits")
            && message.contains("the 6 samples before it are written to q.csv"),
        "{message}"
    );
    let (header, rows) = track_rows(&dir.join("q.csv"));
    assert_eq!(rows.len(), 6);
    let x = column(&header, "x_m");
    assert_eq!(rows[5][x].parse::<f64>().unwrap(), 0.5);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `rank --points 100000000` tried to allocate 10.4 GB;
/// it is refused before the path is sampled, with the limit and why.
#[test]
fn a_ranking_too_large_for_memory_is_refused_before_it_starts() {
    let dir = scratch("too-many-points");
    assert_bad_input(
        &dir,
        &["rank", "--points", "100000000", "--threads", "2"],
        &[
            "--points: 100000000 points, more than the",
            "fit in 8 GiB on 2 threads",
        ],
    );
}

/// The table's columns were aligned by bytes, so a label
/// of wide or combining characters shifted its row; they are aligned by
/// display width (`模` takes two columns, `e` with a combining accent one).
#[test]
fn table_columns_align_by_display_width() {
    use unicode_width::UnicodeWidthStr as _;
    let dir = scratch("width");
    let catalog = stdout(&modik(&dir, &["catalog", "simple-robot"]))
        .replacen("label = \"1\"", "label = \"模\"", 1)
        .replacen("label = \"2\"", "label = \"e\\u0301\"", 1);
    std::fs::write(dir.join("wide.toml"), catalog).unwrap();
    let output = modik(&dir, &["rank", "wide.toml", "--points", "20"]);
    assert_success(&output);
    let text = stdout(&output);
    // The display width of every row up to its method, the third column.
    let widths: Vec<usize> = text
        .lines()
        .skip(2)
        .map(|line| {
            let end = line
                .find("simple-ik")
                .or_else(|| line.find("track"))
                .unwrap();
            line[..end].width()
        })
        .collect();
    assert!(text.contains("模") && text.contains("e\u{301}"), "{text}");
    assert!(
        widths.windows(2).all(|w| w[0] == w[1]),
        "{widths:?}\n{text}"
    );
}

/// `rank --shard I/N` parts joined by `modik merge` give the
/// ranking of one `rank`, byte for byte in the results of the table, the
/// JSON and the CSV, for N = 1, 2, 3 and 7, with the verification after the
/// merge.
#[test]
fn merged_shards_equal_one_rank_byte_for_byte() {
    let dir = scratch("shards");
    let pool = stdout(&modik(&dir, &["catalog", "simple-robot"]))
        + "
[[modules]]
label = \"5\"
kind = \"prismatic\"
axes = [[1.0, 0.0, 0.0]]
ranges = [[-1.0, 1.0]]
mass_kg = 5.0
end_effector_m = [0.1, 0.0, 0.0]
";
    std::fs::write(dir.join("pool.toml"), pool).unwrap();
    let common = [
        "pool.toml",
        "--points",
        "30",
        "--top",
        "50",
        "--verify",
        "5",
    ];
    let mut whole = vec!["rank"];
    whole.extend(common);
    whole.extend(["--json", "whole.json", "--csv", "whole.csv"]);
    let single = modik(&dir, &whole);
    assert_success(&single);
    let read = |name: &str| std::fs::read(dir.join(name)).unwrap();
    for count in [1, 2, 3, 7] {
        let mut parts = Vec::new();
        for index in 0..count {
            let shard = format!("{index}/{count}");
            let part = format!("part-{index}-of-{count}.json");
            let mut args = vec!["rank", "--shard", &shard, "--json", &part];
            args.extend(common);
            let output = modik(&dir, &args);
            assert_success(&output);
            assert!(stdout(&output).starts_with(&format!("shard {shard}: configurations ")));
            parts.push(part);
        }
        let mut args = vec!["merge", "--json", "merged.json", "--csv", "merged.csv"];
        args.extend(parts.iter().rev().map(String::as_str));
        let merged = modik(&dir, &args);
        assert_success(&merged);
        // The results, byte for byte; the header line's count of
        // evaluations depends on the split (each part prunes by its own
        // best).
        let rows = |output: &Output| {
            stdout(output)
                .lines()
                .skip(1)
                .collect::<Vec<_>>()
                .join("\n")
        };
        assert_eq!(rows(&merged), rows(&single), "{count} shards: table");
        let results = |name: &str| {
            let document: Value = serde_json::from_slice(&read(name)).unwrap();
            serde_json::to_string(&document["results"]).unwrap()
        };
        assert_eq!(
            results("merged.json"),
            results("whole.json"),
            "{count} shards: json"
        );
        assert!(
            read("merged.csv") == read("whole.csv"),
            "{count} shards: csv"
        );
    }
    // A missing part is refused, naming it.
    assert_bad_input(
        &dir,
        &["merge", "part-0-of-3.json", "part-2-of-3.json"],
        &["cannot merge: 2 of 3 shards given"],
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A pool of 12 modules (1.3e9 configurations) is refused at once
/// with its count and an estimate, unless the limit is raised.
#[test]
fn a_pool_of_12_is_refused_with_its_count_and_estimate() {
    let dir = scratch("pool-12");
    let catalog = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../catalogs/pool-12.toml");
    assert_bad_input(
        &dir,
        &["rank", catalog.to_str().unwrap()],
        &[
            "1302061344 configurations at about",
            "a second on",
            "more than the 100000000 configurations allowed",
            "--max-configurations 1302061344",
        ],
    );
}

/// `export` writes a configuration as URDF whose joints are named
/// as modik names them, and `--trajectory` its tracked joint values under
/// the same names; `track` reads the URDF back and follows the same path.
#[test]
fn export_writes_urdf_and_a_trajectory_that_track_reads_back() {
    let dir = scratch("export");
    let pool = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../catalogs/pool-10.toml");
    let pool = pool.to_str().unwrap();
    let output = modik(
        &dir,
        &[
            "export",
            pool,
            "--configuration",
            "1-2-3-9",
            "--urdf",
            "robot.urdf",
            "--trajectory",
            "q.csv",
            "--dt",
            "0.05",
        ],
    );
    assert_success(&output);
    let urdf = std::fs::read_to_string(dir.join("robot.urdf")).unwrap();
    for joint in ["1.d_x", "2.d_y", "3.d_z", "9.theta_y", "tool"] {
        assert!(
            urdf.contains(&format!("<joint name=\"{joint}\"")),
            "{joint}: {urdf}"
        );
    }
    let (header, rows) = track_rows(&dir.join("q.csv"));
    assert_eq!(
        header,
        ["sample", "1.d_x_m", "2.d_y_m", "3.d_z_m", "9.theta_y_rad"]
    );
    assert_eq!(rows.len(), 21);
    // The exported robot, read back, follows the path from the exported
    // trajectory's first joint values (Newton to 1 nm at every sample).
    let start: Vec<&str> = rows[0].iter().skip(1).collect();
    let start = format!("--start={}", start.join(","));
    let output = modik(
        &dir,
        &[
            "track",
            "robot.urdf",
            "--curve",
            "curved-sinusoid",
            "--dt",
            "0.05",
            &start,
            "-o",
            "t.csv",
            "-q",
        ],
    );
    assert_success(&output);
    let (header, tracked) = track_rows(&dir.join("t.csv"));
    assert_eq!(tracked.len(), 21);
    let error = column(&header, "position_error_m");
    assert!(
        tracked
            .iter()
            .all(|r| r[error].parse::<f64>().unwrap() < 1e-9)
    );
    assert_bad_input(
        &dir,
        &["export", pool, "--configuration", "1-Z", "--urdf", "x.urdf"],
        &["--configuration 1-Z", "Z"],
    );
    assert_bad_input(
        &dir,
        &["track", "--base", "a"],
        &["--base and --tip choose the chain of a .urdf arm"],
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A UR5 written from its DH table (modik-urdf's test fixture)
/// tracks the arm path; a mimic joint is refused naming it.
#[test]
fn a_ur5_urdf_tracks_the_arm_path() {
    let dir = scratch("ur5");
    let ur5 = Path::new(env!("CARGO_MANIFEST_DIR")).join("../modik-urdf/tests/ur5.urdf");
    std::fs::copy(&ur5, dir.join("ur5.urdf")).unwrap();
    let output = modik(
        &dir,
        &[
            "track",
            "ur5.urdf",
            "--start",
            "3.1416,-2.0,1.6,-1.2,-1.57,0",
            "-o",
            "q.csv",
            "-q",
        ],
    );
    assert_success(&output);
    let (header, rows) = track_rows(&dir.join("q.csv"));
    assert_eq!(rows.len(), 1048);
    let error = column(&header, "position_error_m");
    assert!(rows.iter().all(|r| r[error].parse::<f64>().unwrap() < 1e-9));
    assert!(header.contains(&"joint6_rad".to_owned()));
    let text = std::fs::read_to_string(&ur5).unwrap().replacen(
        "<axis xyz=\"0 0 1\"/>",
        "<axis xyz=\"0 0 1\"/><mimic joint=\"joint2\"/>",
        2,
    );
    std::fs::write(dir.join("mimic.urdf"), text).unwrap();
    assert_bad_input(
        &dir,
        &["track", "mimic.urdf"],
        &["mimic.urdf: joint 'joint1' mimics 'joint2'"],
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Whether `svg` has a text element (or a line of one) that is exactly
/// `text`: plotters writes each label on a line of its own.
fn has_text(svg: &str, text: &str) -> bool {
    svg.lines().any(|line| line.trim() == text)
}

/// `rank --plot` and `track --plot` draw SVG with every series
/// named in its legend, and lines for each.
#[test]
fn plots_draw_every_series() {
    let dir = scratch("plots");
    assert_success(&modik(
        &dir,
        &["rank", "--dt", "0.05", "-q", "--plot", "rank.svg"],
    ));
    let svg = std::fs::read_to_string(dir.join("rank.svg")).unwrap();
    for needle in [
        "best 20 by weighted cost terms",
        "actuation",
        "inertia",
        "path error",
        "x–y plane",
        "x–z plane",
        "path",
        "1 (123)",
        "2 (132)",
        "3 (213)",
    ] {
        assert!(has_text(&svg, needle), "rank.svg lacks {needle}");
    }
    assert!(svg.starts_with("<svg") && svg.contains("<rect"));
    // The path and three followed paths in each of two projections.
    assert!(svg.matches("<polyline").count() >= 8);
    assert_success(&modik(
        &dir,
        &[
            "track",
            "--dt",
            "0.01",
            "-q",
            "-o",
            "q.csv",
            "--plot",
            "track.svg",
        ],
    ));
    let svg = std::fs::read_to_string(dir.join("track.svg")).unwrap();
    for needle in [
        "arm-sinusoid at dt = 0.01 with built-in arm",
        "tracked",
        "error per sample",
        "joint values",
        "q1",
        "q6",
        "sample",
    ] {
        assert!(has_text(&svg, needle), "track.svg lacks {needle}");
    }
    // Path and tracked path twice, the error, six joints.
    assert!(svg.matches("<polyline").count() >= 11);
    std::fs::remove_dir_all(&dir).unwrap();
}
