//! Output files written all or nothing.
//!
//! Architecture invariant: an output file is either the complete result of
//! a successful run or untouched. The destination is checked before any
//! work is done, the contents are written to a temporary file in the same
//! directory (built in memory, or streamed), and every output of the run is
//! renamed over its destination only once all are complete, so an
//! interrupted or failed run never leaves half a file or clobbers an
//! existing one.
//!
//! Not the `tempfile` crate: its temporaries either have a name from the
//! start (left behind by SIGKILL) or never get one (`tempfile()`), and
//! this needs a file with no name that is named at commit (Linux's
//! `O_TMPFILE` and `linkat`), besides what a destination is kept as (links,
//! permissions, owner, other hard links, devices written into).

use std::fs::File;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use railmodal_report::io_reason;

use crate::OutputError;
use crate::writeback::Writeback;

/// Fails early, before any computation, if `path` cannot be the name of a
/// new or replaced file: it is a directory, a loop of symbolic links, one
/// of the files the run has read, or the directory of the file it finally
/// names (through its links) is missing. Called once the inputs are read.
pub fn check_destination(path: &Path) -> Result<(), OutputError> {
    let failure = |reason: &str| OutputError::Write { path: path.to_owned(), reason: reason.to_owned() };
    if path.file_name().is_none() || path.is_dir() {
        return Err(failure("it is a directory, not a file name"));
    }
    let (target, metadata) = destination(path).map_err(failure)?;
    refuse_an_input(path, metadata.as_ref())?;
    let directory = directory_of(&target);
    if !directory.is_dir() {
        return Err(failure(&format!("the directory `{}` does not exist", crate::shown(directory))));
    }
    Ok(())
}

/// The files this run reads, each with what it is to the run: no output
/// may be written over one ([`refuse_an_input`]).
static INPUTS: std::sync::Mutex<Vec<Input>> = std::sync::Mutex::new(Vec::new());

struct Input {
    path: PathBuf,
    role: &'static str,
    /// Device and inode (Unix); elsewhere the canonical path.
    identity: Identity,
}

#[cfg(unix)]
type Identity = (u64, u64);
#[cfg(not(unix))]
type Identity = PathBuf;

#[cfg(unix)]
fn identity(_: &Path, metadata: &std::fs::Metadata) -> Option<Identity> {
    use std::os::unix::fs::MetadataExt as _;
    Some((metadata.dev(), metadata.ino()))
}

#[cfg(not(unix))]
fn identity(path: &Path, _: &std::fs::Metadata) -> Option<Identity> {
    std::fs::canonicalize(path).ok()
}

/// Notes that the run reads `path` (`role`: "the model file", ...), so
/// that no output replaces it. Only a regular file can be lost so: a
/// device such as `/dev/stdin` may be read and written by one run.
pub fn note_input(path: &Path, role: &'static str) {
    let Ok(metadata) = std::fs::metadata(path) else { return };
    if !metadata.is_file() {
        return;
    }
    if let (Some(identity), Ok(mut inputs)) = (identity(path, &metadata), INPUTS.lock()) {
        inputs.push(Input { path: path.to_owned(), role, identity });
    }
}

/// Refuses a destination that is one of the run's inputs (the same file,
/// by device and inode: through a symbolic or hard link too), before a
/// byte of it is replaced. Regression: `respond quarter.ron wedge.ron
/// --output quarter.ron` succeeded and destroyed the model.
fn refuse_an_input(path: &Path, metadata: Option<&std::fs::Metadata>) -> Result<(), OutputError> {
    let Some(metadata) = metadata.filter(|metadata| metadata.is_file()) else { return Ok(()) };
    let Some(identity) = identity(path, metadata) else { return Ok(()) };
    let Ok(inputs) = INPUTS.lock() else { return Ok(()) };
    match inputs.iter().find(|input| input.identity == identity) {
        Some(input) => Err(OutputError::Write {
            path: path.to_owned(),
            reason: format!(
                "it is {} this run reads (`{}`): writing the output there would destroy it; name another file",
                input.role,
                crate::shown(&input.path)
            ),
        }),
        None => Ok(()),
    }
}

/// [`check_destination`] for a plot: the figure is SVG, so the name must say
/// so (an SVG written into `p.png` opens as a broken image).
pub fn check_plot_destination(path: &Path) -> Result<(), OutputError> {
    check_destination(path)?;
    match path.extension().and_then(|extension| extension.to_str()) {
        Some(extension) if extension.eq_ignore_ascii_case("svg") => Ok(()),
        _ => Err(OutputError::Write {
            path: path.to_owned(),
            reason: "plots are SVG: name the file with the extension `.svg`".to_owned(),
        }),
    }
}

fn directory_of(path: &Path) -> &Path {
    match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    }
}

/// Writes `contents` to `path` through a temporary file and a rename
/// ([`Staged`]).
#[cfg(test)]
pub(crate) fn write_atomically(path: &Path, contents: &[u8]) -> Result<(), OutputError> {
    let mut staged = Staged::create(path)?;
    staged.write_all(contents)?;
    staged.finish()?.commit()
}

/// Named temporaries being written (where the file system cannot keep one
/// without a name) and spill files that keep their name: removed by
/// [`remove_temporaries`] when a signal ends the process.
static TEMPORARIES: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());

/// Removes `temporary` if a signal ends the run ([`remove_temporaries`]).
pub(crate) fn register(temporary: &Path) {
    if let Ok(mut list) = TEMPORARIES.lock() {
        list.push(temporary.to_owned());
    }
}

/// [`register`] undone: the file is gone or has become an output.
pub(crate) fn unregister(temporary: &Path) {
    if let Ok(mut list) = TEMPORARIES.lock() {
        list.retain(|path| path != temporary);
    }
}

/// Removes every named temporary of the outputs being written (and the
/// spill files that keep a name): for a front end's signal handler, just
/// before the process exits, so that a run ended by a signal leaves every
/// destination as it was and nothing beside it. A temporary kept without a
/// name ([`Staged`], Linux) needs none of this: whatever ends the process,
/// SIGKILL and an abort included, the kernel frees it. The outputs being
/// written cannot be finished afterwards.
pub fn remove_temporaries() {
    if let Ok(list) = TEMPORARIES.lock() {
        for path in list.iter() {
            let _ = std::fs::remove_file(path);
        }
    }
}

/// `{prefix}{16 hex digits}{suffix}`, the digits from a hash keyed by the
/// system's randomness (std's `RandomState`): another user cannot know the
/// name in advance to plant a link there.
fn unpredictable_name(prefix: &str, suffix: &str) -> String {
    use std::hash::{BuildHasher as _, Hasher as _};
    static DRAWN: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let mut hasher = std::collections::hash_map::RandomState::new().build_hasher();
    hasher.write_u64(DRAWN.fetch_add(1, std::sync::atomic::Ordering::Relaxed));
    hasher.write_u32(std::process::id());
    let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap_or_default();
    hasher.write_u128(now.as_nanos());
    format!("{prefix}{:016x}{suffix}", hasher.finish())
}

/// A new file in `directory`, created exclusively (`O_CREAT | O_EXCL`,
/// which follows no link, so a planted symbolic or hard link is an
/// existing name, never written through) under an unpredictable name,
/// open for reading and writing.
pub(crate) fn create_exclusive(
    directory: &Path,
    prefix: &str,
    suffix: &str,
) -> std::io::Result<(File, PathBuf)> {
    let mut last = None;
    for _ in 0..64 {
        let path = directory.join(unpredictable_name(prefix, suffix));
        match std::fs::OpenOptions::new().read(true).write(true).create_new(true).open(&path) {
            Ok(file) => return Ok((file, path)),
            Err(error) if error.kind() == std::io::ErrorKind::AlreadyExists => last = Some(error),
            Err(error) => return Err(error),
        }
    }
    Err(last.unwrap_or_else(|| std::io::Error::from(std::io::ErrorKind::AlreadyExists)))
}

/// A file with no name in `directory` (Linux's `O_TMPFILE`), given one only
/// when the run's outputs are complete ([`link_into`]); `None` where the
/// file system cannot make one, or where `/proc` is missing and it could
/// not be named later.
#[cfg(target_os = "linux")]
fn create_unnamed(directory: &Path) -> Option<File> {
    use std::os::unix::fs::OpenOptionsExt as _;
    #[cfg(test)]
    if NAMED_ONLY.with(std::cell::Cell::get) {
        return None;
    }
    if !Path::new("/proc/self/fd").is_dir() {
        return None;
    }
    std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .custom_flags(libc::O_TMPFILE)
        .mode(0o666)
        .open(directory)
        .ok()
}

#[cfg(not(target_os = "linux"))]
fn create_unnamed(_: &Path) -> Option<File> {
    None
}

#[cfg(test)]
thread_local! {
    /// Tests of the named route on a platform that has the unnamed one.
    static NAMED_ONLY: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Gives an unnamed file ([`create_unnamed`]) an unpredictable name in
/// `directory`: a hard link made from `/proc/self/fd/N`, which needs no
/// privilege (linking the descriptor itself, `AT_EMPTY_PATH`, does). The
/// link fails rather than replace anything, so a planted name is skipped.
#[cfg(target_os = "linux")]
fn link_into(file: &File, directory: &Path, prefix: &str) -> std::io::Result<PathBuf> {
    use std::os::fd::AsRawFd as _;
    let source = format!("/proc/self/fd/{}", file.as_raw_fd());
    for _ in 0..64 {
        let path = directory.join(unpredictable_name(prefix, ".partial"));
        let linked = nix::unistd::linkat(
            nix::fcntl::AT_FDCWD,
            source.as_str(),
            nix::fcntl::AT_FDCWD,
            &path,
            nix::fcntl::AtFlags::AT_SYMLINK_FOLLOW,
        );
        match linked {
            Ok(()) => return Ok(path),
            Err(nix::errno::Errno::EEXIST) => {}
            Err(errno) => return Err(std::io::Error::from(errno)),
        }
    }
    Err(std::io::Error::from(std::io::ErrorKind::AlreadyExists))
}

#[cfg(not(target_os = "linux"))]
fn link_into(_: &File, _: &Path, _: &str) -> std::io::Result<PathBuf> {
    unreachable!("no file is created without a name here")
}

/// Where an output's bytes wait for the run's other outputs.
#[derive(Debug)]
enum Temporary {
    /// A file with no name (Linux): nothing is left behind, whatever ends
    /// the run; linked beside the target at commit.
    Unnamed,
    /// A file created exclusively under an unpredictable name beside the
    /// target, removed on an error or a signal.
    Named(PathBuf),
}

/// An output file being written: a temporary beside its target, renamed
/// over it only by [`Ready::commit`], so that a run's outputs appear all
/// together or not at all. Dropped before that (an error, a panic), the
/// temporary is removed and the target is untouched. Where the platform
/// allows, the temporary has no name until then (Linux's `O_TMPFILE`); the
/// name it is given, and the name elsewhere, is unpredictable and created
/// exclusively, so no one can plant a link to be written through.
///
/// What `path` names is kept for what it is: a symbolic link stays a link
/// and its target is replaced; an existing file keeps its permissions and,
/// where the user may give it (root, or a group of the user's), its owner
/// and group; a file with other hard links keeps its inode: the complete
/// temporary is copied into it at commit (so its other names see the new
/// contents; that copy, unlike a rename, is not atomic); a
/// destination that is not a regular file (a device such as `/dev/null`, a
/// FIFO) is written into directly, since renaming over it would replace the
/// device node with a plain file — only such a destination can be left
/// part-written, by an I/O error. A destination that is one of the run's
/// input files is refused ([`note_input`]).
pub struct Staged {
    path: PathBuf,
    target: PathBuf,
    /// `None` when writing straight into a device or FIFO.
    temporary: Option<Temporary>,
    permissions: Option<std::fs::Permissions>,
    /// The existing target's owner and group (Unix).
    owner: Option<(u32, u32)>,
    /// The existing target has other hard links.
    linked: bool,
    file: std::io::BufWriter<Writeback>,
}

impl std::fmt::Debug for Staged {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Staged")
            .field("path", &self.path)
            .field("target", &self.target)
            .field("temporary", &self.temporary)
            .finish_non_exhaustive()
    }
}

/// A complete temporary, waiting for the run's other outputs.
#[derive(Debug)]
pub struct Ready {
    target: PathBuf,
    path: PathBuf,
    temporary: Option<Temporary>,
    linked: bool,
    /// The temporary, open: an unnamed one lives only as long as this.
    file: Option<File>,
}

/// The owner, the group and whether other hard links exist, of an existing
/// file.
#[cfg(unix)]
fn ownership(metadata: &std::fs::Metadata) -> (Option<(u32, u32)>, bool) {
    use std::os::unix::fs::MetadataExt;
    (Some((metadata.uid(), metadata.gid())), metadata.nlink() > 1)
}

#[cfg(not(unix))]
fn ownership(_: &std::fs::Metadata) -> (Option<(u32, u32)>, bool) {
    (None, false)
}

/// The hidden name a temporary of `target` is given: `.NAME.` and the
/// random digits, so that a user who finds one knows what it was for.
fn temporary_prefix(target: &Path) -> String {
    let name = target.file_name().map(|name| name.to_string_lossy().into_owned()).unwrap_or_default();
    format!(".{name}.")
}

impl Staged {
    /// A temporary for `path` (or `path` itself, for a device or FIFO),
    /// refused where [`check_destination`] would refuse it.
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        let failure =
            |error: std::io::Error| OutputError::Write { path: path.to_owned(), reason: io_reason(&error) };
        let (target, metadata) = destination(path)
            .map_err(|reason| OutputError::Write { path: path.to_owned(), reason: reason.to_owned() })?;
        refuse_an_input(path, metadata.as_ref())?;
        if let Some(metadata) = &metadata
            && !metadata.is_file()
        {
            let file = std::fs::OpenOptions::new().write(true).open(&target).map_err(failure)?;
            return Ok(Staged {
                path: path.to_owned(),
                target,
                temporary: None,
                permissions: None,
                owner: None,
                linked: false,
                file: std::io::BufWriter::with_capacity(1 << 16, Writeback::new(file, false)),
            });
        }
        let directory = directory_of(&target);
        let (file, temporary) = match create_unnamed(directory) {
            Some(file) => (file, Temporary::Unnamed),
            None => {
                let (file, temporary) =
                    create_exclusive(directory, &temporary_prefix(&target), ".partial").map_err(failure)?;
                register(&temporary);
                (file, Temporary::Named(temporary))
            }
        };
        let (owner, linked) = metadata.as_ref().map_or((None, false), ownership);
        Ok(Staged {
            path: path.to_owned(),
            target,
            temporary: Some(temporary),
            permissions: metadata.map(|metadata| metadata.permissions()),
            owner,
            linked,
            file: std::io::BufWriter::with_capacity(1 << 16, Writeback::new(file, true)),
        })
    }

    /// Where a format that holds part of its text in a file of its own
    /// (a long record's JSON) makes that file: beside the destination, on
    /// the file system that takes the output anyway; the system's
    /// temporary folder when the destination is a device or a pipe.
    pub fn scratch_directory(&self) -> PathBuf {
        match &self.temporary {
            Some(_) => directory_of(&self.target).to_owned(),
            None => std::env::temp_dir(),
        }
    }

    /// Where the bytes go (buffered; seekable where the destination is a
    /// file, for a format written out of order such as `.npz`).
    pub fn writer(&mut self) -> &mut (impl std::io::Write + std::io::Seek) {
        &mut self.file
    }

    /// Writes all of `contents`.
    pub fn write_all(&mut self, contents: &[u8]) -> Result<(), OutputError> {
        self.file.write_all(contents).map_err(|error| self.failure(&error))
    }

    /// The reason a write into this file failed, as a diagnostic.
    pub fn failure(&self, error: &std::io::Error) -> OutputError {
        OutputError::Write { path: self.path.clone(), reason: io_reason(error) }
    }

    /// Flushes and syncs the temporary and gives it the target's
    /// permissions and, where allowed, its owner.
    pub fn finish(mut self) -> Result<Ready, OutputError> {
        let staging = self.temporary.is_some();
        let result = self.file.flush().and_then(|()| self.file.get_mut().stop_syncing()).and_then(|()| {
            let file = self.file.get_ref().file();
            if staging {
                file.sync_all()?;
                if let Some(permissions) = &self.permissions {
                    file.set_permissions(permissions.clone())?;
                }
            }
            Ok(())
        });
        result.map_err(|error| self.failure(&error))?;
        #[cfg(unix)]
        if let (true, Some((uid, gid))) = (staging, self.owner) {
            // Only root may give a file away, and a user only to their own
            // groups: where that is not allowed the new file is the user's.
            let file = self.file.get_ref().file();
            let _ = std::os::unix::fs::fchown(file, Some(uid), Some(gid))
                .or_else(|_| std::os::unix::fs::fchown(file, None, Some(gid)));
        }
        // A second descriptor of the same open file keeps an unnamed
        // temporary alive once this one is dropped.
        let file = match staging {
            true => Some(self.file.get_ref().file().try_clone().map_err(|error| self.failure(&error))?),
            false => None,
        };
        Ok(Ready {
            target: self.target.clone(),
            path: self.path.clone(),
            temporary: self.temporary.take(),
            linked: self.linked,
            file,
        })
    }
}

/// A named temporary removed, and forgotten by the signal handler.
fn discard(temporary: &Temporary) {
    if let Temporary::Named(path) = temporary {
        let _ = std::fs::remove_file(path);
        unregister(path);
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if let Some(temporary) = &self.temporary {
            discard(temporary);
        }
    }
}

impl Ready {
    /// Renames the temporary over the target (an unnamed one first given a
    /// name beside it), or copies it into a target with other hard links.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let (Some(temporary), Some(file)) = (self.temporary.take(), self.file.take()) else {
            return Ok(());
        };
        if self.linked {
            // Into the same inode, so that its other names see it.
            let copied = copy_into(&file, &self.target);
            discard(&temporary);
            return copied.map_err(|error| self.failure(&error));
        }
        let named = match temporary {
            Temporary::Named(path) => Ok(path),
            Temporary::Unnamed => {
                link_into(&file, directory_of(&self.target), &temporary_prefix(&self.target))
                    .inspect(|path| register(path))
            }
        };
        let renamed = named.and_then(|named| {
            let renamed = std::fs::rename(&named, &self.target);
            if renamed.is_err() {
                let _ = std::fs::remove_file(&named);
            }
            unregister(&named);
            renamed
        });
        renamed.map_err(|error| self.failure(&error))
    }

    fn failure(&self, error: &std::io::Error) -> OutputError {
        OutputError::Write { path: self.path.clone(), reason: io_reason(error) }
    }
}

/// The whole of `file` copied over what `target` holds, synced.
fn copy_into(mut file: &File, target: &Path) -> std::io::Result<()> {
    use std::io::Seek as _;
    file.seek(std::io::SeekFrom::Start(0))?;
    let mut into = std::fs::OpenOptions::new().write(true).truncate(true).open(target)?;
    std::io::copy(&mut file, &mut into)?;
    into.sync_all()
}

impl Drop for Ready {
    fn drop(&mut self) {
        if let Some(temporary) = &self.temporary {
            discard(temporary);
        }
    }
}

/// Every output of a run: each written complete to its temporary first,
/// then all renamed, so that a failure writing one leaves every target as
/// it was.
pub fn write_all_or_none(files: &[(PathBuf, Vec<u8>)], mut ready: Vec<Ready>) -> Result<(), OutputError> {
    for (path, contents) in files {
        let mut staged = Staged::create(path)?;
        staged.write_all(contents)?;
        ready.push(staged.finish()?);
    }
    for file in ready {
        file.commit()?;
    }
    Ok(())
}

/// Where a write into `path` lands, and what is there now: the file its
/// symbolic links finally name ([`resolved`]). Where that text leads
/// nowhere but the kernel opens the path, the path itself, written as the
/// kernel opens it: `/dev/stdout` into a pipe reads `/proc/self/fd/1` →
/// `pipe:[…]`, a name in no folder. An open regular file with no name in
/// any folder (`/dev/fd/3` of a deleted file) is refused: it cannot be
/// replaced, and a file named after the link's text would be left behind.
fn destination(path: &Path) -> Result<(PathBuf, Option<std::fs::Metadata>), &'static str> {
    let target = resolved(path)?;
    match std::fs::metadata(&target) {
        Ok(metadata) => Ok((target, Some(metadata))),
        Err(_) => match std::fs::metadata(path) {
            Ok(metadata) if metadata.is_file() => Err(
                "it is an open file with no name in any folder (deleted, or in another mount namespace), which cannot be replaced: name the file itself",
            ),
            Ok(metadata) => Ok((path.to_owned(), Some(metadata))),
            Err(_) => Ok((target, None)),
        },
    }
}

/// The file a path finally names: symbolic links followed (a dangling
/// link's target, relative to the link's directory), so that a write
/// replaces the target and keeps the link. `Err` for a loop of links (or a
/// chain longer than the 40 links Linux follows), which names no file: the
/// write is refused rather than replacing one of the links.
fn resolved(path: &Path) -> Result<PathBuf, &'static str> {
    let mut current = path.to_owned();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&current) {
            Ok(metadata) if metadata.file_type().is_symlink() => match std::fs::read_link(&current) {
                Ok(target) if target.is_absolute() => current = target,
                Ok(target) => current = directory_of(&current).join(target),
                Err(_) => return Ok(current),
            },
            _ => return Ok(current),
        }
    }
    Err("it is a loop of symbolic links (or a chain of more than 40), which names no file")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_replaced_whole_and_no_temporary_is_left() {
        let directory = std::env::temp_dir().join(format!("railmodal-output-{}", std::process::id()));
        std::fs::create_dir_all(&directory).expect("directory");
        let path = directory.join("plot.svg");
        std::fs::write(&path, "old").expect("seed");
        write_atomically(&path, b"new contents").expect("write");
        assert_eq!(std::fs::read_to_string(&path).expect("read"), "new contents");
        let leftovers: Vec<_> =
            std::fs::read_dir(&directory).expect("list").map(|e| e.expect("entry").file_name()).collect();
        assert_eq!(leftovers.len(), 1, "{leftovers:?}");
        std::fs::remove_dir_all(&directory).expect("clean up");
    }

    /// Regression: when one of a run's outputs failed, the others had
    /// already been replaced. Now none is renamed unless all are complete.
    #[test]
    fn a_run_whose_second_output_fails_replaces_neither() {
        let directory = std::env::temp_dir().join(format!("railmodal-transaction-{}", std::process::id()));
        std::fs::create_dir_all(&directory).expect("directory");
        let first = directory.join("first.csv");
        std::fs::write(&first, "old").expect("seed");
        let streamed = directory.join("streamed.csv");
        let mut staged = Staged::create(&streamed).expect("stage");
        staged.write_all(b"streamed rows").expect("write");
        let ready = vec![staged.finish().expect("finish")];
        let unwritable = directory.join("no-such-directory").join("second.svg");
        let files = vec![(first.clone(), b"new".to_vec()), (unwritable, b"<svg/>".to_vec())];
        assert!(write_all_or_none(&files, ready).is_err());
        assert_eq!(std::fs::read_to_string(&first).expect("read"), "old");
        let mut left: Vec<_> =
            std::fs::read_dir(&directory).expect("list").map(|e| e.expect("entry").file_name()).collect();
        left.sort();
        assert_eq!(left, ["first.csv"], "no temporary and no half-run output left");
        std::fs::remove_dir_all(&directory).expect("clean up");
    }

    #[test]
    fn a_missing_directory_is_refused_before_any_work() {
        let missing = std::env::temp_dir().join("railmodal-no-such-directory-4711").join("plot.svg");
        let Err(OutputError::Write { reason, .. }) = check_destination(&missing) else { panic!("accepted") };
        assert!(reason.contains("does not exist"), "{reason}");
        assert!(check_destination(&std::env::temp_dir()).is_err());
        assert!(check_destination(Path::new("plot.svg")).is_ok());
    }

    /// Where a temporary cannot be kept without a name, the named route
    /// (created exclusively under an unpredictable name) replaces a file
    /// whole, keeps a hard link's inode, leaves nothing behind on success
    /// or on a failed run, and never writes through a link planted at the
    /// old predictable name.
    #[cfg(unix)]
    #[test]
    fn the_named_route_leaves_nothing_and_follows_no_planted_link() {
        use std::os::unix::fs::MetadataExt;
        NAMED_ONLY.with(|named| named.set(true));
        let directory = std::env::temp_dir().join(format!("railmodal-named-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&directory);
        std::fs::create_dir_all(&directory).expect("directory");
        let victim = directory.join("victim.txt");
        std::fs::write(&victim, "precious").expect("victim");
        std::os::unix::fs::symlink(
            &victim,
            directory.join(format!(".out.csv.{}.partial", std::process::id())),
        )
        .expect("planted link");
        let target = directory.join("out.csv");
        write_atomically(&target, b"new contents").expect("write");
        assert_eq!(std::fs::read_to_string(&target).expect("target"), "new contents");
        assert_eq!(std::fs::read_to_string(&victim).expect("victim"), "precious");
        let also = directory.join("also.csv");
        std::fs::hard_link(&target, &also).expect("hard link");
        let inode = std::fs::metadata(&target).expect("target").ino();
        write_atomically(&target, b"newer").expect("write");
        assert_eq!(std::fs::read_to_string(&also).expect("also"), "newer");
        assert_eq!(std::fs::metadata(&target).expect("target").ino(), inode);
        let staged = Staged::create(&target).expect("stage");
        drop(staged);
        let mut left: Vec<String> = std::fs::read_dir(&directory)
            .expect("list")
            .map(|entry| entry.expect("entry").file_name().to_string_lossy().into_owned())
            .filter(|name| !name.ends_with(&format!("{}.partial", std::process::id())))
            .collect();
        left.sort();
        assert_eq!(left, ["also.csv", "out.csv", "victim.txt"], "no temporary left");
        NAMED_ONLY.with(|named| named.set(false));
        std::fs::remove_dir_all(&directory).expect("clean up");
    }

    /// Regression: `--output` through a symbolic link replaced the link with
    /// a file (its target untouched), and a mode-600 file came back 644.
    #[cfg(unix)]
    #[test]
    fn a_link_stays_a_link_and_a_file_keeps_its_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let directory = std::env::temp_dir().join(format!("railmodal-link-{}", std::process::id()));
        std::fs::create_dir_all(&directory).expect("directory");
        let target = directory.join("target.csv");
        std::fs::write(&target, "old").expect("seed");
        std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o600)).expect("chmod");
        let link = directory.join("link.csv");
        std::os::unix::fs::symlink("target.csv", &link).expect("symlink");
        write_atomically(&link, b"new").expect("write");
        assert!(std::fs::symlink_metadata(&link).expect("link").file_type().is_symlink());
        assert_eq!(std::fs::read_to_string(&target).expect("read"), "new");
        let mode = std::fs::metadata(&target).expect("target").permissions().mode() & 0o777;
        assert_eq!(mode, 0o600);
        std::fs::remove_dir_all(&directory).expect("clean up");
    }

    /// Regression: `--output` onto a loop of links (`a → b → a`) renamed a
    /// file over one of them, breaking the loop; a link into a missing
    /// directory was found out only after the work. Both are refused by the
    /// early check, and nothing is changed.
    #[cfg(unix)]
    #[test]
    fn a_loop_of_links_and_a_link_into_nowhere_are_refused_before_the_work() {
        let directory = std::env::temp_dir().join(format!("railmodal-loop-{}", std::process::id()));
        std::fs::create_dir_all(&directory).expect("directory");
        let (a, b) = (directory.join("a.csv"), directory.join("b.csv"));
        std::os::unix::fs::symlink("b.csv", &a).expect("symlink");
        std::os::unix::fs::symlink("a.csv", &b).expect("symlink");
        let Err(OutputError::Write { reason, .. }) = check_destination(&a) else { panic!("accepted a loop") };
        assert!(reason.contains("loop of symbolic links"), "{reason}");
        assert!(write_atomically(&a, b"new").is_err());
        assert!(std::fs::symlink_metadata(&a).expect("a").file_type().is_symlink());
        let nowhere = directory.join("nowhere.csv");
        std::os::unix::fs::symlink("missing/file.csv", &nowhere).expect("symlink");
        let Err(OutputError::Write { reason, .. }) = check_destination(&nowhere) else { panic!("accepted") };
        assert!(reason.contains("does not exist"), "{reason}");
        std::fs::remove_dir_all(&directory).expect("clean up");
    }

    /// Regression: a file owned by someone else came back owned by the user
    /// who ran railmodal (as root). Where the user may not give files away
    /// (not root) there is nothing to check.
    #[cfg(unix)]
    #[test]
    fn a_file_keeps_its_owner_where_that_is_allowed() {
        use std::os::unix::fs::MetadataExt;
        let directory = std::env::temp_dir().join(format!("railmodal-owner-{}", std::process::id()));
        std::fs::create_dir_all(&directory).expect("directory");
        let path = directory.join("owned.csv");
        std::fs::write(&path, "old").expect("seed");
        if std::os::unix::fs::chown(&path, Some(4321), Some(4321)).is_ok() {
            write_atomically(&path, b"new").expect("write");
            let metadata = std::fs::metadata(&path).expect("metadata");
            assert_eq!((metadata.uid(), metadata.gid()), (4321, 4321));
        }
        std::fs::remove_dir_all(&directory).expect("clean up");
    }

    /// Regression: a hard-linked output was replaced by a new file, so its
    /// other name kept the old contents. Now both names see the new ones.
    #[cfg(unix)]
    #[test]
    fn a_hard_linked_file_keeps_its_inode() {
        use std::os::unix::fs::MetadataExt;
        let directory = std::env::temp_dir().join(format!("railmodal-hard-link-{}", std::process::id()));
        std::fs::create_dir_all(&directory).expect("directory");
        let first = directory.join("run.csv");
        let second = directory.join("also.csv");
        std::fs::write(&first, "old").expect("seed");
        std::fs::hard_link(&first, &second).expect("hard link");
        let inode = std::fs::metadata(&first).expect("first").ino();
        write_atomically(&first, b"new contents").expect("write");
        assert_eq!(std::fs::read_to_string(&second).expect("second"), "new contents");
        let metadata = std::fs::metadata(&first).expect("first");
        assert_eq!((metadata.ino(), metadata.nlink()), (inode, 2));
        let mut left: Vec<_> =
            std::fs::read_dir(&directory).expect("list").map(|e| e.expect("entry").file_name()).collect();
        left.sort();
        assert_eq!(left, ["also.csv", "run.csv"], "no temporary left");
        std::fs::remove_dir_all(&directory).expect("clean up");
    }

    /// Regression: as root, `--output /dev/null` renamed a plain file over
    /// the device node. A FIFO stands in for the device here: it must still
    /// be a FIFO afterwards, and its reader must get the contents.
    #[cfg(unix)]
    #[test]
    fn a_destination_that_is_not_a_file_is_written_into() {
        use std::os::unix::fs::FileTypeExt;
        let directory = std::env::temp_dir().join(format!("railmodal-fifo-{}", std::process::id()));
        std::fs::create_dir_all(&directory).expect("directory");
        let fifo = directory.join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if !made.is_ok_and(|status| status.success()) {
            // No mkfifo on this machine: nothing to check the rule against.
            std::fs::remove_dir_all(&directory).expect("clean up");
            return;
        }
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read_to_string(fifo).expect("read the FIFO"))
        };
        write_atomically(&fifo, b"through the pipe").expect("write");
        assert_eq!(reader.join().expect("reader"), "through the pipe");
        assert!(std::fs::symlink_metadata(&fifo).expect("fifo").file_type().is_fifo());
        std::fs::remove_dir_all(&directory).expect("clean up");
    }
}
