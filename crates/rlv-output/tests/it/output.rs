//! The trajectory files: the CSV's header is the column schema and every number reads back to
//! the same bits as the value recorded in memory (shortest round-trip formatting); the Parquet
//! file has the same columns, typed, with their units, the same bits, and is written in row
//! groups as the run goes.

use std::fs::File;
use std::path::{Path, PathBuf};

use arrow_array::{Array, Float64Array, RecordBatch};
use arrow_schema::DataType;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::basic::{Compression, Encoding};
use rlv_output::{
    CsvRecorder, MemoryRecorder, ParquetRecorder, TrajectoryRecorders, TrajectoryRow, COLUMNS,
    ROW_GROUP_ROWS, SCENARIO_KEY, UNITS, UNIT_KEY, VERSION_KEY,
};
use rlv_sim::{run_scenario, Built, Scenario};

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

/// `paper.ron`, shortened to `seconds`, and built.
fn short_paper(seconds: f64) -> Built {
    let mut s = Scenario::load(&scenarios().join("paper.ron")).unwrap();
    s.duration_s = rlv_scenario::Seconds::new(seconds).unwrap();
    s.build("paper.ron", &scenarios()).unwrap()
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rlv-sim-output-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Equal bits, or both NaN.
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// The rows of a CSV trajectory, checking its header.
fn csv_rows(bytes: &[u8]) -> Vec<Vec<String>> {
    let mut reader = csv::Reader::from_reader(bytes);
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header, COLUMNS);
    reader
        .records()
        .map(|r| r.unwrap().iter().map(String::from).collect())
        .collect()
}

/// A Parquet trajectory read back with parquet's Arrow reader: the file's key-value metadata,
/// the row counts of its row groups, and its batches.
struct ReadBack {
    key_values: Vec<(String, String)>,
    row_groups: Vec<i64>,
    batches: Vec<RecordBatch>,
}

fn read_parquet(bytes: &[u8], name: &str) -> ReadBack {
    let path = temp("read").join(name);
    std::fs::write(&path, bytes).unwrap();
    let builder = ParquetRecordBatchReaderBuilder::try_new(File::open(&path).unwrap()).unwrap();
    let meta = builder.metadata();
    let key_values = meta
        .file_metadata()
        .key_value_metadata()
        .into_iter()
        .flatten()
        .map(|kv| (kv.key.clone(), kv.value.clone().unwrap_or_default()))
        .collect();
    let row_groups = meta.row_groups().iter().map(|g| g.num_rows()).collect();
    // Every column chunk LZ4-compressed, its values byte-stream split (lossless: the values
    // are compared bit for bit below).
    for group in meta.row_groups() {
        for c in group.columns() {
            assert_eq!(c.compression(), Compression::LZ4_RAW, "{}", c.column_path());
            let encodings: Vec<Encoding> = c.encodings().collect();
            assert!(
                encodings.contains(&Encoding::BYTE_STREAM_SPLIT),
                "{}: {encodings:?}",
                c.column_path()
            );
        }
    }
    let schema = builder.schema().clone();
    // The schema: the CSV's columns, in order, non-null Float64 with their units.
    let names: Vec<&str> = schema.fields().iter().map(|f| f.name().as_str()).collect();
    assert_eq!(names, COLUMNS);
    for (field, unit) in schema.fields().iter().zip(UNITS) {
        assert_eq!(field.data_type(), &DataType::Float64, "{}", field.name());
        assert!(!field.is_nullable(), "{}", field.name());
        assert_eq!(
            field.metadata().get(UNIT_KEY).map(String::as_str),
            Some(unit),
            "{}",
            field.name()
        );
    }
    let batches = builder
        .build()
        .unwrap()
        .collect::<Result<Vec<_>, _>>()
        .unwrap();
    ReadBack {
        key_values,
        row_groups,
        batches,
    }
}

/// Every value of `batches`, row by row, compared bit for bit with `rows`.
fn assert_same_rows(batches: &[RecordBatch], rows: &[TrajectoryRow]) {
    let mut k = 0;
    for batch in batches {
        let columns: Vec<&Float64Array> = (0..batch.num_columns())
            .map(|j| batch.column(j).as_any().downcast_ref().unwrap())
            .collect();
        for i in 0..batch.num_rows() {
            let kept = rows[k].values();
            for (j, (column, name)) in columns.iter().zip(COLUMNS).enumerate() {
                assert!(
                    same(column.value(i), kept[j]),
                    "row {k}, {name}: read {:e}, recorded {:e}",
                    column.value(i),
                    kept[j]
                );
            }
            k += 1;
        }
    }
    assert_eq!(k, rows.len());
}

#[test]
fn every_csv_value_reads_back_to_the_same_bits() {
    let b = short_paper(0.3);
    let mut both = (
        MemoryRecorder::new(&b.plant),
        CsvRecorder::new(&b.plant, Vec::new()),
    );
    let report = run_scenario(&b, &mut both);
    assert!(report.stop.is_none());
    let (memory, csv) = both;
    let rows = csv_rows(&csv.finish().unwrap());
    assert_eq!(rows.len(), memory.rows.len());
    assert_eq!(rows.len(), 30, "0.3 s at 1 ms, every 10th sample");
    for (row, kept) in rows.iter().zip(&memory.rows) {
        for ((text, value), name) in row.iter().zip(kept.values()).zip(COLUMNS) {
            let read: f64 = text.parse().unwrap();
            assert!(
                same(read, value),
                "{name}: `{text}` reads as {read:e}, recorded {value:e}"
            );
        }
    }
}

/// The recorder writes the bytes that the `csv` crate's serializer writes for the same rows
/// (header, shortest round-trip numbers, `NaN` and `inf`, line feeds), across its internal
/// buffer's hand-overs, and a header alone for a run without rows.
#[test]
fn csv_bytes_are_those_of_the_csv_crate() {
    let b = short_paper(3.0);
    let mut memory = MemoryRecorder::new(&b.plant);
    let report = run_scenario(&b, &mut memory);
    assert!(report.stop.is_none());
    let mut rows = memory.rows;
    assert!(
        rows.len() * 52 * 20 > 1 << 16,
        "rows span several buffer hand-overs"
    );
    rows[3].h_m = f64::NAN;
    rows[4].v_mps = f64::INFINITY;
    rows[5].gamma_rad = f64::NEG_INFINITY;
    rows[6].chi_rad = -0.0;
    rows[7].lat_rad = 5e-324;
    rows[8].lon_rad = f64::MAX;
    let mut ours = CsvRecorder::new(&b.plant, Vec::new());
    let mut theirs = csv::Writer::from_writer(Vec::new());
    for r in &rows {
        ours.write_row(r).unwrap();
        theirs.serialize(r).unwrap();
    }
    let (ours, theirs) = (ours.finish().unwrap(), theirs.into_inner().unwrap());
    assert_eq!(ours.len(), theirs.len());
    assert!(ours == theirs, "the CSV bytes differ from the csv crate's");
    let header = CsvRecorder::new(&b.plant, Vec::new()).finish().unwrap();
    assert_eq!(String::from_utf8(header).unwrap(), COLUMNS.join(",") + "\n");
}

#[test]
fn parquet_has_the_csv_columns_typed_with_units_and_the_same_bits() {
    let b = short_paper(0.3);
    let mut probes = (
        MemoryRecorder::new(&b.plant),
        TrajectoryRecorders::new(
            &b.plant,
            Some(CsvRecorder::new(&b.plant, Vec::new())),
            Some(ParquetRecorder::new(&b.plant, Vec::new(), &b.scenario().name).unwrap()),
        ),
    );
    let report = run_scenario(&b, &mut probes);
    assert!(report.stop.is_none());
    let (memory, files) = probes;
    let (csv, parquet) = files.finish().unwrap();
    let (csv, parquet) = (csv.unwrap(), parquet.unwrap());
    assert_eq!(&parquet[..4], b"PAR1");
    let read = read_parquet(&parquet, "run.parquet");
    assert_eq!(read.row_groups, [30]);
    assert_same_rows(&read.batches, &memory.rows);
    // The CSV written beside it has the same rows.
    assert_eq!(csv_rows(&csv).len(), memory.rows.len());
    let kv = |key: &str| {
        read.key_values
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.clone())
    };
    assert_eq!(kv(SCENARIO_KEY), Some(b.scenario().name.clone()));
    assert_eq!(kv(VERSION_KEY).as_deref(), Some(env!("CARGO_PKG_VERSION")));
    // A few units spelled out, against a mistake in the declaration.
    for (column, unit) in [
        ("t_s", "s"),
        ("v_mps", "m/s"),
        ("q_radps", "rad/s"),
        ("d_w1", "rad/s^2"),
        ("pitch_moment_cmd_nm", "N m"),
        ("rho_kgpm3", "kg/m^3"),
        ("qbar_pa", "Pa"),
        ("sat_a", "1"),
    ] {
        let j = COLUMNS.iter().position(|c| *c == column).unwrap();
        assert_eq!(UNITS[j], unit, "{column}");
    }
}

#[test]
fn parquet_is_written_in_bounded_row_groups_as_rows_arrive() {
    let b = short_paper(0.01);
    let mut memory = MemoryRecorder::new(&b.plant);
    run_scenario(&b, &mut memory);
    let template = memory.rows[0];
    let mut recorder = ParquetRecorder::new(&b.plant, Vec::new(), "rows").unwrap();
    let total = 2 * ROW_GROUP_ROWS + 5;
    let mut rows = Vec::with_capacity(total);
    for k in 0..total {
        let row = TrajectoryRow {
            t_s: k as f64 * 1e-3,
            h_m: template.h_m + (k as f64).sqrt(),
            rho_kgpm3: if k % 7 == 0 { f64::NAN } else { 1.0 / k as f64 },
            ..template
        };
        recorder.write_row(&row).unwrap();
        rows.push(row);
        // A row group leaves the writer as soon as it is full.
        if k + 1 == ROW_GROUP_ROWS {
            assert_eq!(recorder.row_groups_written(), 1);
        }
    }
    assert_eq!(recorder.row_groups_written(), 2);
    let read = read_parquet(&recorder.finish().unwrap(), "rows.parquet");
    let full = ROW_GROUP_ROWS as i64;
    assert_eq!(read.row_groups, [full, full, 5]);
    assert_same_rows(&read.batches, &rows);
}

#[test]
fn an_empty_parquet_trajectory_is_a_valid_file_with_the_schema() {
    let b = short_paper(0.01);
    let bytes = ParquetRecorder::new(&b.plant, Vec::new(), "empty")
        .unwrap()
        .finish()
        .unwrap();
    let read = read_parquet(&bytes, "empty.parquet");
    assert!(read.row_groups.is_empty());
    assert!(read.batches.iter().all(|b| b.num_rows() == 0));
}
