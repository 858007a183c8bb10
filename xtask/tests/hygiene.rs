//! Repository hygiene, checked from a test: the crates depend on each other
//! only as docs/architecture.md draws it, faer stays private to the mapping crate,
//! every citation of the specification (`SPEC §n`) and of the paper's
//! equations (`Paper: Eq. (n)`) resolves in docs/spec.md, and no code outside
//! modik-geometry compares joint kinds (it asks the joint instead).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

/// For every workspace package, the modik crates it may use as normal
/// (non-dev) dependencies: the graph drawn in docs/architecture.md, read
/// from the manifests. Dev-dependencies are not listed (the library
/// crates' tests use modik-testkit, which depends on no modik crate).
/// modik-fuzz (the fuzz targets, not published) sits beside the CLI: no
/// crate depends on it.
const ALLOWED_DEPENDENCIES: [(&str, &[&str]); 14] = [
    ("modik-geometry", &[]),
    ("modik-testkit", &[]),
    ("modik-path", &["modik-geometry"]),
    ("modik-modular", &["modik-geometry", "modik-path"]),
    ("modik-mapping", &["modik-geometry", "modik-path"]),
    ("modik-transport", &["modik-geometry"]),
    ("modik-timor", &["modik-geometry"]),
    (
        "modik-urdf",
        &["modik-geometry", "modik-modular", "modik-timor"],
    ),
    ("modik-plot", &[]),
    (
        "modik-view",
        &["modik-geometry", "modik-modular", "modik-search"],
    ),
    (
        "modik-search",
        &[
            "modik-geometry",
            "modik-mapping",
            "modik-modular",
            "modik-path",
        ],
    ),
    (
        "modik-cli",
        &[
            "modik-geometry",
            "modik-mapping",
            "modik-modular",
            "modik-path",
            "modik-plot",
            "modik-search",
            "modik-timor",
            "modik-urdf",
            "modik-view",
        ],
    ),
    (
        "modik-fuzz",
        &[
            "modik-geometry",
            "modik-mapping",
            "modik-modular",
            "modik-path",
            "modik-search",
            "modik-urdf",
        ],
    ),
    (
        "xtask",
        &[
            "modik-geometry",
            "modik-mapping",
            "modik-modular",
            "modik-path",
            "modik-plot",
            "modik-search",
            "modik-transport",
        ],
    ),
];

/// Normal (non-dev) dependencies of every workspace package, by name.
fn workspace_dependencies() -> BTreeMap<String, BTreeSet<String>> {
    let output = Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1", "--no-deps"])
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .output()
        .expect("cargo metadata runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let metadata: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    metadata["packages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|package| {
            let deps = package["dependencies"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|d| d["kind"].is_null())
                .map(|d| d["name"].as_str().unwrap().to_owned())
                .collect();
            (package["name"].as_str().unwrap().to_owned(), deps)
        })
        .collect()
}

#[test]
fn every_modik_dependency_is_an_allowed_edge() {
    let deps = workspace_dependencies();
    let allowed: BTreeMap<&str, &[&str]> = ALLOWED_DEPENDENCIES.into_iter().collect();
    let mut problems = Vec::new();
    for (name, own) in &deps {
        let Some(may_use) = allowed.get(name.as_str()) else {
            problems.push(format!("{name} is not in ALLOWED_DEPENDENCIES"));
            continue;
        };
        for dep in own.iter().filter(|d| d.starts_with("modik-")) {
            if !may_use.contains(&dep.as_str()) {
                problems.push(format!(
                    "{name} depends on {dep}, an edge not in ALLOWED_DEPENDENCIES \
                     (docs/architecture.md draws the graph)"
                ));
            }
        }
    }
    for name in allowed.keys().filter(|name| !deps.contains_key(**name)) {
        problems.push(format!(
            "ALLOWED_DEPENDENCIES lists {name}, which is not a workspace package"
        ));
    }
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}

#[test]
fn faer_is_a_dependency_of_the_mapping_crate_only() {
    let deps = workspace_dependencies();
    let with_faer: Vec<&String> = deps
        .iter()
        .filter(|(_, d)| d.contains("faer"))
        .map(|(name, _)| name)
        .collect();
    assert_eq!(
        with_faer,
        ["modik-mapping"],
        "faer must stay private to modik-mapping"
    );
}

// ---------------------------------------------------------------------------
// Citations of docs/spec.md and of the paper's equations.
// ---------------------------------------------------------------------------

/// The workspace root.
fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The specification, relative to the workspace root.
const SPEC_FILE: &str = "docs/spec.md";

/// How a section of the specification is cited.
const SECTION_CITATION: &str = "SPEC §";

/// What may stand right before a `§` and a digit: a citation of the
/// specification, or of another source by its key (house style:
/// `[MLS94] §2.3`).
const BEFORE_SECTION_SIGN: [&str; 4] = ["SPEC ", "MLS94 ", "MLS94, ", "[MLS94] "];

/// How the paper's equations are cited: `Eq. (8)`, `Eqs. (3)–(8)`,
/// `Eqs. (9), (10)`.
const EQUATION_CITATIONS: [&str; 2] = ["Eq. (", "Eqs. ("];

/// Other spellings of an equation citation, wrong when a digit follows them
/// and no letter or digit precedes them. (Lowercase prose such as "eq 8" or
/// "eqs 37–40" is not a citation and is left alone.)
const EQUATION_VARIANTS: [&str; 16] = [
    "Eq. ",
    "Eqs. ",
    "Eq ",
    "Eqs ",
    "Eq (",
    "Eqs (",
    "Eq.(",
    "Eqs.(",
    "eq. (",
    "eqs. (",
    "Equation ",
    "Equations ",
    "Equation (",
    "Equations (",
    "equation (",
    "equations (",
];

/// The sections and equations that docs/spec.md defines: every heading that
/// starts with `§n` or `§n.m`, and every equation number in the first column
/// of its equation index (ranges such as `12–16` expanded).
#[derive(Debug, Default)]
struct SpecIndex {
    sections: BTreeSet<String>,
    equations: BTreeSet<String>,
}

impl SpecIndex {
    fn parse(spec: &str) -> Self {
        let mut index = SpecIndex::default();
        let mut in_equation_index = false;
        for line in spec.lines() {
            if line.starts_with('#') {
                let title = line.trim_start_matches('#').trim_start();
                in_equation_index = title == "Equation index";
                if let Some(number) = title.strip_prefix('§').and_then(section_number) {
                    index.sections.insert(number.to_owned());
                }
            } else if in_equation_index && line.starts_with('|') {
                let first_cell = line.split('|').nth(1).unwrap_or("").trim();
                if let Some(ids) = equation_range(first_cell) {
                    index.equations.extend(ids);
                }
            }
        }
        index
    }
}

/// The section number `n` or `n.m` at the start of `text` (the text after a
/// `§`): `None` unless `text` starts with a digit. A full stop not followed
/// by a digit ends a sentence, not the number.
fn section_number(text: &str) -> Option<&str> {
    let digits = |s: &str| s.bytes().take_while(u8::is_ascii_digit).count();
    let whole = digits(text);
    if whole == 0 {
        return None;
    }
    let sub = text[whole..].strip_prefix('.').map_or(0, digits);
    Some(&text[..if sub > 0 { whole + 1 + sub } else { whole }])
}

/// An equation number (`8`, or `8a` if the paper had lettered ones) at the
/// start of `text`, and the rest after it.
fn equation_number(text: &str) -> Option<(&str, &str)> {
    let digits = text.bytes().take_while(u8::is_ascii_digit).count();
    if digits == 0 {
        return None;
    }
    let letters = text[digits..]
        .bytes()
        .take_while(u8::is_ascii_alphabetic)
        .count();
    Some(text.split_at(digits + letters))
}

/// The numbers `a` to `b` of an index cell `a–b` (or the one number `a`).
fn equation_range(cell: &str) -> Option<Vec<String>> {
    let (first, rest) = equation_number(cell)?;
    if rest.is_empty() {
        return Some(vec![first.to_owned()]);
    }
    let last = rest.strip_prefix('–').or_else(|| rest.strip_prefix('-'))?;
    expand(first, last).ok()
}

/// Every number from `first` to `last`, both plain numbers, `first < last`.
fn expand(first: &str, last: &str) -> Result<Vec<String>, String> {
    match (first.parse::<u32>(), last.parse::<u32>()) {
        (Ok(a), Ok(b)) if a < b => Ok((a..=b).map(|n| n.to_string()).collect()),
        _ => Err(format!(
            "the range ({first})–({last}) needs two plain numbers, the first smaller"
        )),
    }
}

/// An equation number closed by `)` at the start of `text`, and the rest
/// after the parenthesis.
fn closed(text: &str) -> Option<(String, &str)> {
    let (id, rest) = equation_number(text)?;
    Some((id.to_owned(), rest.strip_prefix(')')?))
}

/// The equations cited by one `Eq. (` or `Eqs. (` whose text after the
/// opening parenthesis is `text`: `(n)`, `(n)–(m)`, `(n), (m)`,
/// `(n) and (m)`. `Ok(None)` when no number follows the parenthesis (not a
/// citation); `Err` for a citation that does not parse.
fn cited_equations(text: &str) -> Result<Option<Vec<String>>, String> {
    let Some(first) = equation_number(text) else {
        return Ok(None);
    };
    let (id, mut rest) =
        closed(text).ok_or_else(|| format!("`({}` is not closed by `)`", first.0))?;
    let mut ids = vec![id];
    loop {
        if let Some(after) = rest.strip_prefix("–(").or_else(|| rest.strip_prefix("-(")) {
            let (last, after) = closed(after).ok_or("a range of equations ends without (m)")?;
            let first = ids.pop().unwrap_or_default();
            ids.extend(expand(&first, &last)?);
            rest = after;
        } else if let Some((id, after)) = rest
            .strip_prefix(", (")
            .or_else(|| rest.strip_prefix(" and ("))
            .and_then(closed)
        {
            ids.push(id);
            rest = after;
        } else {
            break;
        }
    }
    if matches!(rest, "–" | "-") {
        return Err("a range of equations breaks across lines".to_owned());
    }
    Ok(Some(ids))
}

/// Whether `text[..at]` ends in a letter or digit (so that a variant found
/// at `at` is part of a longer word).
fn inside_word(text: &str, at: usize) -> bool {
    text[..at]
        .chars()
        .next_back()
        .is_some_and(char::is_alphanumeric)
}

/// Every citation in `text` (the file `name`) that docs/spec.md cannot
/// resolve, as `name:line: problem`.
fn unresolved_citations(name: &str, text: &str, spec: &SpecIndex) -> Vec<String> {
    let mut problems = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let at = |problem: String| format!("{name}:{}: {problem}", number + 1);
        for (start, _) in line.match_indices(SECTION_CITATION) {
            let after = &line[start + SECTION_CITATION.len()..];
            if let Some(section) = section_number(after)
                && !spec.sections.contains(section)
            {
                problems.push(at(format!(
                    "SPEC §{section} has no heading `§{section}` in {SPEC_FILE}"
                )));
            }
        }
        for pattern in EQUATION_CITATIONS {
            for (start, _) in line.match_indices(pattern) {
                match cited_equations(&line[start + pattern.len()..]) {
                    Ok(ids) => {
                        for id in ids.into_iter().flatten() {
                            if !spec.equations.contains(&id) {
                                problems.push(at(format!(
                                    "Eq. ({id}) has no entry in the equation index of {SPEC_FILE}"
                                )));
                            }
                        }
                    }
                    Err(problem) => problems.push(at(problem)),
                }
            }
        }
    }
    problems
}

/// Every citation in `text` spelled another way than `SPEC §n` and
/// `Eq. (n)` / `Eqs. (n)–(m)`, as `name:line: problem`. Headings of the
/// specification itself (`## §n …`) are not citations.
fn misspelled_citations(name: &str, text: &str, is_spec: bool) -> Vec<String> {
    let mut problems = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let at = |problem: String| format!("{name}:{}: {problem}", number + 1);
        if !(is_spec && line.starts_with('#')) {
            for (start, sign) in line.match_indices('§') {
                let before = &line[..start];
                let after = &line[start + sign.len()..];
                if after.starts_with(|c: char| c.is_ascii_digit())
                    && !BEFORE_SECTION_SIGN.iter().any(|p| before.ends_with(p))
                {
                    let shown: String = before.chars().rev().take(12).collect();
                    let shown: String = shown.chars().rev().collect();
                    problems.push(at(format!(
                        "write `SPEC §n` (found `…{shown}§{}`)",
                        section_number(after).unwrap_or_default()
                    )));
                }
            }
        }
        for variant in EQUATION_VARIANTS {
            for (start, _) in line.match_indices(variant) {
                let after = &line[start + variant.len()..];
                if after.starts_with(|c: char| c.is_ascii_digit()) && !inside_word(line, start) {
                    problems.push(at(format!(
                        "write `Eq. (n)` or `Eqs. (n)–(m)` (found `{variant}{}`)",
                        after.chars().take(6).collect::<String>()
                    )));
                }
            }
        }
        for (start, prefix) in line.match_indices("Paper: ") {
            let after = &line[start + prefix.len()..];
            if after.get(..2).is_some_and(|s| s.eq_ignore_ascii_case("eq"))
                && !EQUATION_CITATIONS.iter().any(|c| after.starts_with(c))
            {
                problems.push(at(
                    "write `Paper: Eq. (n)` or `Paper: Eqs. (n)–(m)`".to_owned()
                ));
            }
        }
    }
    problems
}

/// Every `*.rs`, `*.md` and `*.toml` file under `dir`, outside `target/`
/// and `.git/`.
fn source_files(dir: &Path, files: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if path.is_dir() {
            if name != "target" && name != ".git" {
                source_files(&path, files);
            }
        } else if [".rs", ".md", ".toml"]
            .iter()
            .any(|ext| name.ends_with(ext))
        {
            files.push(path);
        }
    }
}

/// Every source file of the repository, with its path relative to the root
/// and its text.
fn repository_texts() -> Vec<(String, String)> {
    let root = workspace_root();
    let mut files = Vec::new();
    source_files(&root, &mut files);
    assert!(files.len() > 50, "found only {} source files", files.len());
    files
        .into_iter()
        .map(|path| {
            let name = path.strip_prefix(&root).unwrap().display().to_string();
            let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
            (name, text)
        })
        .collect()
}

fn spec_index() -> SpecIndex {
    let text = std::fs::read_to_string(workspace_root().join(SPEC_FILE)).unwrap();
    SpecIndex::parse(&text)
}

#[test]
fn every_citation_resolves_in_docs_spec_md() {
    let spec = spec_index();
    assert!(spec.sections.contains("9") && spec.equations.contains("53"));
    let problems: Vec<String> = repository_texts()
        .iter()
        .flat_map(|(name, text)| unresolved_citations(name, text, &spec))
        .collect();
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}

#[test]
fn citations_are_spelled_one_way() {
    let problems: Vec<String> = repository_texts()
        .iter()
        .flat_map(|(name, text)| misspelled_citations(name, text, name == SPEC_FILE))
        .collect();
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}

// ---------------------------------------------------------------------------
// A joint owns its behaviour: no comparisons of joint kinds outside geometry.
// ---------------------------------------------------------------------------

/// The crate that owns what a joint does; only its files may compare kinds.
const JOINT_KIND_OWNER: &str = "crates/modik-geometry/";

/// How a joint kind is named in code.
const JOINT_KIND_PATH: &str = "JointKind::";

/// How a `matches!` test opens (`\u{21}` is `!`: the literal itself opens
/// no parenthesis the scan would follow).
const MATCHES_OPEN: &str = "matches\u{21}(";

/// The comparisons of joint kinds in `text` (the file `name`): a
/// `JointKind::` variant on either side of `==` or `!=`, or inside a
/// `matches!(…)` (which may span lines), each reported with file and line.
/// A new joint kind would silently take the wrong side of such a test; an
/// exhaustive `match` makes the compiler list it instead.
fn joint_kind_comparisons(name: &str, text: &str) -> Vec<String> {
    let report = |at: usize, what: &str| {
        let line = text[..at].matches('\n').count() + 1;
        let message = format!(
            "{name}:{line}: {what}: ask the joint through \
             modik-geometry's methods instead (`JointKind::rotates`, `translates`, \
             `period`, `unit`, `motion_directions`, `Joint::reach_m`, …, or add one there)"
        );
        (line, message)
    };
    let mut problems = Vec::new();
    for (at, _) in text.match_indices(JOINT_KIND_PATH) {
        let before = text[..at].trim_end();
        let variant_end = text[at + JOINT_KIND_PATH.len()..]
            .find(|c: char| !(c.is_alphanumeric() || c == '_'))
            .map_or(text.len(), |n| at + JOINT_KIND_PATH.len() + n);
        let after = text[variant_end..].trim_start();
        if ["==", "!="]
            .iter()
            .any(|op| before.ends_with(op) || after.starts_with(op))
        {
            problems.push(report(at, "`==`/`!=` on a `JointKind`"));
        }
    }
    for (at, _) in text.match_indices(MATCHES_OPEN) {
        let mut depth = 0usize;
        let mut end = text.len();
        for (i, c) in text[at + MATCHES_OPEN.len() - 1..].char_indices() {
            match c {
                '(' => depth += 1,
                ')' => {
                    depth -= 1;
                    if depth == 0 {
                        end = at + MATCHES_OPEN.len() - 1 + i;
                        break;
                    }
                }
                _ => {}
            }
        }
        if text[at..end].contains(JOINT_KIND_PATH) {
            problems.push(report(at, "`matches!` on a `JointKind`"));
        }
    }
    problems.sort();
    problems.into_iter().map(|(_, message)| message).collect()
}

#[test]
fn no_code_outside_geometry_compares_joint_kinds() {
    let problems: Vec<String> = repository_texts()
        .iter()
        .filter(|(name, _)| name.ends_with(".rs") && !name.starts_with(JOINT_KIND_OWNER))
        .flat_map(|(name, text)| joint_kind_comparisons(name, text))
        .collect();
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}

#[test]
fn comparisons_of_joint_kinds_are_reported_with_file_and_line() {
    // Written with `\u{3d}` for `=` and `\u{21}` for `!`, so that the
    // repository scan does not read this file's own examples.
    let text = "if kind \u{3d}= JointKind::Revolute {}\n\
        let slide = joint.kind \u{21}= JointKind::Prismatic;\n\
        let turns = matches\u{21}(\n    kind,\n    JointKind::Revolute\n);\n\
        if JointKind::Prismatic \u{3d}= kind {}\n\
        match kind { JointKind::Revolute => 1, JointKind::Prismatic => 2 };\n\
        let fine = kind.rotates() && matches\u{21}(x, Some(_));\n";
    let problems = joint_kind_comparisons("x.rs", text);
    let lines: Vec<&str> = problems
        .iter()
        .map(|p| p.split(": ").next().unwrap())
        .collect();
    assert_eq!(
        lines,
        ["x.rs:1", "x.rs:2", "x.rs:3", "x.rs:7"],
        "{problems:#?}"
    );
    assert!(
        problems
            .iter()
            .all(|p| p.contains("modik-geometry's methods")),
        "{problems:#?}"
    );
}

/// A small specification for the scanner's own tests. (The citations in
/// these tests are written with `\u{a7}` for `§` and `\u{20}` for a space,
/// so that the repository scan does not read them as citations.)
const TOY_SPEC: &str = "# Spec\n\n## \u{a7}1 Paths\n\n### \u{a7}1.1 Sampling\n\n\
    ## \u{a7}2 Map\n\n## Equation index\n\n| eq | what | section |\n|---|---|---|\n\
    | 1–2 | transforms | SPEC \u{a7}2 |\n| 8 | rotation | SPEC \u{a7}2 |\n";

#[test]
fn the_spec_index_has_its_headings_and_equations() {
    let spec = SpecIndex::parse(TOY_SPEC);
    assert_eq!(
        spec.sections,
        BTreeSet::from(["1", "1.1", "2"].map(String::from))
    );
    assert_eq!(
        spec.equations,
        BTreeSet::from(["1", "2", "8"].map(String::from))
    );
}

#[test]
fn a_citation_of_a_missing_section_or_equation_is_reported_with_file_and_line() {
    let spec = SpecIndex::parse(TOY_SPEC);
    let text = "SPEC \u{a7}1, SPEC \u{a7}1.1 and SPEC \u{a7}2. \
        Paper:\u{20}Eqs.\u{20}(1)–(2), (8) and (8).\n\
        see SPEC \u{a7}99 and SPEC \u{a7}1.2; Eq.\u{20}(9)\n\
        Eqs.\u{20}(7)–(8) and Eq.\u{20}(2.1)\n";
    assert_eq!(
        unresolved_citations("x.rs", text, &spec),
        [
            "x.rs:2: SPEC \u{a7}99 has no heading `\u{a7}99` in docs/spec.md",
            "x.rs:2: SPEC \u{a7}1.2 has no heading `\u{a7}1.2` in docs/spec.md",
            "x.rs:2: Eq.\u{20}(9) has no entry in the equation index of docs/spec.md",
            "x.rs:3: `(2` is not closed by `)`",
            "x.rs:3: Eq.\u{20}(7) has no entry in the equation index of docs/spec.md",
        ]
    );
}

#[test]
fn other_spellings_of_citations_are_reported() {
    let text = "spec \u{a7}4, SPEC.md \u{a7}2, SPEC \u{a7}3–\u{a7}5\n\
        MLS94 \u{a7}3.2 and SPEC \u{a7}6 are fine\n\
        Paper:\u{20}Eq\u{20}8; Eq.\u{20}10; Paper:\u{20}eq.\u{20}(8)\n\
        PartialEq\u{20}1, eq 8 and eqs 37–40 are prose\n";
    let problems = misspelled_citations("x.md", text, false);
    assert_eq!(problems.len(), 8, "{problems:#?}");
    assert!(
        problems[..3]
            .iter()
            .all(|p| p.starts_with("x.md:1: write `SPEC"))
    );
    assert!(
        problems[3..]
            .iter()
            .all(|p| p.starts_with("x.md:3: write `"))
    );
    assert!(misspelled_citations("docs/spec.md", "## \u{a7}4 Title\n", true).is_empty());
}
