//! The crate dependency rules of ARCHITECTURE.md, checked from `cargo metadata` (as rerun's
//! `check_*_dependencies` scripts do): CI fails when a crate gains a forbidden dependency.
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

use std::collections::BTreeMap;

/// Our crates and the ones of ours each may depend on (normal and build dependencies).
const ALLOWED: &[(&str, &[&str])] = &[
    ("rotorlab-lti", &[]),
    ("rotorlab-data", &[]),
    ("rotorlab-vehicle", &["rotorlab-lti", "rotorlab-data"]),
    ("rotorlab-control", &["rotorlab-lti", "rotorlab-data"]),
    ("rotorlab-sysid", &["rotorlab-lti", "rotorlab-data"]),
    (
        "rotorlab-sim",
        &[
            "rotorlab-vehicle",
            "rotorlab-control",
            "rotorlab-lti",
            "rotorlab-data",
        ],
    ),
    (
        "rotorlab-report",
        &["rotorlab-lti", "rotorlab-sim", "rotorlab-data"],
    ),
    (
        "rotorlab-link",
        &[
            "rotorlab-sim",
            "rotorlab-vehicle",
            "rotorlab-control",
            "rotorlab-data",
        ],
    ),
    (
        "rotorlab",
        &[
            "rotorlab-lti",
            "rotorlab-data",
            "rotorlab-vehicle",
            "rotorlab-control",
            "rotorlab-sim",
            "rotorlab-report",
            "rotorlab-sysid",
            "rotorlab-link",
        ],
    ),
];

/// External crates only some of ours may use.
const RESTRICTED: &[(&str, &[&str])] = &[
    ("plotters", &["rotorlab-report", "rotorlab"]),
    ("clap", &["rotorlab"]),
    ("indicatif", &["rotorlab"]),
    ("anyhow", &["rotorlab"]),
    ("mavlink", &["rotorlab-link"]),
];

fn metadata() -> serde_json::Value {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = std::process::Command::new(cargo)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("cargo metadata prints JSON")
}

/// Non-dev dependencies of each workspace package.
fn dependencies() -> BTreeMap<String, Vec<String>> {
    let meta = metadata();
    let mut map = BTreeMap::new();
    for pkg in meta["packages"].as_array().unwrap() {
        let name = pkg["name"].as_str().unwrap().to_string();
        let deps = pkg["dependencies"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|d| d["kind"].as_str() != Some("dev"))
            .map(|d| d["name"].as_str().unwrap().to_string())
            .collect();
        map.insert(name, deps);
    }
    map
}

#[test]
fn crate_dependency_rules_hold() {
    let deps = dependencies();
    for (name, deps) in &deps {
        let Some((_, allowed)) = ALLOWED.iter().find(|(n, _)| n == name) else {
            panic!(
                "workspace crate `{name}` is not in ARCHITECTURE.md's table (and this test's ALLOWED list)"
            );
        };
        for d in deps.iter().filter(|d| d.starts_with("rotorlab")) {
            assert!(
                allowed.contains(&d.as_str()),
                "`{name}` must not depend on `{d}` (ARCHITECTURE.md)"
            );
        }
        for (ext, users) in RESTRICTED {
            if deps.iter().any(|d| d == ext) {
                assert!(
                    users.contains(&name.as_str()),
                    "`{name}` must not depend on `{ext}` (only {users:?} may)"
                );
            }
        }
    }
    for (name, _) in ALLOWED {
        assert!(
            deps.contains_key(*name),
            "crate `{name}` listed in ARCHITECTURE.md is missing from the workspace"
        );
    }
}
