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
