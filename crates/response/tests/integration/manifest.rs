//! Architecture invariants of the response contract, read from the
//! manifests: `railmodal-response` depends on `railmodal-assembly` and
//! `railmodal-model` only (no response path, no eigen solver), and
//! `railmodal-assembly` knows nothing of responses.

fn dependencies(manifest: &str) -> Vec<String> {
    let mut section = String::new();
    let mut names = Vec::new();
    for line in manifest.lines().map(str::trim) {
        if line.starts_with('[') {
            section = line.to_owned();
        } else if section == "[dependencies]" && line.starts_with("railmodal-") {
            names.push(line.split(['.', ' ', '=']).next().unwrap_or_default().to_owned());
        }
    }
    names
}

#[test]
fn the_response_contract_sits_between_assembly_and_the_response_paths() {
    let own = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml")).expect("manifest");
    let mut ours = dependencies(&own);
    ours.sort();
    assert_eq!(ours, ["railmodal-assembly", "railmodal-model"]);
    let assembly = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../assembly/Cargo.toml"))
        .expect("assembly manifest");
    assert_eq!(dependencies(&assembly), ["railmodal-model"], "assembly depends on the model only");
}
