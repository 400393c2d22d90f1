//! The file operations of the reproduction, each failing with the path and what was being
//! done.

use std::path::{Path, PathBuf};

use crate::error::ReproduceError;

/// The error of `action` on `path`.
fn failed(path: &Path, action: &'static str) -> impl FnOnce(std::io::Error) -> ReproduceError {
    let path = path.to_path_buf();
    move |source| ReproduceError::Io {
        path,
        action,
        source,
    }
}

/// Creates the folder `dir` and its parents.
pub fn create_dir(dir: &Path) -> Result<(), ReproduceError> {
    std::fs::create_dir_all(dir).map_err(failed(dir, "create"))
}

/// Writes `contents` to `path`.
pub fn write(path: &Path, contents: impl AsRef<[u8]>) -> Result<(), ReproduceError> {
    std::fs::write(path, contents).map_err(failed(path, "write"))
}

/// Creates (or truncates) the file `path`.
pub fn create(path: &Path) -> Result<std::fs::File, ReproduceError> {
    std::fs::File::create(path).map_err(failed(path, "create"))
}

/// The text of the file `path`.
pub fn read(path: &Path) -> Result<String, ReproduceError> {
    std::fs::read_to_string(path).map_err(failed(path, "read"))
}

/// The paths in the folder `dir` whose extension is `extension`, sorted.
pub fn list(dir: &Path, extension: &str) -> Result<Vec<PathBuf>, ReproduceError> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(failed(dir, "list"))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == extension))
        .collect();
    found.sort();
    Ok(found)
}
