//! Hostile command lines: outputs through `/dev/stdout` or onto a closed
//! standard output, thread counts and paths too large, empty shards,
//! forged parts.

#![allow(clippy::unwrap_used)]

use std::path::PathBuf;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_modik");

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("modik-hostile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn json_to_dev_stdout_appends_to_the_log_standard_output_appends_to() {
    // `modik rank --json /dev/stdout >> log.txt` replaced the log: the
    // name resolved to log.txt, which was then replaced atomically.
    let dir = scratch("append");
    let log = dir.join("log.txt");
    std::fs::write(&log, "the old log\n").unwrap();
    let appending = std::fs::OpenOptions::new().append(true).open(&log).unwrap();
    let output = Command::new(BIN)
        .args([
            "rank",
            "--points",
            "20",
            "--top",
            "2",
            "--json",
            "/dev/stdout",
        ])
        .current_dir(&dir)
        .stdout(appending)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = std::fs::read_to_string(&log).unwrap();
    assert!(text.starts_with("the old log\n"), "{text}");
    // Both the table and the JSON reached the log, after the old lines.
    assert!(text.contains("\"configuration\""), "{text}");
    assert!(text.lines().count() > 3, "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_closed_standard_output_is_an_error() {
    // `modik rank >&-` exited 0 having written nothing: Rust's runtime put
    // /dev/null in place of the closed descriptor.
    let dir = scratch("closed");
    let output = Command::new("sh")
        .args(["-c", r#"exec "$0" rank --points 20 >&-"#, BIN])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1));
    assert_eq!(
        String::from_utf8_lossy(&output.stderr),
        "error: standard output is closed: give it a file (> FILE), or > /dev/null to discard it\n"
    );
    // A standard output sent to /dev/null on purpose is not closed.
    let discarded = Command::new("sh")
        .args(["-c", r#"exec "$0" rank --points 20 > /dev/null"#, BIN])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(discarded.status.success());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Runs `modik` in `dir` and returns its exit code and stderr.
fn run(dir: &std::path::Path, args: &[&str]) -> (Option<i32>, String, String) {
    let output = Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        output.status.code(),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

#[test]
fn too_many_threads_are_refused_at_once_naming_threads() {
    // Was refused as "--dt: … points, more than the 0 that fit in 8 GiB on
    // 100000 threads".
    let dir = scratch("threads");
    let started = std::time::Instant::now();
    let (code, _, stderr) = run(&dir, &["rank", "--threads", "100000"]);
    assert_eq!(code, Some(1));
    assert_eq!(
        stderr,
        "error: --threads: 100000 threads: more than the 1024 a run starts\n"
    );
    // Before any work: well under the second a ranking takes.
    assert!(started.elapsed().as_secs_f64() < 5.0);
    let (code, _, stderr) = run(&dir, &["merge", "--threads", "100000", "none.json"]);
    assert_eq!(code, Some(1), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_export_too_large_for_memory_is_refused_before_it_starts() {
    // Sampled 1e8 points and aborted at 5.4 GB; the rule rank follows.
    let dir = scratch("export-memory");
    let (code, _, stderr) = run(
        &dir,
        &[
            "export",
            "--configuration",
            "1234",
            "--urdf",
            "r.urdf",
            "--trajectory",
            "q.csv",
            "--points",
            "100000000",
        ],
    );
    assert_eq!(code, Some(1));
    assert!(
        stderr.starts_with("error: --points: 100000000 points, more than the")
            && stderr.contains("that fit in 8 GiB on 1 threads"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_empty_shard_is_ranked_and_its_json_alone_reaches_stdout() {
    // The simple robot's 64 configurations in 100 parts: part 0 is empty,
    // and its estimate (0/0) refused it as "up to 31709792 years".
    let dir = scratch("empty-shard");
    let (code, stdout, stderr) = run(
        &dir,
        &[
            "rank",
            "--points",
            "20",
            "--shard",
            "0/100",
            "--json",
            "/dev/stdout",
        ],
    );
    assert_eq!(code, Some(0), "{stderr}");
    // The line saying what the part holds goes to stderr: stdout is JSON.
    let part: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(part["part"]["shard"]["count"], 100, "{part}");
    assert_eq!(part["part"]["range"]["end"], 0, "{part}");
    assert!(stderr.contains("shard 0/100"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The simple robot's two parts (`rank --points 20 --shard I/2`), written
/// into `dir` as `part-0.json` and `part-1.json`.
fn write_parts(dir: &std::path::Path) {
    for index in 0..2 {
        let shard = format!("{index}/2");
        let file = format!("part-{index}.json");
        let args = ["rank", "--points", "20", "--shard", &shard, "--json", &file];
        let (code, _, stderr) = run(dir, &args);
        assert_eq!(code, Some(0), "{stderr}");
    }
}

#[test]
fn a_forged_part_is_refused_naming_the_file_result_field_and_value() {
    // A part is data from another machine: forged `verified` numbers
    // ranked an unreachable configuration first, "verified by the
    // tracker", and a part relabelled as the other shard gave 32
    // configurations twice and 32 not at all, with exit status 0.
    let dir = scratch("forged-part");
    write_parts(&dir);
    let file = dir.join("part-1.json");
    let honest = std::fs::read_to_string(&file).unwrap();
    let part: serde_json::Value = serde_json::from_str(&honest).unwrap();
    let forge = |edit: &dyn Fn(&mut serde_json::Value)| {
        let mut forged = part.clone();
        edit(&mut forged);
        std::fs::write(&file, forged.to_string()).unwrap();
        let (code, stdout, stderr) = run(&dir, &["merge", "part-0.json", "part-1.json"]);
        assert_eq!(code, Some(1), "{stdout}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        stderr
    };
    let last = part["part"]["results"].as_array().unwrap().len() - 1;
    let index = part["part"]["results"][last]["index"].clone();
    let stderr = forge(&|p| {
        let verified = &mut p["part"]["results"][last]["verified"];
        for field in [
            "cost",
            "mean_error_m",
            "max_error_m",
            "rms_error_m",
            "one_norm_error_m",
        ] {
            verified[field] = 0.0.into();
        }
        for term in ["actuation", "inertia", "error"] {
            verified["cost_terms"][term] = 0.0.into();
        }
        verified["reachable"] = true.into();
        verified["fraction_followed"] = 1.0.into();
        verified["first_off_path_sample"] = serde_json::Value::Null;
    });
    let named = format!("error: part-1.json: result {last} (index {index}): verified ");
    assert!(stderr.starts_with(&named), "{stderr}");
    assert!(
        stderr.contains("the merge's own evaluation gives"),
        "{stderr}"
    );

    let stderr = forge(&|p| {
        let shard = &mut p["part"]["shard"]["index"];
        *shard = 0.into();
    });
    assert!(stderr.contains("shard 0/2 is given twice"), "{stderr}");

    let stderr = forge(&|p| p["part"]["results"][0]["label"] = "(9)".into());
    assert!(
        stderr.starts_with("error: part-1.json: result 0 (index ")
            && stderr.contains("): label is (9): its modules give ("),
        "{stderr}"
    );

    let stderr = forge(&|p| p["part"]["results"][0]["max_error_m"] = (-5.0).into());
    assert!(
        stderr.contains("): max error is -5: not a finite non-negative number"),
        "{stderr}"
    );

    std::fs::write(&file, honest).unwrap();
    let (code, _, stderr) = run(&dir, &["merge", "part-0.json", "part-1.json"]);
    assert_eq!(code, Some(0), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A catalog of one revolute module per label (TOML basic strings, so
/// `\u001b` is an escape), on slots off the identity, each with an
/// end-effector offset.
fn labelled_pool(dir: &std::path::Path, labels: &[&str]) -> PathBuf {
    let mut text = String::from("name = \"labels\"\n");
    for k in 0..labels.len() {
        text += &format!(
            "[[slots]]\ntranslation_m = [0.0, {}, 0.1]\nrotation_vector_rad = [0.1, 0.0, 0.0]\n",
            0.05 * k as f64
        );
    }
    for label in labels {
        text += &format!(
            "[[modules]]\nlabel = \"{label}\"\nkind = \"revolute\"\naxes = [[0.0, 0.0, 1.0]]\nmass_kg = 1.0\ninertia_kg_m2 = [[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]]\ncentre_of_mass_m = [0.0, 0.0, 0.1]\nend_effector_m = [0.1, 0.0, 0.2]\n"
        );
    }
    let file = dir.join("labels.toml");
    std::fs::write(&file, text).unwrap();
    file
}

#[test]
fn an_export_of_labels_that_are_its_own_names_or_control_characters_reads_back() {
    // `base`, `tool`, `slot1` and `1.end_effector` were links of the
    // export's own, written twice; ESC and NUL are not XML 1.0: modik's
    // reader refused every one of these exports, which exited 0.
    let dir = scratch("export-labels");
    let labels = [
        "base",
        "tool",
        "slot1",
        "1",
        "1.end_effector",
        "a\\u001bb",
        "nul\\u0000",
    ];
    let pool = labelled_pool(&dir, &labels);
    let pool = pool.to_str().unwrap();
    let configuration = "base-tool-slot1-1-1.end_effector-a\u{1b}b-nul\u{0}";
    // A NUL cannot be an argument: the configuration names it by the
    // other modules only, and each module alone by its own label.
    let (code, _, stderr) = run(
        &dir,
        &[
            "export",
            pool,
            "--configuration",
            &configuration.replace("-nul\u{0}", ""),
            "--urdf",
            "all.urdf",
        ],
    );
    assert_eq!(code, Some(0), "{stderr}");
    let text = std::fs::read_to_string(dir.join("all.urdf")).unwrap();
    let chain = modik_urdf::chain_from_urdf(&text, None, None).unwrap();
    assert_eq!(chain.dof(), labels.len() - 1);
    for label in ["base", "tool", "slot1", "1", "1.end_effector", "a\u{1b}b"] {
        let (code, _, stderr) = run(
            &dir,
            &[
                "export",
                pool,
                "--configuration",
                label,
                "--urdf",
                "one.urdf",
            ],
        );
        assert_eq!(code, Some(0), "{label}: {stderr}");
        let text = std::fs::read_to_string(dir.join("one.urdf")).unwrap();
        let chain = modik_urdf::chain_from_urdf(&text, None, None)
            .unwrap_or_else(|e| panic!("{label}: {e}\n{text}"));
        assert_eq!(chain.dof(), 1, "{label}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_rank_plot_of_labels_with_control_characters_is_well_formed_svg() {
    // ESC and NUL went into the SVG's text as they were: not XML 1.0.
    let dir = scratch("plot-labels");
    let pool = labelled_pool(&dir, &["a\\u001bb", "nul\\u0000", "<&>"]);
    let (code, _, stderr) = run(
        &dir,
        &[
            "rank",
            pool.to_str().unwrap(),
            "--points",
            "10",
            "--plot",
            "p.svg",
        ],
    );
    assert_eq!(code, Some(0), "{stderr}");
    let svg = std::fs::read_to_string(dir.join("p.svg")).unwrap();
    let forbidden = |c: char| matches!(c, '\u{0}'..='\u{8}' | '\u{b}' | '\u{c}' | '\u{e}'..='\u{1f}' | '\u{fffe}' | '\u{ffff}');
    assert!(!svg.contains(forbidden), "{svg}");
    assert!(svg.contains("a\u{fffd}b"), "{svg}");
    assert!(svg.contains("&lt;&amp;&gt;"), "{svg}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_export_off_the_path_says_so() {
    // Exited 0 with a trajectory metres off the path, saying only its
    // largest error.
    let dir = scratch("export-off-path");
    let (code, _, stderr) = run(
        &dir,
        &[
            "export",
            "--configuration",
            "4",
            "--urdf",
            "r.urdf",
            "--trajectory",
            "q.csv",
            "--points",
            "20",
        ],
    );
    assert_eq!(code, Some(0), "{stderr}");
    assert!(
        stderr.contains("samples are off the path (beyond the")
            && stderr.contains("m tolerance), the first at sample"),
        "{stderr}"
    );
    // A run that follows it says nothing of the kind.
    let (code, _, stderr) = run(
        &dir,
        &[
            "export",
            "--configuration",
            "1234",
            "--urdf",
            "r.urdf",
            "--trajectory",
            "q.csv",
            "--points",
            "20",
        ],
    );
    assert_eq!(code, Some(0), "{stderr}");
    assert!(!stderr.contains("off the path"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_export_refuses_path_options_it_does_not_read() {
    // `--path missing.csv` without `--trajectory` exited 0: the path was
    // never read, and nothing said so.
    let dir = scratch("export-unread-path");
    for (option, args) in [
        ("--path", &["--path", "missing.csv"][..]),
        ("--curve", &["--curve", "circle"][..]),
        ("--dt", &["--dt", "0.1"][..]),
        ("--points", &["--points", "10"][..]),
    ] {
        let mut all = vec!["export", "--configuration", "1234", "--urdf", "r.urdf"];
        all.extend(args);
        let (code, _, stderr) = run(&dir, &all);
        assert_eq!(code, Some(1), "{option}: {stderr}");
        assert_eq!(
            stderr,
            format!(
                "error: {option} is only read with --trajectory (the URDF needs no path): give --trajectory FILE, or leave {option} out\n"
            )
        );
        assert!(!dir.join("r.urdf").exists(), "{option}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_export_whose_urdf_cannot_be_written_writes_no_trajectory() {
    // The trajectory was committed before the URDF failed: one output of
    // two, with exit 1.
    let dir = scratch("export-together");
    std::fs::write(dir.join("q.csv"), "old").unwrap();
    let (code, _, stderr) = run(
        &dir,
        &[
            "export",
            "--configuration",
            "1234",
            "--urdf",
            "no/such/dir/r.urdf",
            "--trajectory",
            "q.csv",
            "--points",
            "10",
        ],
    );
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains("cannot write no/such/dir/r.urdf"),
        "{stderr}"
    );
    assert_eq!(std::fs::read_to_string(dir.join("q.csv")).unwrap(), "old");
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["q.csv"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_ranking_whose_csv_cannot_be_written_writes_no_json_or_plot() {
    // `rank`'s outputs are committed together: the JSON and the plot were
    // replaced before the CSV failed (and an interrupt between them left a
    // new JSON beside an old CSV).
    let dir = scratch("rank-together");
    std::fs::write(dir.join("r.json"), "old").unwrap();
    std::fs::write(dir.join("p.svg"), "old").unwrap();
    let (code, _, stderr) = run(
        &dir,
        &[
            "rank",
            "--points",
            "20",
            "--json",
            "r.json",
            "--plot",
            "p.svg",
            "--csv",
            "no/such/dir/r.csv",
        ],
    );
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains("cannot write no/such/dir/r.csv"),
        "{stderr}"
    );
    for file in ["r.json", "p.svg"] {
        assert_eq!(std::fs::read_to_string(dir.join(file)).unwrap(), "old");
    }
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    names.sort();
    assert_eq!(names, ["p.svg", "r.json"]);
    std::fs::remove_dir_all(&dir).unwrap();
}
