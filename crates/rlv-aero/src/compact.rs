//! The compact binary form of a database file: what the default database is loaded from.
//!
//! The RON file stays the human-editable source of truth. Parsing it costs about a million
//! characters of text at every start, so `cargo xtask gen-aero` also writes its content in this
//! form beside it (`data/winged-cone.aero.bin`), and `cargo xtask gen-aero --check` proves the
//! committed copy current. Decoding reads the numbers straight from the bytes (no text, no
//! allocation per number) and then goes through the same checks and unit conversion as a parsed
//! file ([`TableSet::from_file_data`](crate::TableSet::from_file_data)), so both forms give the
//! same tables bit for bit.
//!
//! # Layout (all integers and floats little-endian)
//!
//! ```text
//! magic        8 bytes   "RLVAERO\0"
//! version      u32       FORMAT_VERSION
//! source hash  u64       FNV-1a 64 of the RON text this was made from (see `source_hash`)
//! name, description                      strings
//! provenance   u32 count, then strings
//! tables       u32 count, then per table:
//!     coefficient, source                strings
//!     out_of_range u8    0 Clamp, 1 Extrapolate, 2 Error
//!     axes         u32 count, then per axis: quantity, unit (strings), u32 n, n × f64
//!     values       u32 n, n × f64
//! ```
//!
//! A string is a `u32` byte length and UTF-8 bytes. Nothing may follow the last table.

use core::fmt;

use crate::database::{AeroDatabaseFile, AxisFile, DatabaseError, TableFile};
use crate::table::OutOfRange;

/// The first bytes of every compact database.
pub const MAGIC: [u8; 8] = *b"RLVAERO\0";

/// The layout version this crate reads and writes.
pub const FORMAT_VERSION: u32 = 1;

/// The hash recorded in the header: FNV-1a 64 of the RON text the compact form was made from.
/// A test compares it with the hash of the embedded RON file to prove the two are one database.
pub fn ron_hash(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// What is wrong with a compact database (see [`DatabaseError::Compact`], which gives the
/// offset).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum CompactProblem {
    /// The data end in the middle of an item.
    EndsEarly,
    /// The data do not start with [`MAGIC`]: they are not a compact database.
    NotCompact,
    /// The layout version is not [`FORMAT_VERSION`].
    UnsupportedVersion,
    /// A count asks for more items than the rest of the data can hold.
    CountTooLarge,
    /// A string's bytes are not UTF-8.
    StringNotUtf8,
    /// Data follow the last table.
    TrailingBytes,
    /// A table's out-of-range policy code is none of 0, 1, 2.
    UnknownPolicy,
}

impl fmt::Display for CompactProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            CompactProblem::EndsEarly => "the data end early",
            CompactProblem::NotCompact => "not a compact aerodynamic database (wrong magic bytes)",
            CompactProblem::UnsupportedVersion => "unsupported layout version",
            CompactProblem::CountTooLarge => "a count exceeds the data that follow",
            CompactProblem::StringNotUtf8 => "a string is not UTF-8",
            CompactProblem::TrailingBytes => "bytes follow the last table",
            CompactProblem::UnknownPolicy => "unknown out-of-range policy code",
        })
    }
}

/// The compact form of parsed database file data, stamped with the hash of its RON text
/// ([`ron_hash`]).
pub fn encode(data: &AeroDatabaseFile, source_hash: u64) -> Vec<u8> {
    let numbers: usize = data
        .tables
        .iter()
        .map(|t| t.values.len() + t.axes.iter().map(|a| a.points.len()).sum::<usize>())
        .sum();
    let mut out = Writer(Vec::with_capacity(8 * numbers + 4096));
    out.0.extend_from_slice(&MAGIC);
    out.u32(FORMAT_VERSION);
    out.0.extend_from_slice(&source_hash.to_le_bytes());
    out.str(&data.name);
    out.str(&data.description);
    out.count(data.provenance.len());
    for p in &data.provenance {
        out.str(p);
    }
    out.count(data.tables.len());
    for t in &data.tables {
        out.table(t);
    }
    out.0
}

/// The source hash recorded in a compact database's header, if the header is well formed.
pub fn source_hash(bytes: &[u8]) -> Option<u64> {
    let mut r = Reader::new("", bytes);
    r.header().ok()
}

/// Decodes a compact database into file data; `file` names it in errors. Every read is bounds
/// checked: malformed bytes give [`DatabaseError::Compact`] with the offset, never a panic.
pub fn decode(file: &str, bytes: &[u8]) -> Result<AeroDatabaseFile, DatabaseError> {
    let mut r = Reader::new(file, bytes);
    r.header()?;
    let name = r.string()?;
    let description = r.string()?;
    let provenance = (0..r.count(4)?)
        .map(|_| r.string())
        .collect::<Result<_, _>>()?;
    let tables = (0..r.count(16)?)
        .map(|_| r.table())
        .collect::<Result<_, _>>()?;
    if r.pos != bytes.len() {
        return Err(r.error(CompactProblem::TrailingBytes));
    }
    Ok(AeroDatabaseFile {
        name,
        description,
        provenance,
        tables,
    })
}

/// Appends the encoded pieces.
struct Writer(Vec<u8>);

impl Writer {
    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }

    /// A length; the formats' lengths are far below `u32::MAX` (a table of 2³² numbers would
    /// not fit in memory as text either), so saturating is never reached in practice.
    fn count(&mut self, n: usize) {
        self.u32(u32::try_from(n).unwrap_or(u32::MAX));
    }

    fn str(&mut self, s: &str) {
        self.count(s.len());
        self.0.extend_from_slice(s.as_bytes());
    }

    fn floats(&mut self, v: &[f64]) {
        self.count(v.len());
        for x in v {
            self.0.extend_from_slice(&x.to_le_bytes());
        }
    }

    fn table(&mut self, t: &TableFile) {
        self.str(&t.coefficient);
        self.str(&t.source);
        self.0.push(match t.out_of_range {
            OutOfRange::Clamp => 0,
            OutOfRange::Extrapolate => 1,
            OutOfRange::Error => 2,
        });
        self.count(t.axes.len());
        for a in &t.axes {
            self.str(&a.quantity);
            self.str(&a.unit);
            self.floats(&a.points);
        }
        self.floats(&t.values);
    }
}

/// Reads the encoded pieces with bounds checks.
struct Reader<'a> {
    file: &'a str,
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn new(file: &'a str, bytes: &'a [u8]) -> Self {
        Self {
            file,
            bytes,
            pos: 0,
        }
    }

    fn error(&self, problem: CompactProblem) -> DatabaseError {
        DatabaseError::Compact {
            file: self.file.to_owned(),
            offset: self.pos,
            problem,
        }
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], DatabaseError> {
        let end = self
            .pos
            .checked_add(n)
            .filter(|end| *end <= self.bytes.len())
            .ok_or_else(|| self.error(CompactProblem::EndsEarly))?;
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], DatabaseError> {
        let mut a = [0; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }

    /// The magic and the version; returns the source hash.
    fn header(&mut self) -> Result<u64, DatabaseError> {
        if self.array::<8>()? != MAGIC {
            self.pos = 0;
            return Err(self.error(CompactProblem::NotCompact));
        }
        if u32::from_le_bytes(self.array()?) != FORMAT_VERSION {
            self.pos -= 4;
            return Err(self.error(CompactProblem::UnsupportedVersion));
        }
        Ok(u64::from_le_bytes(self.array()?))
    }

    /// A count of items each at least `min_size` bytes long, refused when the rest of the data
    /// cannot hold them (so a corrupt count cannot ask for a huge allocation).
    fn count(&mut self, min_size: usize) -> Result<usize, DatabaseError> {
        let n = u32::from_le_bytes(self.array()?) as usize;
        if n.saturating_mul(min_size) > self.bytes.len() - self.pos {
            self.pos -= 4;
            return Err(self.error(CompactProblem::CountTooLarge));
        }
        Ok(n)
    }

    fn string(&mut self) -> Result<String, DatabaseError> {
        let n = self.count(1)?;
        let start = self.pos;
        let s = std::str::from_utf8(self.take(n)?).map_err(|_| {
            self.pos = start;
            self.error(CompactProblem::StringNotUtf8)
        });
        s.map(str::to_owned)
    }

    fn floats(&mut self) -> Result<Vec<f64>, DatabaseError> {
        let n = self.count(8)?;
        let raw = self.take(8 * n)?;
        Ok(raw
            .chunks_exact(8)
            .map(|c| {
                let mut a = [0; 8];
                a.copy_from_slice(c);
                f64::from_le_bytes(a)
            })
            .collect())
    }

    fn table(&mut self) -> Result<TableFile, DatabaseError> {
        let coefficient = self.string()?;
        let source = self.string()?;
        let out_of_range = match self.array::<1>()?[0] {
            0 => OutOfRange::Clamp,
            1 => OutOfRange::Extrapolate,
            2 => OutOfRange::Error,
            _ => {
                self.pos -= 1;
                return Err(self.error(CompactProblem::UnknownPolicy));
            }
        };
        let axes = (0..self.count(12)?)
            .map(|_| {
                Ok(AxisFile {
                    quantity: self.string()?,
                    unit: self.string()?,
                    points: self.floats()?,
                })
            })
            .collect::<Result<_, DatabaseError>>()?;
        let values = self.floats()?;
        Ok(TableFile {
            coefficient,
            source,
            out_of_range,
            axes,
            values,
        })
    }
}
