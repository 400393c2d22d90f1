//! The trajectory CSV: its header is the column schema, and every number reads back to the
//! same bits as the value recorded in memory (shortest round-trip formatting).

use std::path::Path;

use rlv_sim::output::{CsvRecorder, MemoryRecorder, COLUMNS};
use rlv_sim::{run_scenario, Scenario};

#[test]
fn every_csv_value_reads_back_to_the_same_bits() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut s = Scenario::load(&dir.join("paper.ron")).unwrap();
    s.duration_s = rlv_sim::scenario::Seconds::new(0.3).unwrap();
    let b = s.build("paper.ron", &dir).unwrap();
    let mut both = (
        MemoryRecorder::new(&b.plant),
        CsvRecorder::new(&b.plant, Vec::new()),
    );
    let report = run_scenario(&s, &b, &mut both);
    assert!(report.stop.is_none());
    let (memory, csv) = both;
    let bytes = csv.finish().unwrap();
    let mut reader = csv::Reader::from_reader(bytes.as_slice());
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header, COLUMNS);
    let mut rows = 0;
    for (row, kept) in reader.records().zip(&memory.rows) {
        let row = row.unwrap();
        for ((text, value), name) in row.iter().zip(kept.values()).zip(COLUMNS) {
            let read: f64 = text.parse().unwrap();
            assert!(
                read.to_bits() == value.to_bits() || (read.is_nan() && value.is_nan()),
                "{name}: `{text}` reads as {read:e}, recorded {value:e}"
            );
        }
        rows += 1;
    }
    assert_eq!(rows, memory.rows.len());
    assert_eq!(rows, 30, "0.3 s at 1 ms, every 10th sample");
}
