//! The docs' examples run as tests: every ```console block of the README and
//! of `docs/guide.md` is a command (`$ railmodal …`) and the output it
//! prints. Each shown line must appear in the real output, in order; a line
//! `…` skips any number of lines, and `…` inside a line skips any text. A
//! command written with `> FILE` sends its standard output away (not
//! checked), and what it shows is standard error.

use std::path::Path;
use std::process::Command;

struct Example {
    file: &'static str,
    line: usize,
    command: String,
    expected: Vec<String>,
}

fn examples(file: &'static str) -> Vec<Example> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
    let mut list = Vec::new();
    let mut block: Option<Vec<(usize, String)>> = None;
    for (index, line) in text.lines().enumerate() {
        match (&mut block, line.trim_end()) {
            (None, "```console") => block = Some(Vec::new()),
            (Some(lines), "```") => {
                let mut current: Option<Example> = None;
                for (number, line) in lines.drain(..) {
                    if let Some(command) = line.strip_prefix("$ ") {
                        list.extend(current.take());
                        current = Some(Example {
                            file,
                            line: number + 1,
                            command: command.to_owned(),
                            expected: Vec::new(),
                        });
                    } else if let Some(example) = current.as_mut() {
                        example.expected.push(line);
                    }
                }
                list.extend(current);
                block = None;
            }
            (Some(lines), _) => lines.push((index, line.to_owned())),
            (None, _) => {}
        }
    }
    list
}

/// Whether `actual` matches `pattern`, where `…` stands for any text.
fn line_matches(pattern: &str, actual: &str) -> bool {
    let pattern = pattern.trim_end();
    let actual = actual.trim_end();
    if pattern.is_empty() {
        return actual.is_empty();
    }
    let parts: Vec<&str> = pattern.split('…').collect();
    let mut rest = actual;
    for (index, part) in parts.iter().enumerate() {
        if index == 0 {
            let Some(tail) = rest.strip_prefix(part) else { return false };
            rest = tail;
        } else if index == parts.len() - 1 {
            return rest.ends_with(part);
        } else {
            match rest.find(part) {
                Some(at) => rest = &rest[at + part.len()..],
                None => return false,
            }
        }
    }
    rest.is_empty()
}

fn run(example: &Example) -> Result<(), String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (command, redirected) = match example.command.split_once(" > ") {
        Some((command, _)) => (command, true),
        None => (example.command.as_str(), false),
    };
    let mut words = command.split_whitespace();
    if words.next() != Some("railmodal") {
        return Err("an example command must start with `railmodal`".to_owned());
    }
    let output = Command::new(env!("CARGO_BIN_EXE_railmodal"))
        .args(words)
        .current_dir(root)
        .env_remove("RUST_BACKTRACE")
        .output()
        .map_err(|e| format!("cannot run: {e}"))?;
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    let shown = if redirected { stderr.to_string() } else { format!("{stdout}{stderr}") };
    let expects_error = example.expected.iter().any(|line| line.starts_with("error:"));
    let status = output.status.code();
    if expects_error != (status == Some(2)) || (!expects_error && status != Some(0)) {
        return Err(format!("exit status {status:?}; output:\n{shown}"));
    }
    let actual: Vec<&str> = shown.lines().collect();
    let mut next = 0;
    for expected in &example.expected {
        if expected.trim() == "…" {
            continue;
        }
        match (next..actual.len()).find(|&i| line_matches(expected, actual[i])) {
            Some(found) => next = found + 1,
            None => {
                return Err(format!(
                    "no line after line {next} of the output matches\n    {expected}\noutput:\n{shown}"
                ));
            }
        }
    }
    Ok(())
}

fn check(file: &'static str) {
    let list = examples(file);
    assert!(!list.is_empty(), "{file} has no console examples");
    let failures: Vec<String> = list
        .iter()
        .filter_map(|example| {
            run(example)
                .err()
                .map(|why| format!("{}:{}: `{}`: {why}", example.file, example.line, example.command))
        })
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} examples failed:\n\n{}",
        failures.len(),
        list.len(),
        failures.join("\n\n")
    );
}

#[test]
fn the_readme_examples_print_what_the_readme_shows() {
    check("README.md");
}

#[test]
fn the_guide_examples_print_what_the_guide_shows() {
    check("docs/guide.md");
}

#[test]
fn ellipses_match_any_text() {
    assert!(line_matches("a … c", "a b c"));
    assert!(line_matches("t = 0 … 30 s", "t = 0 … 30 s"));
    assert!(line_matches("abc", "abc  "));
    assert!(!line_matches("abc", "abd"));
    assert!(!line_matches("a … c", "a b d"));
    assert!(line_matches("largest … within", "largest 1e-8 (x) within"));
}
