//! The architecture invariants of docs/ARCHITECTURE.md that the manifests
//! decide, read from `cargo metadata` — the workspace as cargo resolves
//! it, not as a test parses TOML by hand (three such parsers backed these
//! checks before): which library crate may depend on which, that the two
//! response paths never meet, that the reports (and the output files
//! written from them) are the top of the library stack, and that no
//! library crate depends on a front end.

use std::collections::{BTreeMap, BTreeSet};

/// Every workspace package's normal (not dev, not build) dependencies.
fn dependencies() -> BTreeMap<String, Vec<String>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let output = std::process::Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--no-deps", "--offline"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    assert!(output.status.success(), "cargo metadata: {}", String::from_utf8_lossy(&output.stderr));
    let metadata: serde_json::Value = serde_json::from_slice(&output.stdout).expect("cargo metadata's JSON");
    metadata["packages"]
        .as_array()
        .expect("packages")
        .iter()
        .map(|package| {
            let mut names: Vec<String> = package["dependencies"]
                .as_array()
                .expect("dependencies")
                .iter()
                .filter(|dependency| dependency["kind"].is_null())
                .map(|dependency| dependency["name"].as_str().expect("a name").to_owned())
                .collect();
            names.sort();
            (package["name"].as_str().expect("a name").to_owned(), names)
        })
        .collect()
}

/// The library crates and the railmodal crates each may depend on: exactly
/// these, as ARCHITECTURE.md's invariants state them.
const LAYERS: [(&str, &[&str]); 10] = [
    ("railmodal-roots", &[]),
    ("railmodal-model", &[]),
    ("railmodal-catalogue", &["railmodal-assembly", "railmodal-model", "railmodal-response"]),
    ("railmodal-assembly", &["railmodal-model"]),
    ("railmodal-response", &["railmodal-assembly", "railmodal-model"]),
    ("railmodal-modal", &["railmodal-assembly", "railmodal-model", "railmodal-response"]),
    (
        "railmodal-duhamel",
        &[
            "railmodal-assembly",
            "railmodal-modal",
            "railmodal-model",
            "railmodal-response",
            "railmodal-roots",
        ],
    ),
    (
        "railmodal-timestep",
        &["railmodal-assembly", "railmodal-model", "railmodal-response", "railmodal-roots"],
    ),
    (
        "railmodal-report",
        &[
            "railmodal-assembly",
            "railmodal-duhamel",
            "railmodal-modal",
            "railmodal-model",
            "railmodal-response",
            "railmodal-roots",
            "railmodal-timestep",
        ],
    ),
    (
        "railmodal-output",
        &[
            "railmodal-assembly",
            "railmodal-duhamel",
            "railmodal-model",
            "railmodal-report",
            "railmodal-response",
        ],
    ),
];

/// What only a front end may use: argument parsing, progress bars, plots,
/// diagnostics rendering, Python.
const FRONT_END: [&str; 6] = ["clap", "indicatif", "plotters", "miette", "pyo3", "numpy"];

#[test]
fn each_library_crate_depends_on_the_layers_below_it_only() {
    let all = dependencies();
    for (library, allowed) in LAYERS {
        let ours: Vec<&str> = all
            .get(library)
            .unwrap_or_else(|| panic!("{library} is a workspace member"))
            .iter()
            .map(String::as_str)
            .filter(|name| name.starts_with("railmodal"))
            .collect();
        assert_eq!(ours, allowed, "{library}'s railmodal dependencies");
        let front_ends: Vec<&String> =
            all[library].iter().filter(|name| FRONT_END.contains(&name.as_str())).collect();
        assert!(front_ends.is_empty(), "{library} depends on front-end crates {front_ends:?}");
    }
    // The two response paths share nothing but the contract below them.
    assert!(!all["railmodal-duhamel"].iter().any(|name| name == "railmodal-timestep"));
    assert!(
        !all["railmodal-timestep"]
            .iter()
            .any(|name| name == "railmodal-duhamel" || name == "railmodal-modal")
    );
    // Nothing but the binary and the output files it writes sits on the
    // reports, and only tests, benches and docs on the catalogue.
    for (package, names) in &all {
        if package != "railmodal" && package != "railmodal-output" {
            assert!(!names.iter().any(|name| name == "railmodal-report"), "{package} depends on the reports");
        }
        assert!(!names.iter().any(|name| name == "railmodal-catalogue"), "{package} ships the catalogue");
    }
    // Every workspace member is in the table or is the binary.
    for package in all.keys() {
        assert!(
            package == "railmodal" || LAYERS.iter().any(|(library, _)| library == package),
            "{package} has no place in the layers"
        );
    }
}

/// The searches in one variable live in `railmodal-roots` alone: a library
/// or front-end source outside it that defines a bisection, a regula falsi
/// or a golden section is a sixth copy in the making (five were found in
/// three crates).
#[test]
fn only_the_roots_crate_writes_one_dimensional_searches() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let patterns = ["fn bisect", "fn golden", "fn illinois", "fn locate(", "0.618_033", "0.618033"];
    let mut found = Vec::new();
    let mut stack: Vec<std::path::PathBuf> =
        ["src", "crates", "python/src"].iter().map(|dir| root.join(dir)).collect();
    while let Some(path) = stack.pop() {
        if path.ends_with("crates/roots") || path.ends_with("target") {
            continue;
        }
        if path.is_dir() {
            stack.extend(
                std::fs::read_dir(&path)
                    .expect("a readable directory")
                    .map(|entry| entry.expect("an entry").path()),
            );
        } else if path.extension().is_some_and(|extension| extension == "rs") {
            let text = std::fs::read_to_string(&path).expect("a readable source");
            for pattern in patterns {
                if text.contains(pattern) {
                    found.push(format!("{}: {pattern}", path.display()));
                }
            }
        }
    }
    assert!(found.is_empty(), "searches outside crates/roots: {found:#?}");
}

/// The features cargo builds each package with, `cargo tree`'s resolution
/// of `arguments` (which, unlike `cargo metadata`'s, keeps the host's
/// features apart from the target's, as a build does): package id → every
/// feature set it is built with.
fn built_features(arguments: &[&str]) -> BTreeMap<String, BTreeSet<String>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let output = std::process::Command::new(cargo)
        .args(["tree", "--locked", "--prefix", "none", "--format", "{p}|{f}"])
        .args(arguments)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo tree runs");
    assert!(output.status.success(), "cargo tree: {}", String::from_utf8_lossy(&output.stderr));
    let mut built: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for line in String::from_utf8(output.stdout).expect("UTF-8").lines() {
        let Some((package, features)) = line.split_once('|') else { continue };
        // "name vX.Y.Z (proc-macro) (*)" → "name vX.Y.Z"
        let id = package.split(" (").next().expect("a package").trim().to_owned();
        built.entry(id).or_default().insert(features.trim_end_matches(" (*)").trim().to_owned());
    }
    built
}

/// python/test.sh builds the extension in the root's target directory so
/// that the numeric stack (faer, its kernels and what they sit on, compiled
/// optimised) is built once for both test suites. Cargo builds a package
/// again for any difference in its features or in its dependencies'
/// builds: numpy asking for num-complex's default features, which the root
/// did not, rebuilt the whole stack for the extension and went unseen.
#[test]
fn the_python_extension_and_the_workspace_build_faer_alike() {
    let workspace = built_features(&["--workspace"]);
    let python = built_features(&["--manifest-path", "python/Cargo.toml"]);
    let stack = built_features(&["--manifest-path", "python/Cargo.toml", "--package", "faer"]);
    assert!(stack.len() > 10, "faer's stack is {} packages: {stack:?}", stack.len());
    let apart: Vec<String> = stack
        .keys()
        .filter(|id| workspace.get(*id) != python.get(*id))
        .map(|id| {
            format!("{id}: the workspace's {:?}, the extension's {:?}", workspace.get(id), python.get(id))
        })
        .collect();
    assert!(apart.is_empty(), "built with other features for the extension (python/Cargo.toml): {apart:#?}");
}
