//! Architecture invariant of the library crates' messages: none names a
//! command-line flag. (Their dependencies are checked on `cargo metadata`
//! by the binary's `tests/integration/architecture.rs`.)

/// The string literals of a Rust source (comments skipped, escapes and
/// raw strings followed, a `'"'` char not taken for a string): enough of a
/// lexer for this tree.
fn literals(source: &str) -> Vec<String> {
    let bytes = source.as_bytes();
    let (mut found, mut at) = (Vec::new(), 0);
    while at < bytes.len() {
        match bytes[at] {
            b'/' if bytes.get(at + 1) == Some(&b'/') => {
                at += source[at..].find('\n').unwrap_or(source.len() - at);
            }
            b'\'' if bytes.get(at + 2) == Some(&b'\'') => at += 3,
            b'\'' if bytes.get(at + 1) == Some(&b'\\') => at += 4,
            b'r' if matches!(bytes.get(at + 1), Some(b'"' | b'#'))
                && !bytes[at.saturating_sub(1)].is_ascii_alphanumeric() =>
            {
                let hashes = bytes[at + 1..].iter().take_while(|&&b| b == b'#').count();
                let open = at + 1 + hashes;
                if bytes.get(open) != Some(&b'"') {
                    at += 1;
                    continue;
                }
                let close = format!("\"{}", "#".repeat(hashes));
                let end = source[open + 1..].find(&close).map_or(source.len(), |end| open + 1 + end);
                found.push(source[open + 1..end].to_owned());
                at = end + close.len();
            }
            b'"' => {
                let mut end = at + 1;
                while end < bytes.len() && bytes[end] != b'"' {
                    end += if bytes[end] == b'\\' { 2 } else { 1 };
                }
                found.push(source[at + 1..end.min(source.len())].to_owned());
                at = end + 1;
            }
            _ => at += 1,
        }
    }
    found
}

/// Whether `text` names a command-line flag: `--` then a letter.
fn names_a_flag(text: &str) -> bool {
    text.match_indices("--").any(|(at, _)| text[at + 2..].starts_with(|c: char| c.is_ascii_lowercase()))
}

/// The library crates know no command line: none of their messages names a
/// flag (`--steps`), which Python users would read too; a refusal names a
/// request's field by [`railmodal_report::Field`] and each front end writes
/// it. Regression: 28 messages named flags and `RespondReport::with_names`
/// patched two of them for Python.
#[test]
fn no_library_message_names_a_command_line_flag() {
    fn sources(directory: &std::path::Path, found: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(directory).expect("a source directory").flatten() {
            let path = entry.path();
            if path.is_dir() {
                sources(&path, found);
            } else if path.extension().is_some_and(|ext| ext == "rs") {
                found.push(path);
            }
        }
    }
    assert!(names_a_flag("give --steps 2") && !names_a_flag("a -- b") && !names_a_flag("x--1"));
    let sample = "let a = \"one\\\" --x\"; // \"--y\"\nlet b = '\"'; let c = r#\"--z \"q\"\"#;\nlet d = \"two\n --w\";";
    assert_eq!(literals(sample), ["one\\\" --x", "--z \"q\"", "two\n --w"]);
    let crates = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut offending = Vec::new();
    // Every library crate, so that a new one is checked without being named.
    let mut libraries: Vec<std::path::PathBuf> = std::fs::read_dir(&crates)
        .expect("the crates folder")
        .map(|entry| entry.expect("an entry").path())
        .filter(|path| path.join("Cargo.toml").is_file())
        .collect();
    libraries.sort();
    assert!(libraries.len() >= 10 && libraries.iter().any(|path| path.ends_with("output")), "{libraries:?}");
    for library in libraries {
        let mut files = Vec::new();
        sources(&library.join("src"), &mut files);
        assert!(!files.is_empty(), "{} has sources", library.display());
        for file in files {
            let text = std::fs::read_to_string(&file).expect("a source");
            // Unit tests may speak of flags; only what ships counts.
            let shipped = text.split("#[cfg(test)]").next().unwrap_or_default();
            for literal in literals(shipped).into_iter().filter(|literal| names_a_flag(literal)) {
                offending.push(format!("{}: {literal:?}", file.display()));
            }
        }
    }
    assert!(offending.is_empty(), "library messages naming flags:\n{}", offending.join("\n"));
}
