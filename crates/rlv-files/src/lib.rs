//! The files a run reads and writes: bounded reading of input files, and outputs that appear
//! under their final name only when complete.
//!
//! - [`read_text`]: an input file (scenario, vehicle, aerodynamic database) must be a regular
//!   file of at most [`MAX_INPUT_BYTES`] and UTF-8 text. The file type is checked before the
//!   file is opened for reading, and the file is opened without blocking, so a FIFO, a device
//!   such as `/dev/zero` or `/dev/urandom`, or a directory is refused at once instead of being
//!   read until memory runs out or waited on forever. At most `MAX_INPUT_BYTES + 1` bytes are
//!   read, whatever the file's stated size.
//! - [`AtomicFile`]: an output written to a temporary file in the same directory and renamed
//!   onto its final name by [`AtomicFile::commit`]; dropped without a commit, the temporary
//!   file is removed. A reader never sees a truncated file under the final name. The
//!   temporary file is created exclusively under a random name, never through a link.
//! - [`FolderLock`]: an exclusive (or shared) lock on a folder, held for the whole of a command
//!   that writes into it; refused with the holder's process id while another holds it.

mod lock;

pub use lock::{FolderLock, LockError, LockMode, LOCK_FILE};

use std::fs::{File, Metadata};
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};

/// The largest input file read: 16 MiB. The shipped scenarios are a few kB, the vehicle file
/// 2 kB and the generated aerodynamic database under 1 MiB.
pub const MAX_INPUT_BYTES: u64 = 16 << 20;

/// Why an input file was not read. The message is the cause only: the caller names the file
/// (the scenario error names the scenario and the field that points to the file).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FileError {
    /// The file could not be opened or read (missing, no permission, …).
    #[error("{error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error (printed as this error's message, not as its cause,
        /// so that it appears once).
        error: io::Error,
    },
    /// The path names a directory, a FIFO, a device or a socket.
    #[error("it is a {kind}, not a regular file; name a regular file")]
    NotRegular {
        /// The file.
        path: PathBuf,
        /// What it is instead ("directory", "FIFO", "character device", …).
        kind: &'static str,
    },
    /// The file is larger than [`MAX_INPUT_BYTES`].
    #[error(
        "it has more than {limit} bytes ({} MiB), the limit for an input file; \
         check that the path names the intended scenario, vehicle or aerodynamic database",
        .limit >> 20
    )]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The limit, bytes.
        limit: u64,
    },
    /// The file is not UTF-8 text.
    #[error(
        "byte {byte} (line {line}, column {column}) is not UTF-8 text; save the file as UTF-8"
    )]
    NotUtf8 {
        /// The file.
        path: PathBuf,
        /// Line of the first invalid byte (1-based).
        line: usize,
        /// Column of the first invalid byte, in characters (1-based).
        column: usize,
        /// Offset of the first invalid byte (0-based).
        byte: usize,
    },
}

impl FileError {
    /// The variant's stable name in snake case (`"io"`, `"not_regular"`, `"too_large"`,
    /// `"not_utf8"`): what a caller that cannot match on the enum tells failures apart by. A
    /// name keeps its meaning; a new variant gets a new one.
    pub fn kind(&self) -> &'static str {
        match self {
            FileError::Io { .. } => "io",
            FileError::NotRegular { .. } => "not_regular",
            FileError::TooLarge { .. } => "too_large",
            FileError::NotUtf8 { .. } => "not_utf8",
        }
    }

    /// The file the error is about.
    pub fn path(&self) -> &Path {
        match self {
            FileError::Io { path, .. }
            | FileError::NotRegular { path, .. }
            | FileError::TooLarge { path, .. }
            | FileError::NotUtf8 { path, .. } => path,
        }
    }
}

/// Reads an input file as UTF-8 text: a regular file of at most [`MAX_INPUT_BYTES`].
pub fn read_text(path: &Path) -> Result<String, FileError> {
    read_text_capped(path, MAX_INPUT_BYTES)
}

/// [`read_text`] with another size limit, bytes.
pub fn read_text_capped(path: &Path, limit: u64) -> Result<String, FileError> {
    let bytes = read_capped(path, limit)?;
    String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        not_utf8(path, valid)
    })
}

/// The error for invalid UTF-8 after the `valid` prefix (which is valid UTF-8).
fn not_utf8(path: &Path, valid: &[u8]) -> FileError {
    let text = std::str::from_utf8(valid).unwrap_or_default();
    let line_start = text.rfind('\n').map_or(0, |i| i + 1);
    FileError::NotUtf8 {
        path: path.to_owned(),
        line: text.matches('\n').count() + 1,
        column: text[line_start..].chars().count() + 1,
        byte: valid.len(),
    }
}

/// The bytes of an input file, within the limits of [`read_text`] (a regular file of at most
/// [`MAX_INPUT_BYTES`]), for a reader that checks the text itself.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, FileError> {
    read_capped(path, MAX_INPUT_BYTES)
}

/// Reads at most `limit` bytes of a regular file; more is an error.
fn read_capped(path: &Path, limit: u64) -> Result<Vec<u8>, FileError> {
    let io = |error| FileError::Io {
        path: path.to_owned(),
        error,
    };
    // The type is checked before the file is opened, then again on the open handle (the
    // path may have changed in between): opening a FIFO for reading would block.
    regular(path, &std::fs::metadata(path).map_err(io)?, limit)?;
    let file = open_nonblocking(path).map_err(io)?;
    regular(path, &file.metadata().map_err(io)?, limit)?;
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(FileError::TooLarge {
            path: path.to_owned(),
            limit,
        });
    }
    Ok(bytes)
}

/// Refuses what is not a regular file, or is larger than `limit` by its stated size.
fn regular(path: &Path, meta: &Metadata, limit: u64) -> Result<(), FileError> {
    if !meta.is_file() {
        return Err(FileError::NotRegular {
            path: path.to_owned(),
            kind: kind(meta),
        });
    }
    if meta.len() > limit {
        return Err(FileError::TooLarge {
            path: path.to_owned(),
            limit,
        });
    }
    Ok(())
}

/// What a file that is not a regular file is.
fn kind(meta: &Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "FIFO";
        }
        if t.is_char_device() {
            return "character device";
        }
        if t.is_block_device() {
            return "block device";
        }
        if t.is_socket() {
            return "socket";
        }
    }
    "special file"
}

/// Opens a file for reading without waiting for a writer (a FIFO would block on open).
fn open_nonblocking(path: &Path) -> io::Result<File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    options.open(path)
}

/// An output file that appears under its final name only when complete.
///
/// Created as a hidden temporary file in the target's directory (so the rename is atomic on
/// one file system); [`commit`](Self::commit) flushes it to disk and renames it; dropping it
/// uncommitted removes the temporary file.
#[derive(Debug)]
pub struct AtomicFile {
    file: File,
    temp: PathBuf,
    target: PathBuf,
    committed: bool,
}

impl AtomicFile {
    /// Creates the temporary file for `target`: a new hidden file in the target's directory,
    /// named after the target, the process and a random suffix
    /// (`.NAME.PID.RANDOM.tmp`), created exclusively (`O_CREAT | O_EXCL`, and `O_NOFOLLOW`
    /// on Unix): an existing file or a symbolic link of that name is never opened, so a
    /// link planted beside the target cannot redirect the write.
    pub fn create(target: impl Into<PathBuf>) -> io::Result<Self> {
        let target = target.into();
        let name = target
            .file_name()
            .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "no file name"))?
            .to_owned();
        let (file, temp) = create_temp(&target, &name)?;
        Ok(Self {
            file,
            temp,
            target,
            committed: false,
        })
    }

    /// The final name.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The temporary file's name.
    pub fn temp(&self) -> &Path {
        &self.temp
    }

    /// Flushes the file to disk and renames it onto its final name.
    pub fn commit(mut self) -> io::Result<PathBuf> {
        self.file.sync_all()?;
        std::fs::rename(&self.temp, &self.target)?;
        self.committed = true;
        Ok(std::mem::take(&mut self.target))
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.file.write(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.file.flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if !self.committed {
            // Nothing to do if it cannot be removed: it is hidden, named after the process, and
            // removed as an orphan by the next command that holds the folder's lock.
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// The suffix of every temporary file [`AtomicFile`] makes.
pub const TEMP_SUFFIX: &str = ".tmp";

/// Creates `.NAME.PID.RANDOM.tmp` beside `target` exclusively, trying new random suffixes on a
/// collision.
fn create_temp(target: &Path, name: &std::ffi::OsStr) -> io::Result<(File, PathBuf)> {
    let mut last = None;
    for _ in 0..16 {
        let mut temp_name = std::ffi::OsString::from(".");
        temp_name.push(name);
        temp_name.push(format!(
            ".{}.{:016x}{TEMP_SUFFIX}",
            std::process::id(),
            random_u64()
        ));
        let temp = target.with_file_name(temp_name);
        match create_new(&temp) {
            Ok(file) => return Ok((file, temp)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => return Err(e),
        }
    }
    Err(last.unwrap_or_else(|| io::Error::other("no free temporary name")))
}

/// Opens a new file for writing: refused if anything (a file, a link) has the name.
pub fn create_new(path: &Path) -> io::Result<File> {
    let mut options = std::fs::OpenOptions::new();
    options.write(true).create_new(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NOFOLLOW | libc::O_CLOEXEC);
    }
    options.open(path)
}

/// A random 64-bit number for a temporary name (the standard library's per-process random
/// hash keys, mixed with a counter and the clock): names need only be unpredictable and
/// unlikely to collide, since a collision is retried.
pub fn random_u64() -> u64 {
    use std::hash::{BuildHasher, Hasher};
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u64(COUNTER.fetch_add(1, Ordering::Relaxed));
    h.write_u32(std::process::id());
    if let Ok(t) = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH) {
        h.write_u128(t.as_nanos());
    }
    h.finish()
}

/// Whether `name` is a temporary file's name as [`AtomicFile`] makes them.
/// (`.NAME.PID.RANDOM.tmp`: a process id of digits, 16 hexadecimal digits).
pub fn is_temp_name(name: &str) -> bool {
    let Some(stem) = name.strip_suffix(TEMP_SUFFIX) else {
        return false;
    };
    let mut parts = stem.rsplitn(3, '.');
    let (Some(random), Some(pid), Some(target)) = (parts.next(), parts.next(), parts.next()) else {
        return false;
    };
    target.len() > 1
        && target.starts_with('.')
        && !pid.is_empty()
        && pid.bytes().all(|b| b.is_ascii_digit())
        && random.len() == 16
        && random.bytes().all(|b| b.is_ascii_hexdigit())
}

/// Removes `path` if it exists (a stale output of an earlier run).
pub fn remove_stale(path: &Path) -> io::Result<()> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != io::ErrorKind::NotFound => Err(e),
        _ => Ok(()),
    }
}
