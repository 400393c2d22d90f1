//! The results folder: held by one command at a time, its files hashed and verified, and a new
//! campaign written beside the old one and put in its place only when complete.
//!
//! **Lock.** Every command that writes into a results folder, or reads results to write new
//! ones (a campaign, a merge, a resume, a report, a rerun), holds [`rlv_files::FolderLock`] on
//! it from start to end; the shards of one campaign share it and each holds its own shard's.
//! Holding it, a command knows that every hidden leftover in the folder (an unfinished
//! campaign, a temporary file) belongs to a process that is gone, and removes it.
//!
//! **Integrity.** The manifest lists every file of the campaign's making with its size and
//! SHA-256 ([`OwnFile`]); [`verify`] checks them before anything is read from the folder.
//!
//! **Replacement.** A campaign (or a merge) is written into `DIR/.campaign-R.partial/`. When it
//! is complete, a journal naming the files to retire (the earlier campaign's, as its manifest
//! lists them) and to install is committed into it; then the earlier files are moved into
//! `DIR/.campaign-R.old/`, the new ones into place (the manifest last), and both hidden folders
//! are removed. Until the journal is committed the earlier results are untouched; a command
//! killed after it leaves a journal that the next command holding the lock finishes. Nothing
//! is followed through a symbolic link, and no file that no manifest lists is touched.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{read_manifest, Manifest};
use crate::error::{CampaignError, ResultsProblem};
use rlv_files::{AtomicFile, FolderLock, LockMode};

/// The files a campaign writes at the top of its results folder.
const TABLES: [&str; 3] = ["runs.csv", "runs.parquet", "series.parquet"];

/// The subfolders a campaign and its commands write into.
const SUBFOLDERS: [&str; 3] = ["trajectories", "report", "rerun"];

/// A file of the campaign's making, as the manifest records it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct OwnFile {
    /// The file, relative to the results folder (`/`-separated).
    pub file: String,
    /// Its size, bytes.
    pub bytes: u64,
    /// Its SHA-256, hex.
    pub sha256: String,
}

/// An IO error on `path` while doing `what`.
fn io(path: &Path, what: &'static str) -> impl FnOnce(std::io::Error) -> CampaignError {
    let path = path.display().to_string();
    move |source| CampaignError::Io { path, what, source }
}

/// A refusal about `path`.
fn refuse(path: &Path, problem: ResultsProblem) -> CampaignError {
    CampaignError::Results {
        path: path.display().to_string(),
        problem,
    }
}

/// What a path that is not a regular file is (`None`: a regular file).
fn not_regular(path: &Path) -> Option<String> {
    match std::fs::symlink_metadata(path) {
        Err(_) => Some("missing".into()),
        Ok(m) if m.file_type().is_symlink() => Some("a symbolic link".into()),
        Ok(m) if m.is_dir() => Some("a directory".into()),
        Ok(m) if !m.is_file() => Some("not a regular file".into()),
        Ok(_) => None,
    }
}

/// Whether `rel` is a path inside a results folder as a manifest writes them: relative,
/// `/`-separated, without `.`, `..` or empty parts.
pub(crate) fn inside(rel: &str) -> bool {
    !rel.is_empty()
        && !rel.contains('\\')
        && rel
            .split('/')
            .all(|p| !p.is_empty() && p != "." && p != "..")
        && !Path::new(rel).is_absolute()
}

/// Refuses a symbolic link among the folders between `dir` and `dir/rel`.
fn no_link_between(dir: &Path, rel: &str) -> Result<(), CampaignError> {
    if !inside(rel) {
        return Err(refuse(
            &dir.join("manifest.json"),
            ResultsProblem::Outside {
                file: rel.to_owned(),
            },
        ));
    }
    let mut at = dir.to_path_buf();
    let parts: Vec<&str> = rel.split('/').collect();
    for part in &parts[..parts.len().saturating_sub(1)] {
        at.push(part);
        if std::fs::symlink_metadata(&at).is_ok_and(|m| m.file_type().is_symlink()) {
            return Err(refuse(&at, ResultsProblem::Link));
        }
    }
    Ok(())
}

/// Refuses a subfolder of the results (`trajectories/`, `report/`, `rerun/`) that is a link.
fn no_linked_subfolder(out: &Path) -> Result<(), CampaignError> {
    for sub in SUBFOLDERS {
        let dir = out.join(sub);
        if std::fs::symlink_metadata(&dir).is_ok_and(|m| m.file_type().is_symlink()) {
            return Err(refuse(&dir, ResultsProblem::Link));
        }
    }
    Ok(())
}

/// The size and SHA-256 of `dir/rel`, a regular file reached through no link: its record in a
/// manifest.
pub fn own_file(dir: &Path, rel: &str) -> Result<OwnFile, CampaignError> {
    use sha2::Digest;
    no_link_between(dir, rel)?;
    let path = dir.join(rel);
    if let Some(what) = not_regular(&path) {
        return Err(refuse(&path, ResultsProblem::Absent { what }));
    }
    let mut file = std::fs::File::open(&path).map_err(io(&path, "hashing a result"))?;
    let mut hasher = sha2::Sha256::new();
    let mut buffer = vec![0u8; 1 << 16];
    let mut bytes = 0u64;
    loop {
        let n = match std::io::Read::read(&mut file, &mut buffer) {
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            r => r.map_err(io(&path, "hashing a result"))?,
        };
        if n == 0 {
            break;
        }
        hasher.update(&buffer[..n]);
        bytes += n as u64;
    }
    Ok(OwnFile {
        file: rel.to_owned(),
        bytes,
        sha256: format!("{:x}", hasher.finalize()),
    })
}

/// The records of the files `rels` in `dir`.
fn own_files<'a>(
    dir: &Path,
    rels: impl IntoIterator<Item = &'a str>,
) -> Result<Vec<OwnFile>, CampaignError> {
    rels.into_iter().map(|r| own_file(dir, r)).collect()
}

/// The records of a campaign's files in `dir`: its tables and the trajectories `retained`.
pub(crate) fn result_files(
    dir: &Path,
    retained: &[super::Retained],
) -> Result<Vec<OwnFile>, CampaignError> {
    let kept = retained.iter().map(|r| r.file.as_str());
    own_files(dir, TABLES.iter().copied().chain(kept))
}

/// Checks that every file of the campaign's results that `manifest` lists (its tables and kept
/// trajectories, what the commands read) in `dir` holds what the manifest records, naming the
/// first that does not. The files a report or a rerun added are the folder's own but no
/// command's input: they are not checked.
pub fn verify(dir: &Path, manifest: &Manifest) -> Result<(), CampaignError> {
    for f in &manifest.files {
        let now = own_file(dir, &f.file)?;
        if now.bytes != f.bytes || now.sha256 != f.sha256 {
            return Err(refuse(
                &dir.join(&f.file),
                ResultsProblem::Damaged {
                    bytes: f.bytes,
                    sha256: f.sha256.clone(),
                    found_bytes: now.bytes,
                    found: now.sha256,
                },
            ));
        }
    }
    Ok(())
}

/// Records files a command added to the results in `dir` (a report, a rerun) in its manifest,
/// replacing earlier records of the same files. The caller holds the folder's lock.
pub fn add_files(dir: &Path, rels: &[String]) -> Result<(), CampaignError> {
    let mut manifest = read_manifest(dir)?;
    let new = own_files(dir, rels.iter().map(String::as_str))?;
    manifest.added.retain(|f| !rels.contains(&f.file));
    manifest.added.extend(new);
    manifest.added.sort_by(|a, b| a.file.cmp(&b.file));
    super::write_manifest(dir, &manifest)
}

/// Holds the results folder `out` for `what` (the command, shown to one refused meanwhile),
/// and clears what dead processes left in it: finishes a replacement whose journal was
/// committed, removes unfinished campaigns and temporary files. A shared holder (a shard)
/// clears nothing: others may be writing. Every command that writes into a results folder
/// holds it so; a caller of this library that writes there should too.
pub fn hold(out: &Path, mode: LockMode, what: &str) -> Result<FolderLock, CampaignError> {
    if out.as_os_str().is_empty() {
        return Err(refuse(out, ResultsProblem::EmptyPath));
    }
    let lock = FolderLock::acquire(out, mode, what)?;
    if mode == LockMode::Exclusive {
        no_linked_subfolder(out)?;
        recover(out)?;
    }
    Ok(lock)
}

/// Finishes or removes what commands killed in `out` left (the caller holds it exclusively).
fn recover(out: &Path) -> Result<(), CampaignError> {
    let entries = std::fs::read_dir(out).map_err(io(out, "listing the results folder"))?;
    let mut stages = Vec::new();
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let is_dir = entry.file_type().is_ok_and(|t| t.is_dir());
        if name.starts_with(".campaign-") && is_dir {
            stages.push(name);
        } else if rlv_files::is_temp_name(&name) && entry.file_type().is_ok_and(|t| t.is_file()) {
            rlv_files::remove_stale(&entry.path()).map_err(io(out, "removing an orphan"))?;
        }
    }
    stages.sort();
    for name in &stages {
        let path = out.join(name);
        if let Some(stem) = name.strip_suffix(".partial") {
            match read_journal(&path)? {
                Some(journal) => {
                    roll_forward(out, &path, &out.join(format!("{stem}.old")), &journal)?
                }
                None => remove_dir(&path)?,
            }
        }
    }
    for name in &stages {
        let path = out.join(name);
        if name.ends_with(".old") && path.exists() {
            remove_dir(&path)?;
        }
    }
    for sub in SUBFOLDERS {
        let dir = out.join(sub);
        if std::fs::symlink_metadata(&dir).is_ok_and(|m| m.is_dir()) {
            for entry in std::fs::read_dir(&dir)
                .map_err(io(&dir, "listing"))?
                .flatten()
            {
                let name = entry.file_name().to_string_lossy().into_owned();
                if rlv_files::is_temp_name(&name) && entry.file_type().is_ok_and(|t| t.is_file()) {
                    rlv_files::remove_stale(&entry.path())
                        .map_err(io(&dir, "removing an orphan"))?;
                }
            }
        }
    }
    Ok(())
}

/// Removes a folder of the campaign's own (`remove_dir_all` removes a link inside it, never
/// what the link points to).
fn remove_dir(path: &Path) -> Result<(), CampaignError> {
    std::fs::remove_dir_all(path).map_err(io(path, "removing an unfinished campaign"))
}

/// The files a replacement retires and installs, committed into the new campaign's folder
/// when it is complete.
#[derive(Debug, Serialize, Deserialize)]
struct Journal {
    retire: Vec<String>,
    install: Vec<String>,
}

const JOURNAL: &str = ".journal.json";

fn read_journal(stage: &Path) -> Result<Option<Journal>, CampaignError> {
    let path = stage.join(JOURNAL);
    if !path.is_file() {
        return Ok(None);
    }
    let text = rlv_files::read_text(&path).map_err(|source| CampaignError::Input {
        file: path.display().to_string(),
        source,
    })?;
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|error| refuse(&path, ResultsProblem::ManifestVersion { error }))
}

/// Refuses `out` as a results folder when it holds results files but no manifest of this
/// version (the user's own `runs.csv`, say), or when a subfolder is a symbolic link; else the
/// earlier campaign's manifest, if any.
pub(crate) fn preflight(out: &Path) -> Result<Option<Manifest>, CampaignError> {
    no_linked_subfolder(out)?;
    if let Ok(m) = read_manifest(out) {
        return Ok(Some(m));
    }
    let mut found: Vec<String> = TABLES
        .iter()
        .chain(&["manifest.json"])
        .filter(|f| std::fs::symlink_metadata(out.join(f)).is_ok())
        .map(|f| f.to_string())
        .collect();
    if let Ok(entries) = std::fs::read_dir(out.join("trajectories")) {
        let parquet = entries
            .flatten()
            .filter(|e| e.path().extension().is_some_and(|x| x == "parquet"))
            .count();
        if parquet > 0 {
            found.push(format!("trajectories/ ({parquet} .parquet files)"));
        }
    }
    if !found.is_empty() {
        return Err(refuse(out, ResultsProblem::NotAResultsFolder { found }));
    }
    Ok(None)
}

/// A new campaign's folder beside the results it will replace.
pub(crate) struct Stage {
    out: PathBuf,
    dir: PathBuf,
    old: PathBuf,
    done: bool,
}

impl Stage {
    /// Makes `out/.campaign-R.partial/` (with its `trajectories/`), R random.
    pub(crate) fn begin(out: &Path) -> Result<Self, CampaignError> {
        let stem = format!(".campaign-{:016x}", rlv_files::random_u64());
        let dir = out.join(format!("{stem}.partial"));
        std::fs::create_dir(&dir).map_err(io(&dir, "creating the campaign's folder"))?;
        std::fs::create_dir(dir.join("trajectories"))
            .map_err(io(&dir, "creating the campaign's folder"))?;
        Ok(Self {
            out: out.to_path_buf(),
            old: out.join(format!("{stem}.old")),
            dir,
            done: false,
        })
    }

    /// Where the new campaign is written.
    pub(crate) fn dir(&self) -> &Path {
        &self.dir
    }

    /// Keeps the new results as the results folder `out/NAME` (replacing an earlier one of the
    /// campaign's: a folder with a manifest), leaving `out`'s own untouched.
    pub(crate) fn keep_as(mut self, name: &str) -> Result<PathBuf, CampaignError> {
        let target = self.out.join(name);
        if std::fs::symlink_metadata(&target).is_ok_and(|m| m.file_type().is_symlink()) {
            return Err(refuse(&target, ResultsProblem::Link));
        }
        if target.exists() {
            if read_manifest(&target).is_err() {
                return Err(refuse(
                    &target,
                    ResultsProblem::NotAResultsFolder {
                        found: vec![format!("{name}/")],
                    },
                ));
            }
            remove_dir(&target)?;
        }
        std::fs::rename(&self.dir, &target).map_err(io(&target, "keeping the interrupted runs"))?;
        self.done = true;
        Ok(target)
    }

    /// Puts the new results (the files `new` lists, and `manifest.json`) in the place of
    /// `earlier`'s, whose files (tables, trajectories, added files, manifest) are retired.
    pub(crate) fn commit(
        mut self,
        new: &Manifest,
        earlier: Option<&Manifest>,
    ) -> Result<(), CampaignError> {
        let mut install: Vec<String> = new.files.iter().map(|f| f.file.clone()).collect();
        install.push("manifest.json".into());
        let mut retire: Vec<String> = earlier
            .map(|m| {
                m.files
                    .iter()
                    .chain(&m.added)
                    .map(|f| f.file.clone())
                    .collect()
            })
            .unwrap_or_default();
        retire.push("manifest.json".into());
        let journal = Journal { retire, install };
        let path = self.dir.join(JOURNAL);
        let mut f = AtomicFile::create(&path).map_err(io(&path, "writing the journal"))?;
        let text = serde_json::to_string(&journal).unwrap_or_default();
        std::io::Write::write_all(&mut f, text.as_bytes())
            .map_err(io(&path, "writing the journal"))?;
        f.commit().map_err(io(&path, "writing the journal"))?;
        self.done = true;
        roll_forward(&self.out, &self.dir, &self.old, &journal)
    }
}

impl Drop for Stage {
    fn drop(&mut self) {
        // A campaign that failed before its journal: its folder goes, the earlier results stay.
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}

/// Retires the earlier files into `old` and installs the new ones from `stage`, as `journal`
/// says; each step can be repeated, so a replacement killed half-way is finished by the next
/// command.
fn roll_forward(
    out: &Path,
    stage: &Path,
    old: &Path,
    journal: &Journal,
) -> Result<(), CampaignError> {
    no_linked_subfolder(out)?;
    let retire_one = |rel: &str| -> Result<(), CampaignError> {
        let from = out.join(rel);
        if no_link_between(out, rel).is_err() || std::fs::symlink_metadata(&from).is_err() {
            // Not a path inside the folder, reached through a link, or gone.
            return Ok(());
        }
        let to = old.join(rel);
        if let Some(parent) = to.parent() {
            std::fs::create_dir_all(parent).map_err(io(parent, "retiring an earlier result"))?;
        }
        std::fs::rename(&from, &to).map_err(io(&from, "retiring an earlier result"))
    };
    for rel in journal
        .retire
        .iter()
        .filter(|r| !journal.install.contains(r))
    {
        retire_one(rel)?;
    }
    for rel in &journal.install {
        let from = stage.join(rel);
        if std::fs::symlink_metadata(&from).is_err() {
            continue; // installed before the command was killed
        }
        retire_one(rel)?;
        let to = out.join(rel);
        if let Some(parent) = to.parent() {
            std::fs::create_dir_all(parent).map_err(io(parent, "installing a result"))?;
        }
        std::fs::rename(&from, &to).map_err(io(&to, "installing a result"))?;
    }
    std::fs::create_dir_all(out.join("trajectories"))
        .map_err(io(out, "creating the results folder"))?;
    for dir in [old, stage] {
        if dir.exists() {
            remove_dir(dir)?;
        }
    }
    // A subfolder the earlier campaign's report or reruns made, now empty, goes with them.
    for sub in ["report", "rerun"] {
        let _ = std::fs::remove_dir(out.join(sub));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A replacement killed half-way (the journal committed, the table installed, the earlier
    /// manifest and rerun not yet retired) is finished by the next holder of the folder; a
    /// killed campaign's folder without a journal is removed, the earlier results kept.
    #[test]
    fn the_next_holder_finishes_a_committed_replacement_and_drops_an_uncommitted_one() {
        let out = std::env::temp_dir().join(format!(
            "rlv-campaign-recover-{}-{:x}",
            std::process::id(),
            rlv_files::random_u64()
        ));
        let stage = out.join(".campaign-01.partial");
        let old = out.join(".campaign-01.old");
        for d in [&out.join("rerun"), &stage, &old] {
            std::fs::create_dir_all(d).unwrap();
        }
        let write = |p: &Path, t: &str| std::fs::write(p, t).unwrap();
        write(&old.join("runs.csv"), "earlier table");
        write(&out.join("runs.csv"), "new table");
        write(&out.join("manifest.json"), "earlier manifest");
        write(&out.join("rerun/r.parquet"), "earlier rerun");
        write(&out.join("notes.txt"), "the user's");
        write(&stage.join("manifest.json"), "new manifest");
        let journal = Journal {
            retire: vec![
                "runs.csv".into(),
                "rerun/r.parquet".into(),
                "manifest.json".into(),
            ],
            install: vec!["runs.csv".into(), "manifest.json".into()],
        };
        write(
            &stage.join(JOURNAL),
            &serde_json::to_string(&journal).unwrap(),
        );
        let killed = out.join(".campaign-02.partial");
        std::fs::create_dir_all(&killed).unwrap();
        write(&killed.join("runs.csv"), "unfinished");
        let lock = hold(&out, LockMode::Exclusive, "test").unwrap();
        let read = |p: &str| std::fs::read_to_string(out.join(p)).unwrap();
        assert_eq!(read("runs.csv"), "new table");
        assert_eq!(read("manifest.json"), "new manifest");
        assert_eq!(read("notes.txt"), "the user's");
        assert!(!out.join("rerun").exists());
        let left: Vec<_> = std::fs::read_dir(&out)
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with(".campaign"))
            .collect();
        assert!(left.is_empty(), "{left:?}");
        drop(lock);
        std::fs::remove_dir_all(&out).unwrap();
    }
}
