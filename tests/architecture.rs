//! The layering in ARCHITECTURE.md holds: every workspace crate depends only on the workspace
//! crates its row allows.

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

fn allowed() -> BTreeMap<String, BTreeSet<String>> {
    let text = include_str!("../ARCHITECTURE.md");
    let start = text
        .find("<!-- layering:begin -->")
        .expect("layering table start marker");
    let end = text
        .find("<!-- layering:end -->")
        .expect("layering table end marker");
    let mut map = BTreeMap::new();
    for line in text[start..end].lines().filter(|l| l.starts_with('|')) {
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        if cells.len() < 2 || cells[0] == "crate" || cells[0].starts_with("---") {
            continue;
        }
        let deps = cells[1]
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(String::from)
            .collect();
        map.insert(cells[0].to_string(), deps);
    }
    map
}

#[test]
fn crate_dependencies_follow_the_layering_table() {
    let out = Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1", "--no-deps", "--offline"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).expect("utf-8 metadata");
    let allowed = allowed();
    let meta: Vec<(String, Vec<String>)> = parse_packages(&text);
    let workspace: BTreeSet<String> = meta.iter().map(|(n, _)| n.clone()).collect();
    for (name, deps) in &meta {
        let ok = allowed
            .get(name)
            .unwrap_or_else(|| panic!("crate `{name}` has no row in ARCHITECTURE.md"));
        for d in deps.iter().filter(|d| workspace.contains(*d)) {
            assert!(
                ok.contains(d),
                "`{name}` depends on `{d}`, which ARCHITECTURE.md does not allow"
            );
        }
    }
    for name in allowed.keys() {
        assert!(
            workspace.contains(name),
            "ARCHITECTURE.md lists `{name}`, which is not a workspace crate"
        );
    }
}

/// (package name, [dependency names]) from `cargo metadata --no-deps` JSON.
fn parse_packages(json: &str) -> Vec<(String, Vec<String>)> {
    let v: serde_json::Value = serde_json::from_str(json).expect("cargo metadata emits JSON");
    let pkgs = v["packages"].as_array().cloned().unwrap_or_default();
    pkgs.iter()
        .map(|p| {
            let name = p["name"].as_str().unwrap_or_default().to_string();
            let deps = p["dependencies"]
                .as_array()
                .map(|ds| {
                    ds.iter()
                        .filter_map(|d| d["name"].as_str().map(String::from))
                        .collect()
                })
                .unwrap_or_default();
            (name, deps)
        })
        .collect()
}
