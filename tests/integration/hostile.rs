//! Property tests of the command line against a hostile user (`just fuzz`
//! runs them with many cases): outputs onto whatever a path can name
//! (symbolic links, chains and loops of them, hard links, files of any
//! mode, devices, directories, missing directories), and names holding
//! anything a file can (control characters, LaTeX's specials, line breaks,
//! escape sequences) in models and in file names.
//!
//! Each case states what the physical file system must look like after the
//! run, from the layout alone, and compares.

use std::collections::BTreeMap;
use std::os::unix::fs::{MetadataExt as _, PermissionsExt as _};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use proptest::prelude::*;

use crate::support::{Run, fresh_directory, model_fixture, railmodal};

fn config() -> ProptestConfig {
    let mut config = ProptestConfig::default();
    // Each case runs the binary: a few dozen by default, `just fuzz` more.
    if std::env::var_os("PROPTEST_CASES").is_none() {
        config.cases = 24;
    }
    config
}

/// Text a terminal shows as it is: no control character but the line break
/// and the tab.
fn terminal_safe(text: &str) -> Result<(), String> {
    match text.chars().find(|&c| c.is_control() && c != '\n' && c != '\t') {
        Some(c) => Err(format!("raw control character U+{:04X} in {text:?}", u32::from(c))),
        None => Ok(()),
    }
}

/// A file name's characters: ordinary ones, and those a hostile name uses.
fn file_name() -> impl Strategy<Value = String> {
    let character = prop_oneof![
        4 => proptest::char::range('a', 'z'),
        1 => proptest::sample::select(vec![' ', '-', '.', '_', '\n', '\r', '\t', '\u{1b}', '\u{7}', '\u{7f}',
            '\u{9b}', '\u{202e}', 'é', 'ψ', '%', '\\', '"', '\'', '$', '*', '~']),
    ];
    proptest::collection::vec(character, 1..12)
        // `.` and `..` name directories; every other name can be a file.
        .prop_map(|chars| format!("f{}", chars.into_iter().collect::<String>()))
}

/// What a destination path names before the run.
#[derive(Clone, Debug)]
enum Layout {
    /// Nothing yet.
    Missing,
    /// A regular file with these permission bits.
    File(u32),
    /// A regular file with a second name (a hard link).
    HardLinked,
    /// A chain of this many symbolic links (relative or absolute) to what
    /// the inner layout is.
    Links(usize, bool, Box<Layout>),
    /// Two links naming each other.
    Loop,
    /// A directory.
    Directory,
    /// A name in a directory that does not exist.
    MissingDirectory,
    /// The null device.
    DevNull,
}

fn layout() -> impl Strategy<Value = Layout> {
    let leaf = prop_oneof![
        3 => Just(Layout::Missing),
        3 => proptest::sample::select(vec![0o600, 0o644, 0o640, 0o444, 0o755]).prop_map(Layout::File),
        1 => Just(Layout::HardLinked),
        1 => Just(Layout::Directory),
        1 => Just(Layout::MissingDirectory),
        1 => Just(Layout::DevNull),
        1 => Just(Layout::Loop),
    ];
    leaf.prop_recursive(2, 4, 1, |inner| {
        (1..4usize, any::<bool>(), inner)
            .prop_map(|(count, absolute, inner)| Layout::Links(count, absolute, Box::new(inner)))
    })
}

/// What the run must leave at the destination.
#[derive(Debug, PartialEq)]
enum Expected {
    /// The output written to this file (the final target of the links).
    Written(PathBuf),
    /// The output written into a device.
    Device,
    /// The run refused: nothing changed.
    Refused,
}

/// Builds `layout` at `path` (inside `directory`) and says what a write to
/// `path` must do.
fn build(layout: &Layout, directory: &Path, path: &Path) -> Expected {
    match layout {
        Layout::Missing => Expected::Written(path.to_owned()),
        Layout::File(mode) => {
            std::fs::write(path, "old contents\n").expect("seed");
            std::fs::set_permissions(path, std::fs::Permissions::from_mode(*mode)).expect("chmod");
            Expected::Written(path.to_owned())
        }
        Layout::HardLinked => {
            std::fs::write(path, "old contents\n").expect("seed");
            std::fs::hard_link(path, unique(directory, "other-name")).expect("hard link");
            Expected::Written(path.to_owned())
        }
        Layout::Links(count, absolute, inner) => {
            let mut names = vec![path.to_owned()];
            names.extend((1..*count).map(|_| unique(directory, "link")));
            let last = unique(directory, "target");
            let expected = build(inner, directory, &last);
            names.push(last);
            for pair in names.windows(2) {
                let to = if *absolute {
                    pair[1].clone()
                } else {
                    PathBuf::from(pair[1].file_name().expect("a name"))
                };
                std::os::unix::fs::symlink(to, &pair[0]).expect("symlink");
            }
            expected
        }
        Layout::Loop => {
            let other = unique(directory, "loop");
            std::os::unix::fs::symlink(&other, path).expect("symlink");
            std::os::unix::fs::symlink(path, &other).expect("symlink");
            Expected::Refused
        }
        Layout::Directory => {
            std::fs::create_dir(path).expect("directory");
            Expected::Refused
        }
        Layout::MissingDirectory => {
            // The path itself stays as given (`directory/name`); only a
            // link can lead into a missing directory, and at the top level
            // the name is made to: a link to `missing/…`.
            std::os::unix::fs::symlink(directory.join("no-such-directory").join("file"), path)
                .expect("symlink");
            Expected::Refused
        }
        Layout::DevNull => {
            std::os::unix::fs::symlink("/dev/null", path).expect("symlink");
            Expected::Device
        }
    }
}

fn unique(directory: &Path, stem: &str) -> PathBuf {
    static COUNTER: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    directory.join(format!("{stem}-{n}"))
}

/// Everything in a directory, as the comparison needs it: each entry's
/// kind, permission bits, inode and contents (a link's target text).
fn snapshot(directory: &Path) -> BTreeMap<PathBuf, String> {
    let mut entries = BTreeMap::new();
    for entry in std::fs::read_dir(directory).expect("list") {
        let path = entry.expect("entry").path();
        let metadata = std::fs::symlink_metadata(&path).expect("metadata");
        let what = if metadata.file_type().is_symlink() {
            format!("link to {:?}", std::fs::read_link(&path).expect("read link"))
        } else if metadata.is_dir() {
            format!("directory {:o}", metadata.mode() & 0o7777)
        } else {
            format!(
                "file {:o} inode {} {:?}",
                metadata.mode() & 0o7777,
                metadata.ino(),
                std::fs::read(&path).expect("read")
            )
        };
        entries.insert(path, what);
    }
    entries
}

/// The sweep every case writes: small, and its bytes known from a run to
/// standard output.
fn sweep_args() -> Vec<String> {
    ["sweep", &model_fixture("quarter"), "--parameter", "k", "--from", "1000", "--to", "3000", "--steps", "5"]
        .map(str::to_owned)
        .to_vec()
}

fn reference_table() -> &'static str {
    static TABLE: OnceLock<String> = OnceLock::new();
    TABLE.get_or_init(|| {
        let run = railmodal(sweep_args());
        assert_eq!(run.status, Some(0), "{}", run.stderr);
        run.stdout
    })
}

/// What a written output must hold.
type Contents<'a> = &'a dyn Fn(&[u8]) -> bool;

/// Checks that a successful run wrote each output where its layout says,
/// and changed nothing else in `directory`.
fn judge(
    run: &Run,
    outputs: &[(&Expected, Contents<'_>)],
    before: &BTreeMap<PathBuf, String>,
    after: &BTreeMap<PathBuf, String>,
) -> Result<(), String> {
    terminal_safe(&run.stderr)?;
    terminal_safe(&run.stdout)?;
    let mut targets = Vec::new();
    for (expected, contents) in outputs {
        match expected {
            Expected::Refused => return Err("judged a refused output as written".into()),
            Expected::Device => {
                let null = std::fs::metadata("/dev/null").map_err(|e| e.to_string())?;
                if !std::os::unix::fs::FileTypeExt::is_char_device(&null.file_type()) {
                    return Err("/dev/null is no longer a device".into());
                }
            }
            Expected::Written(target) => {
                let bytes = std::fs::read(target).map_err(|e| format!("{target:?}: {e}"))?;
                if !contents(&bytes) {
                    return Err(format!(
                        "{target:?} does not hold the output: {:?}",
                        String::from_utf8_lossy(&bytes)
                    ));
                }
                targets.push(target);
            }
        }
    }
    // Every other entry as it was (links still links to the same text);
    // a replaced file keeps its kind and mode, and a file's other hard
    // link shares its inode (so it sees the new contents).
    let kind_and_mode = |text: &str| text.split(' ').take(2).collect::<Vec<_>>().join(" ");
    for (path, was) in before {
        let now = after.get(path).ok_or_else(|| format!("{path:?} disappeared"))?;
        let replaced = targets.contains(&path);
        if replaced && kind_and_mode(was) != kind_and_mode(now) {
            return Err(format!("{path:?} changed from {was} to {now}"));
        }
        if !replaced && was != now && !targets.iter().any(|target| shares_inode(now, target)) {
            return Err(format!("{path:?} changed from {was} to {now}"));
        }
    }
    for path in after.keys() {
        if !before.contains_key(path) && !targets.contains(&path) {
            return Err(format!("{path:?} was left behind"));
        }
    }
    Ok(())
}

/// Whether a file's snapshot line names the inode `target` has (its other
/// name, which must see the new contents).
fn shares_inode(line: &str, target: &Path) -> bool {
    std::fs::metadata(target).is_ok_and(|metadata| line.contains(&format!(" inode {} ", metadata.ino())))
}

proptest! {
    #![proptest_config(config())]

    /// `sweep --output A --plot B.svg` onto any two layouts: both written
    /// or, where either cannot be, neither touched and a clear error.
    #[test]
    fn outputs_land_on_what_the_path_names_or_nothing_changes(
        table_layout in layout(),
        plot_layout in layout(),
        table_name in file_name(),
        plot_name in file_name(),
    ) {
        let directory = fresh_directory("hostile-output");
        let table_path = directory.join(&table_name);
        let plot_path = directory.join(format!("{plot_name}.svg"));
        let table = build(&table_layout, &directory, &table_path);
        let plot = build(&plot_layout, &directory, &plot_path);
        let before = snapshot(&directory);
        let mut args = sweep_args();
        args.extend(["--output".into(), table_path.display().to_string()]);
        args.extend(["--plot".into(), plot_path.display().to_string()]);
        let run = railmodal(&args);
        let after = snapshot(&directory);
        if table == Expected::Refused || plot == Expected::Refused {
            prop_assert_eq!(run.status, Some(2), "{}", run.stderr);
            prop_assert!(run.stderr.starts_with("error: cannot write `"), "{}", run.stderr);
            prop_assert!(terminal_safe(&run.stderr).is_ok(), "{:?}", run.stderr);
            prop_assert_eq!(&before, &after, "a refused run changed the directory");
        } else {
            prop_assert_eq!(run.status, Some(0), "{}", run.stderr);
            let table_ok = |bytes: &[u8]| bytes == reference_table().as_bytes();
            let svg_ok = |bytes: &[u8]| bytes.starts_with(b"<svg") && bytes.ends_with(b"</svg>\n");
            if let Err(wrong) = judge(&run, &[(&table, &table_ok), (&plot, &svg_ok)], &before, &after) {
                prop_assert!(false, "{}", wrong);
            }
        }
        std::fs::remove_dir_all(&directory).expect("clean up");
    }
}

/// A name's characters: ordinary ones, LaTeX's specials, quotes, line
/// breaks, escape sequences, bidirectional controls, letters beyond ASCII
/// and a combining mark (not a letter).
fn name() -> impl Strategy<Value = String> {
    let character = prop_oneof![
        4 => proptest::char::range('a', 'z'),
        1 => proptest::char::range('0', '9'),
        2 => proptest::sample::select(vec![
            '_', '-', ' ', '\\', '&', '%', '$', '#', '{', '}', '~', '^', '"', '\'', '\n', '\r', '\t', '\0',
            '\u{1b}', '\u{7}', '\u{7f}', '\u{85}', '\u{9b}', '\u{202e}', '\u{2066}', 'é', 'ψ', 'ǅ', '\u{301}',
            '🚃', '.', ':', ',',
        ]),
    ];
    prop_oneof![
        8 => proptest::collection::vec(character, 0..10).prop_map(|chars| chars.into_iter().collect()),
        // Names the model already has, or reserves.
        1 => proptest::sample::select(vec!["t", "m", "k", "b", "k1", "k4", "plate", "g", "_", "-"])
            .prop_map(str::to_owned),
    ]
}

/// Where the hostile name goes in the quarter model.
#[derive(Clone, Copy, Debug)]
enum Site {
    ModelName,
    Body,
    Link,
    Parameter,
}

/// The names of the quarter model, each unique across kinds.
const QUARTER_NAMES: [&str; 8] = ["m", "k", "b", "plate", "k1", "k2", "k3", "k4"];

/// Whether the model's rules accept `name` at `site`, stated here from
/// docs/format.md: free text without control or bidirectional characters;
/// identifiers of letters, digits, `_` and `-` (a parameter starting with a
/// letter or `_`, and no `-`), never `t`, unique across kinds.
fn acceptable(site: Site, name: &str) -> bool {
    let controls = |c: char| c.is_control() || matches!(c, '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}');
    let renamed = match site {
        Site::ModelName => return !name.chars().any(controls),
        Site::Body => "plate",
        Site::Link => "k1",
        Site::Parameter => "k",
    };
    let characters = match site {
        Site::Parameter => {
            name.chars().next().is_some_and(|c| c.is_alphabetic() || c == '_')
                && name.chars().all(|c| c.is_alphanumeric() || c == '_')
        }
        _ => !name.is_empty() && name.chars().all(|c| c.is_alphanumeric() || c == '_' || c == '-'),
    };
    characters && name != "t" && (name == renamed || !QUARTER_NAMES.contains(&name))
}

/// `name` as a RON string literal: quotes and backslashes escaped, control
/// characters written raw or as `\u{…}` escapes.
fn ron_string(name: &str, raw: bool) -> String {
    let mut out = String::from('"');
    for c in name.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() && !raw => out.push_str(&format!("\\u{{{:x}}}", u32::from(c))),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The quarter model with `name` at `site`.
fn quarter_named(site: Site, name: &str, raw: bool) -> String {
    let text = std::fs::read_to_string(model_fixture("quarter")).expect("the fixture");
    let literal = ron_string(name, raw);
    match site {
        Site::ModelName => text.replacen("\"quarter model\"", &literal, 1),
        Site::Body => text.replace("\"plate\"", &literal),
        Site::Link => text.replacen("\"k1\"", &literal, 1),
        Site::Parameter => text.replace("\"k\"", &literal),
    }
}

/// A LaTeX text's structure: on every line outside comments, the
/// characters that mean something to TeX, once the escapes railmodal writes
/// for them are taken out. A name escaped right leaves the structure as it
/// was; one that is not adds an `&`, a `%`, a `{`, …
fn latex_structure(text: &str) -> Vec<String> {
    const ESCAPES: [&str; 10] = [
        "\\textbackslash{}",
        "\\textasciitilde{}",
        "\\textasciicircum{}",
        "\\&",
        "\\%",
        "\\$",
        "\\#",
        "\\_",
        "\\{",
        "\\}",
    ];
    text.lines()
        .filter(|line| !line.starts_with('%'))
        .map(|line| {
            let line = ESCAPES.iter().fold(line.to_owned(), |line, escape| line.replace(escape, ""));
            line.chars().filter(|c| "\\&%$#_{}^~".contains(*c)).collect()
        })
        .collect()
}

fn reference_latex() -> &'static [String] {
    static LATEX: OnceLock<Vec<String>> = OnceLock::new();
    LATEX.get_or_init(|| {
        let run = railmodal(["modes", &model_fixture("quarter"), "--format", "latex"]);
        assert_eq!(run.status, Some(0), "{}", run.stderr);
        latex_structure(&run.stdout)
    })
}

proptest! {
    #![proptest_config(config())]

    /// A name is refused where the rules say, with a located message a
    /// terminal shows as it is; accepted, it reaches every format intact
    /// (JSON gives it back exactly) and harmless (LaTeX keeps its
    /// structure, text has no control characters).
    #[test]
    fn any_name_is_refused_with_its_location_or_printed_safely(
        site in proptest::sample::select(vec![Site::ModelName, Site::Body, Site::Link, Site::Parameter]),
        name in name(),
        raw in any::<bool>(),
        file in file_name(),
    ) {
        let directory = fresh_directory("hostile-name");
        let path = directory.join(format!("{file}.ron"));
        std::fs::write(&path, quarter_named(site, &name, raw)).expect("write the model");
        let model = path.display().to_string();
        let check = railmodal(["check", &model]);
        prop_assert!(terminal_safe(&check.stdout).and(terminal_safe(&check.stderr)).is_ok(), "{:?}", check);
        if !acceptable(site, &name) {
            prop_assert_eq!(check.status, Some(2), "accepted {:?} at {:?}: {}", name, site, check.stdout);
            // Located in the file, whatever its name holds.
            let shown = railmodal_report::diagnostic::visible_line(&model).into_owned();
            prop_assert!(check.stderr.contains(&format!("--> {shown}:")), "{}", check.stderr);
        } else {
            prop_assert_eq!(check.status, Some(0), "refused {:?} at {:?}: {}", name, site, check.stderr);
            let latex = railmodal(["modes", &model, "--format", "latex"]);
            prop_assert_eq!(latex.status, Some(0), "{}", latex.stderr);
            prop_assert!(terminal_safe(&latex.stdout).is_ok(), "{:?}", latex.stdout);
            prop_assert_eq!(latex_structure(&latex.stdout), reference_latex(), "{}", latex.stdout);
            let json = railmodal(["modes", &model, "--format", "json"]);
            let value: serde_json::Value = serde_json::from_str(&json.stdout).expect("JSON");
            match site {
                Site::ModelName => prop_assert_eq!(value["model"].as_str(), Some(name.as_str())),
                Site::Body => {
                    let dof = format!("{name}.bounce");
                    prop_assert_eq!(value["dofs"][0].as_str(), Some(dof.as_str()));
                }
                Site::Link | Site::Parameter => {}
            }
            let text = railmodal(["modes", &model]);
            prop_assert!(terminal_safe(&text.stdout).is_ok(), "{:?}", text.stdout);
        }
        std::fs::remove_dir_all(&directory).expect("clean up");
    }
}
