//! Atomic file writes: a temporary file in the target's directory, then a
//! rename, so an interrupted run never leaves a half-written result; and the
//! check, before any work, that no output is an input or another output.
//!
//! A target that exists and is not a regular file (`/dev/null`, a FIFO, a
//! terminal) is written in place: there is nothing there to replace
//! atomically, and a rename would put a regular file where the device node
//! was. So is a name of an open file descriptor (`/dev/stdout`,
//! `/dev/fd/N`, `/proc/self/fd/N`), whatever it refers to: `--json
//! /dev/stdout >> log` appends to the log, as the program's own standard
//! output does, instead of replacing it.

use std::fs::{self, File, OpenOptions};
use std::io::{self, Write as _};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{Context as _, Result};

/// The temporary files being written, for [`remove_temporaries`].
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// The inputs [`check_outputs`] was given, as `(what, path)`:
/// [`AtomicFile::create`] checks its target against them again when the
/// output is written, since a link made while the program ran could point
/// an output at an input.
static INPUTS: Mutex<Vec<(String, PathBuf)>> = Mutex::new(Vec::new());

/// Removes every temporary file still being written: what the signal
/// handler does before the program ends on SIGINT, SIGTERM or SIGHUP.
pub fn remove_temporaries() {
    if let Ok(temporaries) = TEMPORARIES.lock() {
        for temporary in temporaries.iter() {
            // Best effort: the program is ending.
            let _ = fs::remove_file(temporary);
        }
    }
}

fn forget_temporary(temporary: &Path) {
    if let Ok(mut temporaries) = TEMPORARIES.lock() {
        temporaries.retain(|t| t != temporary);
    }
}

/// Writes `contents` to `path` atomically ([`AtomicFile`]).
///
/// # Errors
/// As [`AtomicFile::create`] and [`AtomicFile::commit`].
pub fn write_atomically(path: &Path, contents: &[u8]) -> Result<()> {
    write_all_atomically(&[(path, contents)])
}

/// Writes each `(path, contents)` atomically and all of them together
/// ([`commit_all`]): every file is written beside its target first, so an
/// error or an interrupt before the renames leaves every target as it was.
///
/// # Errors
/// As [`AtomicFile::create`] and [`commit_all`].
pub fn write_all_atomically(outputs: &[(&Path, &[u8])]) -> Result<()> {
    let mut files = Vec::with_capacity(outputs.len());
    for (path, contents) in outputs {
        let mut file = AtomicFile::create(path)?;
        file.write_all(contents)
            .with_context(|| format!("cannot write {}", path.display()))?;
        files.push(file);
    }
    commit_all(files)
}

/// A file written atomically: the bytes go to a new temporary file beside
/// the target, and [`AtomicFile::commit`] flushes it to disk and renames it
/// over the target. Dropped uncommitted (a failure), the temporary file is
/// removed and the target left as it was.
///
/// A symbolic link is written through: the file it points to is replaced and
/// the link kept. An existing file keeps its permissions (the temporary file
/// is created with them, so its contents are never readable more widely); a
/// read-only one is refused. A file with other hard links is replaced under
/// this name only: the other names keep the old contents. An existing
/// target that is not a regular file (a device such as `/dev/null`, a FIFO)
/// is opened and written directly, and so is a descriptor's name:
/// `/dev/stdout` and `/dev/stderr` write through the program's own standard
/// output and error (sharing their offset and append mode, as the shell's
/// `>&1` does), another `/dev/fd/N` or `/proc/self/fd/N` is opened for
/// appending.
#[derive(Debug)]
pub struct AtomicFile {
    /// The file to replace (a link's target).
    target: PathBuf,
    /// The file the bytes go to before the rename; `None` when the target is
    /// written in place.
    temporary: Option<PathBuf>,
    file: Option<io::BufWriter<File>>,
}

impl AtomicFile {
    /// Starts writing `path`.
    ///
    /// # Errors
    /// When the directory is missing or not writable; the message names
    /// `path`.
    pub fn create(path: &Path) -> Result<Self> {
        let context = || format!("cannot write {}", path.display());
        if let Some(file) = open_descriptor(path).with_context(context)? {
            return Ok(Self::in_place(path, file));
        }
        if is_special(path) {
            let file = OpenOptions::new()
                .write(true)
                .open(path)
                .with_context(context)?;
            return Ok(Self::in_place(path, file));
        }
        let target = match fs::symlink_metadata(path) {
            Ok(meta) if meta.file_type().is_symlink() => {
                fs::canonicalize(path).with_context(context)?
            }
            _ => path.to_owned(),
        };
        if let (Some(id @ Identity::Existing(..)), Ok(inputs)) = (identity(&target), INPUTS.lock())
            && let Some((what, input)) = inputs
                .iter()
                .find(|(_, input)| identity(input).as_ref() == Some(&id))
        {
            anyhow::bail!(
                "{} is now the same file as {what} {}: refusing to overwrite it (was a link made while modik ran?)",
                path.display(),
                input.display()
            );
        }
        let mode = match fs::metadata(&target) {
            Ok(meta) if meta.is_file() && meta.permissions().readonly() => {
                anyhow::bail!(
                    "{} is read-only: refusing to replace it (make it writable, or remove it)",
                    path.display()
                );
            }
            Ok(meta) => {
                use std::os::unix::fs::PermissionsExt as _;
                Some(meta.permissions().mode() & 0o7777)
            }
            Err(_) => None,
        };
        let (temporary, file) = create_temporary(&target, mode).with_context(context)?;
        Ok(Self {
            target,
            temporary: Some(temporary),
            file: Some(io::BufWriter::new(file)),
        })
    }

    /// `file`, written in place as `path`.
    fn in_place(path: &Path, file: File) -> Self {
        Self {
            target: path.to_owned(),
            temporary: None,
            file: Some(io::BufWriter::new(file)),
        }
    }

    /// Flushes the bytes to disk and renames the temporary file over the
    /// target.
    ///
    /// # Errors
    /// When the disk is full or the rename fails; the message names the
    /// target, which is left as it was.
    pub fn commit(self) -> Result<()> {
        commit_all(vec![self])
    }

    /// Flushes the bytes to disk (the temporary file gets the target's
    /// permissions), or, written in place, to the file.
    fn sync(&mut self) -> io::Result<()> {
        match (self.file.take(), &self.temporary) {
            (Some(buffered), Some(_)) => {
                let permissions = fs::metadata(&self.target).ok().map(|m| m.permissions());
                let file = buffered
                    .into_inner()
                    .map_err(io::IntoInnerError::into_error)?;
                file.sync_all()?;
                permissions.map_or(Ok(()), |p| file.set_permissions(p))
            }
            (Some(mut in_place), None) => in_place.flush(),
            (None, _) => Ok(()),
        }
    }

    /// Renames the temporary file, once synced, over the target.
    fn rename(&self) -> io::Result<()> {
        match &self.temporary {
            Some(temporary) => fs::rename(temporary, &self.target),
            None => Ok(()),
        }
    }

    /// The file being replaced (a link's target).
    pub fn path(&self) -> &Path {
        &self.target
    }

    fn buffer(&mut self) -> io::Result<&mut io::BufWriter<File>> {
        self.file
            .as_mut()
            .ok_or_else(|| io::Error::other("the file was already committed"))
    }
}

/// Commits the outputs of one command together: every file is flushed to
/// disk first, and only then are they renamed over their targets, so a
/// write that fails (a full disk) leaves every target as it was. What can
/// still fail after the first rename is a later rename, which only a
/// directory changed under the running program makes fail.
///
/// # Errors
/// As [`AtomicFile::commit`], naming the file that failed; the targets not
/// yet renamed are left as they were.
pub fn commit_all(mut files: Vec<AtomicFile>) -> Result<()> {
    for file in &mut files {
        file.sync()
            .with_context(|| format!("cannot write {}", file.target.display()))?;
    }
    for file in &files {
        file.rename()
            .with_context(|| format!("cannot write {}", file.target.display()))?;
    }
    Ok(())
}

impl io::Write for AtomicFile {
    fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
        self.buffer()?.write(bytes)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.buffer()?.flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        // Uncommitted, or the commit failed before its rename: the temporary
        // file is still there (after a rename the removal finds nothing).
        // Best effort: the failure is what gets reported.
        self.file = None;
        if let Some(temporary) = &self.temporary {
            let _ = fs::remove_file(temporary);
            forget_temporary(temporary);
        }
    }
}

/// Whether `path` exists (through links) and is not a regular file or a
/// directory: a device, a FIFO or a socket, written in place; or is the
/// name of an open file descriptor.
fn is_special(path: &Path) -> bool {
    descriptor(path).is_some()
        || fs::metadata(path).is_ok_and(|meta| !meta.is_file() && !meta.is_dir())
}

/// Whether `path` names this program's standard output (`/dev/stdout`,
/// `/dev/fd/1`, `/proc/self/fd/1`).
pub fn is_stdout(path: &Path) -> bool {
    descriptor(path) == Some(1)
}

/// The file descriptor `path` names, as written: `/dev/stdout` (1),
/// `/dev/stderr` (2), `/dev/fd/N`, `/proc/self/fd/N`.
fn descriptor(path: &Path) -> Option<u32> {
    let text = path.to_str()?;
    match text {
        "/dev/stdin" => Some(0),
        "/dev/stdout" => Some(1),
        "/dev/stderr" => Some(2),
        _ => text
            .strip_prefix("/dev/fd/")
            .or_else(|| text.strip_prefix("/proc/self/fd/"))?
            .parse()
            .ok(),
    }
}

/// The file a descriptor's name is written through, if `path` is one
/// ([`descriptor`]): standard output or error duplicated (one open file,
/// its offset and append mode shared with this program's own writes),
/// another descriptor opened for appending.
fn open_descriptor(path: &Path) -> io::Result<Option<File>> {
    use std::os::fd::AsFd as _;
    let duplicate = |fd: std::os::fd::BorrowedFd<'_>| fd.try_clone_to_owned().map(File::from);
    Ok(Some(match descriptor(path) {
        None => return Ok(None),
        Some(1) => duplicate(io::stdout().as_fd())?,
        Some(2) => duplicate(io::stderr().as_fd())?,
        Some(_) => OpenOptions::new().append(true).open(path)?,
    }))
}

/// What identifies a file: its device and inode when it exists (so two
/// names, links or `./` spellings of one file compare equal), else its
/// canonical directory and name.
#[derive(Debug, PartialEq, Eq)]
enum Identity {
    Existing(u64, u64),
    New(PathBuf),
}

fn identity(path: &Path) -> Option<Identity> {
    use std::os::unix::fs::MetadataExt as _;
    if let Ok(meta) = fs::metadata(path) {
        return Some(Identity::Existing(meta.dev(), meta.ino()));
    }
    let directory = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    Some(Identity::New(
        fs::canonicalize(directory).ok()?.join(path.file_name()?),
    ))
}

/// Refuses, before any work, an output that is one of the inputs or one of
/// the other outputs (by file identity, not by name); the inputs are
/// remembered, and an output found to be one of them when it is written
/// (a link made meanwhile) is refused then. `inputs` and `outputs`
/// are `(what, path)`, e.g. `("--json", "out.json")`. A device or FIFO
/// output (`--json /dev/null --csv /dev/null`) is not a file to protect.
///
/// # Errors
/// Naming both uses of the file.
pub fn check_outputs(inputs: &[(&str, &Path)], outputs: &[(&str, &Path)]) -> Result<()> {
    if let Ok(mut recorded) = INPUTS.lock() {
        recorded.extend(
            inputs
                .iter()
                .map(|(what, input)| ((*what).to_owned(), input.to_path_buf())),
        );
    }
    for (k, (what, output)) in outputs.iter().enumerate() {
        if is_special(output) {
            continue;
        }
        let Some(id) = identity(output) else { continue };
        let clash = inputs
            .iter()
            .chain(&outputs[..k])
            .find(|(_, other)| identity(other).as_ref() == Some(&id));
        if let Some((other_what, other)) = clash {
            anyhow::bail!(
                "{what} {} is the same file as {other_what} {}: refusing to overwrite it",
                output.display(),
                other.display()
            );
        }
    }
    Ok(())
}

/// The given ones of optional `(what, path)` arguments.
pub fn present<'a>(arguments: &[(&'a str, &'a Option<PathBuf>)]) -> Vec<(&'a str, &'a Path)> {
    arguments
        .iter()
        .filter_map(|(what, path)| path.as_deref().map(|path| (*what, path)))
        .collect()
}

/// Creates a new, uniquely named temporary file in `path`'s directory, with
/// permissions `mode` (those of the file it replaces) when given, else the
/// default a new file gets.
fn create_temporary(path: &Path, mode: Option<u32>) -> io::Result<(PathBuf, File)> {
    use std::os::unix::fs::OpenOptionsExt as _;
    let name = path
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "not a file name"))?;
    let directory = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    let mut attempt = 0u32;
    loop {
        let mut temporary_name = std::ffi::OsString::from(".");
        temporary_name.push(name);
        temporary_name.push(format!(".{}.{attempt}.tmp", std::process::id()));
        let temporary = directory.join(temporary_name);
        let mut options = OpenOptions::new();
        options.write(true).create_new(true);
        if let Some(mode) = mode {
            options.mode(mode);
        }
        match options.open(&temporary) {
            Ok(file) => {
                if let Ok(mut temporaries) = TEMPORARIES.lock() {
                    temporaries.push(temporary.clone());
                }
                return Ok((temporary, file));
            }
            Err(error) if error.kind() == io::ErrorKind::AlreadyExists && attempt < 100 => {
                attempt += 1;
            }
            Err(error) => return Err(error),
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("modik-atomic-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn replaces_the_file_and_leaves_no_temporary() {
        let dir = scratch("replace");
        let target = dir.join("out.json");
        fs::write(&target, "old contents that are longer").unwrap();
        write_atomically(&target, b"new").unwrap();
        assert_eq!(fs::read_to_string(&target).unwrap(), "new");
        let names: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["out.json"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_symlink_is_written_through_and_permissions_are_kept() {
        use std::os::unix::fs::PermissionsExt as _;
        let dir = scratch("symlink");
        let real = dir.join("real.csv");
        fs::write(&real, "old").unwrap();
        fs::set_permissions(&real, fs::Permissions::from_mode(0o600)).unwrap();
        let link = dir.join("link.csv");
        std::os::unix::fs::symlink(&real, &link).unwrap();
        write_atomically(&link, b"new").unwrap();
        assert!(
            fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(fs::read_to_string(&real).unwrap(), "new");
        let mode = fs::metadata(&real).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o600);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_temporary_has_the_targets_permissions_from_its_creation() {
        use std::os::unix::fs::PermissionsExt as _;
        // Was created 0644 and narrowed at the commit: a 0600 result was
        // readable by everyone while it was written.
        let dir = scratch("mode");
        let target = dir.join("secret.json");
        fs::write(&target, "old").unwrap();
        fs::set_permissions(&target, fs::Permissions::from_mode(0o600)).unwrap();
        let file = AtomicFile::create(&target).unwrap();
        let temporary = file.temporary.clone().unwrap();
        let mode = fs::metadata(&temporary).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o600);
        file.commit().unwrap();
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_read_only_output_is_refused_and_kept() {
        use std::os::unix::fs::PermissionsExt as _;
        let dir = scratch("read-only");
        let target = dir.join("kept.csv");
        fs::write(&target, "old").unwrap();
        fs::set_permissions(&target, fs::Permissions::from_mode(0o444)).unwrap();
        let message = format!("{:#}", write_atomically(&target, b"new").unwrap_err());
        assert!(
            message.ends_with(
                "kept.csv is read-only: refusing to replace it (make it writable, or remove it)"
            ),
            "{message}"
        );
        assert_eq!(fs::read_to_string(&target).unwrap(), "old");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_hard_link_keeps_the_old_contents_under_its_other_name() {
        // As documented: the rename replaces this name's file; the other
        // name still refers to the old one.
        let dir = scratch("hard-link");
        let (target, other) = (dir.join("out.csv"), dir.join("other.csv"));
        fs::write(&target, "old").unwrap();
        fs::hard_link(&target, &other).unwrap();
        write_atomically(&target, b"new").unwrap();
        assert_eq!(fs::read_to_string(&target).unwrap(), "new");
        assert_eq!(fs::read_to_string(&other).unwrap(), "old");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn descriptor_names_are_recognised_as_written() {
        for (path, fd) in [
            ("/dev/stdout", Some(1)),
            ("/dev/stderr", Some(2)),
            ("/dev/fd/7", Some(7)),
            ("/proc/self/fd/1", Some(1)),
            ("/dev/null", None),
            ("/dev/fd/x", None),
            ("out/dev/stdout", None),
        ] {
            assert_eq!(descriptor(Path::new(path)), fd, "{path}");
        }
    }

    #[test]
    fn an_output_linked_to_an_input_while_the_program_runs_is_refused() {
        let dir = scratch("late-link");
        let input = dir.join("pool.toml");
        fs::write(&input, "x").unwrap();
        let output = dir.join("out.json");
        check_outputs(&[("catalog", &input)], &[("--json", &output)]).unwrap();
        // The check before the work passed; meanwhile the output became a
        // link to the input.
        std::os::unix::fs::symlink(&input, &output).unwrap();
        let error = AtomicFile::create(&output).err().unwrap();
        assert!(
            error.to_string().contains("now the same file as catalog"),
            "{error}"
        );
        assert_eq!(fs::read_to_string(&input).unwrap(), "x");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_output_that_is_an_input_or_another_output_is_refused() {
        let dir = scratch("identity");
        let input = dir.join("pool.toml");
        fs::write(&input, "x").unwrap();
        let other_name = dir.join(".").join("pool.toml");
        let error = check_outputs(&[("catalog", &input)], &[("--json", &other_name)]).unwrap_err();
        assert!(error.to_string().contains("same file"), "{error}");
        let (a, b) = (dir.join("a.out"), dir.join("sub/../a.out"));
        fs::create_dir_all(dir.join("sub")).unwrap();
        let error = check_outputs(&[], &[("--json", &a), ("--csv", &b)]).unwrap_err();
        assert!(error.to_string().contains("--csv"), "{error}");
        assert!(check_outputs(&[("catalog", &input)], &[("--json", &a)]).is_ok());
        assert_eq!(fs::read_to_string(&input).unwrap(), "x");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn missing_directory_names_the_file() {
        let dir = scratch("missing");
        let target = dir.join("no/such/dir/out.csv");
        let message = format!("{:#}", write_atomically(&target, b"x").unwrap_err());
        assert!(message.contains("out.csv"), "{message}");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_device_is_written_in_place_and_stays_a_device() {
        use std::os::unix::fs::FileTypeExt as _;
        // A rename over /dev/null would leave a regular file there, which
        // every later program reading "empty" standard input from
        // /dev/null would see the writes in.
        let null = Path::new("/dev/null");
        write_atomically(null, b"discarded").unwrap();
        let meta = fs::symlink_metadata(null).unwrap();
        assert!(meta.file_type().is_char_device(), "{meta:?}");
        assert_eq!(fs::read(null).unwrap(), b"");
        assert!(check_outputs(&[], &[("--json", null), ("--csv", null)]).is_ok());
    }

    #[test]
    fn a_fifo_is_written_in_place() {
        use std::os::unix::fs::FileTypeExt as _;
        let dir = scratch("fifo");
        let fifo = dir.join("pipe");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(made.success());
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || fs::read(fifo).unwrap())
        };
        write_atomically(&fifo, b"through the pipe").unwrap();
        assert_eq!(reader.join().unwrap(), b"through the pipe");
        assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn failed_rename_removes_the_temporary() {
        // Renaming a file over a non-empty directory fails after the data was
        // written: the directory and its contents must survive, and no
        // temporary file may be left behind.
        let dir = scratch("rename");
        let target = dir.join("taken");
        fs::create_dir_all(target.join("inside")).unwrap();
        assert!(write_atomically(&target, b"x").is_err());
        let names: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["taken"]);
        assert!(target.join("inside").is_dir());
        fs::remove_dir_all(&dir).unwrap();
    }
}
