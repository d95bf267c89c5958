//! Architecture invariants of the reports, read from the manifests: the
//! report crate is the top of the library stack (no library crate depends
//! on it) and knows nothing of any front end (no argument parser, no
//! progress bar, no plotting, no Python).

fn manifest(path: &str) -> String {
    std::fs::read_to_string(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).expect("manifest")
}

fn dependencies(manifest: &str) -> Vec<String> {
    let mut section = String::new();
    let mut names = Vec::new();
    for line in manifest.lines().map(str::trim) {
        if line.starts_with('[') {
            section = line.to_owned();
        } else if section == "[dependencies]" && !line.is_empty() && !line.starts_with('#') {
            names.push(line.split(['.', ' ', '=']).next().unwrap_or_default().to_owned());
        }
    }
    names
}

#[test]
fn the_reports_sit_on_the_library_crates_and_under_every_front_end() {
    let ours = dependencies(&manifest("Cargo.toml"));
    for front_end in ["clap", "indicatif", "plotters", "miette", "pyo3", "numpy"] {
        assert!(!ours.iter().any(|name| name == front_end), "the report crate depends on {front_end}");
    }
    for library in ["model", "assembly", "response", "modal", "duhamel", "timestep", "catalogue"] {
        let theirs = dependencies(&manifest(&format!("../{library}/Cargo.toml")));
        assert!(
            !theirs.iter().any(|name| name == "railmodal-report"),
            "railmodal-{library} depends on the reports"
        );
    }
}
