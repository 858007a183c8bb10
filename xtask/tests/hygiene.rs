//! Repository hygiene, checked from a test: the crate layering of
//! docs/architecture.md holds, and faer stays private to the mapping crate.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

/// The layers from the bottom up; a crate may depend only on crates in lower
/// layers (the test kit is a dev-dependency of everyone and depends on none).
const LAYERS: [&str; 7] = [
    "modik-geometry",
    "modik-path",
    "modik-modular",
    "modik-mapping",
    "modik-transport",
    "modik-search",
    "modik-cli",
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
fn crates_depend_only_on_lower_layers() {
    let deps = workspace_dependencies();
    for (layer, name) in LAYERS.iter().enumerate() {
        let Some(own) = deps.get(*name) else { continue };
        for dep in own.iter().filter(|d| d.starts_with("modik-")) {
            let dep_layer = LAYERS.iter().position(|l| l == dep);
            assert!(
                dep_layer.is_some_and(|d| d < layer),
                "{name} depends on {dep}, which is not in a lower layer"
            );
        }
    }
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
