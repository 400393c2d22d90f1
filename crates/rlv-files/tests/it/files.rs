//! Bounded input files and atomic outputs.

use std::io::Write;
use std::path::{Path, PathBuf};

use rlv_files::{self as files, AtomicFile, FileError};

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rlv-sim-files-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// An uncommitted output leaves nothing behind; a committed one appears whole under its name,
/// replacing the old file only then.
#[test]
fn an_output_appears_only_when_committed() {
    let dir = temp("atomic");
    let target = dir.join("out.csv");
    std::fs::write(&target, "old\n").unwrap();
    {
        let mut f = AtomicFile::create(&target).unwrap();
        f.write_all(b"half a ro").unwrap();
        assert!(f.temp().exists());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "old\n");
    }
    assert_eq!(names(&dir), ["out.csv"], "the temporary file is removed");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "old\n");
    let mut f = AtomicFile::create(&target).unwrap();
    f.write_all(b"a,b\n1,2\n").unwrap();
    assert_eq!(f.commit().unwrap(), target);
    assert_eq!(names(&dir), ["out.csv"]);
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "a,b\n1,2\n");
    files::remove_stale(&target).unwrap();
    files::remove_stale(&target).unwrap();
    assert!(names(&dir).is_empty());
}

/// The size cap is exact, whatever the file says of itself; invalid UTF-8 is located; each
/// error has its kind.
#[test]
fn reading_is_bounded_and_locates_invalid_text() {
    let dir = temp("read");
    let p = dir.join("f.ron");
    for (bytes, limit, expected) in [
        (&b"12345"[..], 5, Ok("12345")),
        (b"123456", 5, Err(("it has more than 5 bytes", "too_large"))),
        (
            b"ab\ncd\xff",
            100,
            Err(("byte 5 (line 2, column 3) is not UTF-8 text", "not_utf8")),
        ),
        (b"\xc3", 100, Err(("byte 0 (line 1, column 1)", "not_utf8"))),
        ("é\nàb\u{80}".as_bytes(), 100, Ok("é\nàb\u{80}")),
    ] {
        std::fs::write(&p, bytes).unwrap();
        match (files::read_text_capped(&p, limit), expected) {
            (Ok(t), Ok(e)) => assert_eq!(t, e),
            (Err(e), Err((words, kind))) => {
                assert!(e.to_string().starts_with(words), "{e}");
                assert_eq!(e.kind(), kind);
                assert_eq!(e.path(), p);
            }
            (got, want) => panic!("{bytes:?}: {got:?}, expected {want:?}"),
        }
    }
    let e = files::read_text(&dir).unwrap_err();
    assert!(
        matches!(
            e,
            FileError::NotRegular {
                kind: "directory",
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(e.kind(), "not_regular");
    let e = files::read_text(&dir.join("missing")).unwrap_err();
    assert!(matches!(e, FileError::Io { .. }), "{e}");
    assert_eq!(e.kind(), "io");
}

/// Temporary names are unpredictable and made exclusively: two outputs of one target at once
/// get different files, and `create_new` refuses a name that a link (or any file) holds, so a
/// link planted in the folder is never written through.
#[test]
fn temporary_files_are_created_exclusively_under_random_names() {
    let dir = temp("exclusive");
    let target = dir.join("runs.csv");
    let a = AtomicFile::create(&target).unwrap();
    let b = AtomicFile::create(&target).unwrap();
    assert_ne!(a.temp(), b.temp());
    for t in [a.temp(), b.temp()] {
        let name = t.file_name().unwrap().to_str().unwrap();
        assert!(files::is_temp_name(name), "{name}");
        assert!(name.starts_with(".runs.csv."), "{name}");
    }
    drop((a, b));
    assert!(names(&dir).is_empty());
    #[cfg(unix)]
    {
        let victim = dir.join("victim");
        std::fs::write(&victim, "the user's file\n").unwrap();
        let link = dir.join(".planted.tmp");
        std::os::unix::fs::symlink(&victim, &link).unwrap();
        let e = files::create_new(&link).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::AlreadyExists, "{e}");
        assert_eq!(
            std::fs::read_to_string(&victim).unwrap(),
            "the user's file\n"
        );
    }
}

/// Only names of the temporary files `AtomicFile` makes count as such (a user's `.notes.tmp`
/// is not one).
#[test]
fn only_atomic_files_temporary_names_are_recognised() {
    for (name, is) in [
        (".runs.csv.1234.00000000000000ff.tmp", true),
        (".a.b.c.7.0123456789abcdef.tmp", true),
        (".my-notes.tmp", false),
        (".runs.csv.12x4.00000000000000ff.tmp", false),
        (".runs.csv.1234.ff.tmp", false),
        ("runs.csv.1234.00000000000000ff.tmp", false),
        (".runs.csv.1234.00000000000000ff", false),
    ] {
        assert_eq!(files::is_temp_name(name), is, "{name}");
    }
}
