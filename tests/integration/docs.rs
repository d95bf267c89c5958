//! The docs' examples run as tests: every ```console block of the README,
//! `docs/guide.md` and `docs/commands.md` is a command (`$ railmodal …`) and
//! the output it prints. Each shown line must appear in the real output, in
//! order; a line `…` skips any number of lines, and `…` inside a line skips
//! any text. A command written with `> FILE` sends its standard output away
//! (not checked), and what it shows is standard error.
//!
//! `docs/commands.md`, the command reference, is held to clap's help: a
//! `## railmodal NAME` section for every command `railmodal --help` lists and
//! for no other, and in each section exactly the long flags that
//! `railmodal NAME --help` declares.

use std::collections::BTreeSet;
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
fn the_command_reference_examples_print_what_it_shows() {
    check("docs/commands.md");
}

/// What `railmodal ARGS` prints on standard output (clap's help).
fn help(args: &[&str]) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_railmodal"))
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run railmodal {args:?}: {e}"));
    assert_eq!(
        output.status.code(),
        Some(0),
        "railmodal {args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).expect("help is UTF-8")
}

/// The subcommands a `railmodal --help` text lists under `Commands:`, but
/// clap's own `help`.
fn subcommands(help: &str) -> BTreeSet<String> {
    help.lines()
        .skip_while(|line| line.trim_end() != "Commands:")
        .skip(1)
        .take_while(|line| !line.trim().is_empty())
        .filter_map(|line| line.split_whitespace().next())
        .filter(|&name| name != "help")
        .map(str::to_owned)
        .collect()
}

/// Every long flag (`--name`) that `text` mentions: `--` not inside a word
/// or a longer run of dashes, then a lowercase letter.
fn long_flags(text: &str) -> BTreeSet<String> {
    text.match_indices("--")
        .filter(|&(at, _)| !text[..at].ends_with(|c: char| c == '-' || c.is_alphanumeric()))
        .filter_map(|(at, _)| {
            let name: String = text[at + 2..]
                .chars()
                .take_while(|&c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
                .collect();
            let name = name.trim_end_matches('-');
            name.starts_with(|c: char| c.is_ascii_lowercase()).then(|| format!("--{name}"))
        })
        .collect()
}

/// The long flags a subcommand's `--help` declares: its option lines
/// (`      --input <LINK>`, `  -h, --help`), indented less than the
/// descriptions below them, which may mention other flags.
fn declared_flags(help: &str) -> BTreeSet<String> {
    help.lines()
        .filter(|line| {
            let indent = line.len() - line.trim_start().len();
            indent > 0 && indent < 8 && line.trim_start().starts_with('-')
        })
        .flat_map(|line| long_flags(line.split_whitespace().take(2).collect::<Vec<_>>().join(" ").as_str()))
        .collect()
}

/// `docs/commands.md`'s command sections (`## railmodal NAME`, each up to
/// the next `## ` heading) by name, in order, and the text outside them.
fn command_sections() -> (Vec<(String, String)>, String) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("docs/commands.md")).expect("docs/commands.md");
    let mut sections: Vec<(String, String)> = Vec::new();
    let mut outside = String::new();
    let mut current: Option<(String, String)> = None;
    for line in text.lines() {
        if let Some(heading) = line.strip_prefix("## ") {
            sections.extend(current.take());
            if let Some(rest) = heading.strip_prefix("railmodal ") {
                let name = rest.split_whitespace().next().unwrap_or_default().to_owned();
                current = Some((name, String::new()));
                continue;
            }
        }
        let target = match current.as_mut() {
            Some((_, body)) => body,
            None => &mut outside,
        };
        target.push_str(line);
        target.push('\n');
    }
    sections.extend(current);
    (sections, outside)
}

#[test]
fn the_command_reference_has_a_section_for_each_command_and_no_other() {
    let commands = subcommands(&help(&["--help"]));
    assert!(commands.len() >= 10 && commands.contains("respond"), "commands read from --help: {commands:?}");
    let (sections, _) = command_sections();
    let names: Vec<&str> = sections.iter().map(|(name, _)| name.as_str()).collect();
    let documented: BTreeSet<String> = names.iter().map(|&name| name.to_owned()).collect();
    assert_eq!(documented.len(), names.len(), "docs/commands.md has a command's section twice: {names:?}");
    let missing: Vec<&String> = commands.difference(&documented).collect();
    let unknown: Vec<&String> = documented.difference(&commands).collect();
    assert!(
        missing.is_empty() && unknown.is_empty(),
        "docs/commands.md lacks a `## railmodal NAME` section for {missing:?} and has one for {unknown:?}, \
         which `railmodal --help` does not list"
    );
}

#[test]
fn the_command_reference_names_every_flag_of_each_command_and_no_other() {
    let (sections, outside) = command_sections();
    let mut every = BTreeSet::new();
    let mut problems = Vec::new();
    for (name, body) in &sections {
        let declared = declared_flags(&help(&[name.as_str(), "--help"]));
        assert!(declared.contains("--help"), "no option lines read from `railmodal {name} --help`");
        let named = long_flags(body);
        for flag in named.difference(&declared) {
            problems.push(format!("`railmodal {name}` has no {flag}, which its section names"));
        }
        for flag in
            declared.difference(&named).filter(|flag| !["--help", "--version"].contains(&flag.as_str()))
        {
            problems.push(format!("the section of `railmodal {name}` does not name its {flag}"));
        }
        every.extend(declared);
    }
    for flag in long_flags(&outside).difference(&every) {
        problems.push(format!(
            "docs/commands.md names {flag} outside the command sections, a flag of no command"
        ));
    }
    assert!(problems.is_empty(), "docs/commands.md against clap's help:\n{}", problems.join("\n"));
}

#[test]
fn flags_are_read_from_prose_and_from_help_option_lines() {
    assert_eq!(
        long_flags("`--contact one-sided`, --rk45-tolerance; |---|---| --> a--b"),
        BTreeSet::from(["--contact".to_owned(), "--rk45-tolerance".to_owned()])
    );
    let help = "Usage: railmodal x [OPTIONS] --output <OUTPUT>\n\nOptions:\n      --input <LINK>\n          \
                The input (or give --track)\n\n  -h, --help\n          Print help\n";
    assert_eq!(declared_flags(help), BTreeSet::from(["--input".to_owned(), "--help".to_owned()]));
    let top =
        "Commands:\n  check   Validate\n  help    Print this message\n\nOptions:\n  -h, --help  Print help\n";
    assert_eq!(subcommands(top), BTreeSet::from(["check".to_owned()]));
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
