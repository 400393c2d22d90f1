//! A lock on a folder, held for the whole of a command that writes into it.
//!
//! The lock is an advisory lock (`flock`) on a hidden file in the folder, [`LOCK_FILE`] or a
//! name of the caller's: the operating system releases it when its holder exits, however it
//! exits, so a lock file left by a killed process is recognised as stale by the next command,
//! which takes it over (and says so: [`FolderLock::took_over`]). An exclusive holder writes its
//! process id, host and command into the file, which a refused command prints. Linux's NFS
//! client carries `flock` to the server as a byte-range lock, so the lock holds across the
//! nodes of a cluster that share the folder.

use std::fs::File;
use std::io::{self, Read, Seek, Write};
use std::path::{Path, PathBuf};

/// The lock file of a folder.
pub const LOCK_FILE: &str = ".rlv-sim.lock";

/// How a folder is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LockMode {
    /// One holder, no other (a campaign, a merge, a report, a run).
    Exclusive,
    /// Many holders that write into parts of their own (the shards of a campaign), none
    /// exclusive.
    Shared,
}

/// Why a folder could not be locked.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LockError {
    /// Another command holds the lock.
    #[error(
        "{} is in use by {holder}; wait for it to finish, or write into another folder",
        .folder.display()
    )]
    Held {
        /// The folder.
        folder: PathBuf,
        /// Who holds it: the holder's process id, host and command when it is an exclusive
        /// holder, else the shards that share it.
        holder: String,
        /// The holder's process id, when known.
        pid: Option<u32>,
    },
    /// The lock file is a symbolic link (not one this program makes).
    #[error("{} is a symbolic link; remove it (a lock file is never a link)", .path.display())]
    Link {
        /// The lock file.
        path: PathBuf,
    },
    /// The lock file could not be made, opened or locked.
    #[error("{}: {error}", .path.display())]
    Io {
        /// The lock file.
        path: PathBuf,
        /// The operating system's error.
        error: io::Error,
    },
}

/// A held lock on a folder, released when dropped.
#[derive(Debug)]
pub struct FolderLock {
    file: File,
    path: PathBuf,
    mode: LockMode,
    took_over: Option<String>,
}

impl FolderLock {
    /// Locks `dir` (which must exist) through its [`LOCK_FILE`], for `what` (the command, shown
    /// to a command refused meanwhile).
    pub fn acquire(dir: &Path, mode: LockMode, what: &str) -> Result<Self, LockError> {
        Self::acquire_named(dir, LOCK_FILE, mode, what)
    }

    /// Locks `dir` through the lock file `name` in it (a part of the folder with a lock of
    /// its own, such as one shard's).
    pub fn acquire_named(
        dir: &Path,
        name: &str,
        mode: LockMode,
        what: &str,
    ) -> Result<Self, LockError> {
        let path = dir.join(name);
        let io = |error| LockError::Io {
            path: path.clone(),
            error,
        };
        // A releasing exclusive holder removes the file; one opened just before that is
        // locked in vain, which the identity check below sees: then the file is opened again.
        for _ in 0..64 {
            if std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_symlink()) {
                return Err(LockError::Link { path });
            }
            let mut file = open_lock_file(&path).map_err(io)?;
            let locked = match mode {
                LockMode::Exclusive => file.try_lock(),
                LockMode::Shared => file.try_lock_shared(),
            };
            match locked {
                Ok(()) => {}
                Err(std::fs::TryLockError::WouldBlock) => {
                    let text = read_holder(&mut file);
                    return Err(held(dir, &text));
                }
                Err(std::fs::TryLockError::Error(e)) => return Err(io(e)),
            }
            if !same_file(&file, &path) {
                continue;
            }
            let text = read_holder(&mut file);
            let took_over = (mode == LockMode::Exclusive && !text.trim().is_empty())
                .then(|| text.trim().to_owned());
            // Anyone who may share the folder may lock it (a file made by another user's
            // command is theirs to chmod; where it is not, the open above says so).
            #[cfg(unix)]
            {
                use std::os::unix::fs::PermissionsExt;
                let _ = file.set_permissions(std::fs::Permissions::from_mode(0o666));
            }
            // No exclusive holder can exist now: a dead one's line goes, so that a refusal
            // while shards hold the folder does not name it.
            if mode == LockMode::Shared && !text.is_empty() {
                let _ = file.set_len(0);
            }
            if mode == LockMode::Exclusive {
                file.set_len(0).map_err(io)?;
                file.rewind().map_err(io)?;
                writeln!(
                    file,
                    "pid={} host={} command={}",
                    std::process::id(),
                    host(),
                    what.replace(['\n', '\r'], " ")
                )
                .map_err(io)?;
            }
            return Ok(Self {
                file,
                path,
                mode,
                took_over,
            });
        }
        Err(io(io::Error::other(
            "the lock file kept being replaced; try again",
        )))
    }

    /// The holder of a lock that was found stale (its process gone) and taken over: its
    /// `pid=… host=… command=…` line.
    pub fn took_over(&self) -> Option<&str> {
        self.took_over.as_deref()
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for FolderLock {
    fn drop(&mut self) {
        // An exclusive holder removes the file while it still holds it (a shared one cannot
        // know whether it is the last); the kernel releases the lock when the file closes.
        if self.mode == LockMode::Exclusive {
            let _ = std::fs::remove_file(&self.path);
        }
        let _ = self.file.unlock();
    }
}

/// Opens (creating if missing) the lock file, never through a link.
fn open_lock_file(path: &Path) -> io::Result<File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true).write(true).create(true).truncate(false);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NOFOLLOW | libc::O_CLOEXEC);
    }
    options.open(path)
}

/// Whether the open `file` is still the file at `path`.
fn same_file(file: &File, path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (file.metadata(), std::fs::symlink_metadata(path)) {
            (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = (file, path);
        true
    }
}

/// The holder line in a lock file (at most 1 kB of it).
fn read_holder(file: &mut File) -> String {
    let mut text = String::new();
    let _ = file.rewind();
    let _ = file.take(1024).read_to_string(&mut text);
    text
}

/// The refusal for a lock held by the writer of `text`.
fn held(dir: &Path, text: &str) -> LockError {
    let text = text.trim();
    let field = |key: &str| {
        text.split_whitespace()
            .find_map(|w| w.strip_prefix(key))
            .map(str::to_owned)
    };
    let pid = field("pid=").and_then(|p| p.parse().ok());
    let holder = match (pid, text.split_once("command=")) {
        (Some(pid), Some((_, command))) => format!(
            "process {pid} on {} (`{}`)",
            field("host=").unwrap_or_else(|| "this host".into()),
            command.trim()
        ),
        _ => "the shards being written into it (`rlv-sim campaign --shard`)".into(),
    };
    LockError::Held {
        folder: dir.to_owned(),
        holder,
        pid,
    }
}

/// This machine's name, for the lock file (`unknown` where it cannot be read).
fn host() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| std::fs::read_to_string("/etc/hostname"))
        .map(|h| h.trim().replace(char::is_whitespace, "_"))
        .ok()
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "unknown".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!(
            "rlv-files-lock-{name}-{}-{:x}",
            std::process::id(),
            crate::random_u64()
        ));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn an_exclusive_lock_refuses_a_second_holder_with_its_pid_and_is_released_on_drop() {
        let d = scratch("exclusive");
        let first = FolderLock::acquire(&d, LockMode::Exclusive, "rlv-sim campaign a.ron").unwrap();
        assert!(first.took_over().is_none());
        for mode in [LockMode::Exclusive, LockMode::Shared] {
            match FolderLock::acquire(&d, mode, "second").unwrap_err() {
                LockError::Held { holder, pid, .. } => {
                    assert_eq!(pid, Some(std::process::id()));
                    assert!(holder.contains("rlv-sim campaign a.ron"), "{holder}");
                }
                e => panic!("{e}"),
            }
        }
        drop(first);
        assert!(
            !d.join(LOCK_FILE).exists(),
            "an exclusive holder removes its file"
        );
        FolderLock::acquire(&d, LockMode::Exclusive, "third").unwrap();
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn shared_locks_coexist_and_keep_an_exclusive_one_out() {
        let d = scratch("shared");
        let a = FolderLock::acquire(&d, LockMode::Shared, "shard 0/2").unwrap();
        let b = FolderLock::acquire(&d, LockMode::Shared, "shard 1/2").unwrap();
        match FolderLock::acquire(&d, LockMode::Exclusive, "merge").unwrap_err() {
            LockError::Held { holder, pid, .. } => {
                assert_eq!(pid, None);
                assert!(holder.contains("shards"), "{holder}");
            }
            e => panic!("{e}"),
        }
        drop((a, b));
        FolderLock::acquire(&d, LockMode::Exclusive, "merge").unwrap();
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn the_lock_file_of_a_dead_process_is_taken_over_and_a_link_is_refused() {
        let d = scratch("stale");
        // What a holder killed before its drop leaves: the file with its line, not locked.
        std::fs::write(d.join(LOCK_FILE), "pid=999999 host=h command=killed\n").unwrap();
        let lock = FolderLock::acquire(&d, LockMode::Exclusive, "new").unwrap();
        assert_eq!(lock.took_over(), Some("pid=999999 host=h command=killed"));
        drop(lock);
        #[cfg(unix)]
        {
            let target = d.join("elsewhere");
            std::fs::write(&target, "the user's").unwrap();
            std::os::unix::fs::symlink(&target, d.join(LOCK_FILE)).unwrap();
            assert!(matches!(
                FolderLock::acquire(&d, LockMode::Exclusive, "x").unwrap_err(),
                LockError::Link { .. }
            ));
            assert_eq!(std::fs::read_to_string(&target).unwrap(), "the user's");
        }
        std::fs::remove_dir_all(&d).unwrap();
    }
}
