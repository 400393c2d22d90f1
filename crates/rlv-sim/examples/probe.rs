use rlv_sim::{engine::NoRecorder, run_scenario, Scenario};
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let mut s = Scenario::load(std::path::Path::new(&path)).unwrap();
    for kv in std::env::args().skip(2) {
        let _ = kv;
    }
    s.duration_s = std::env::var("DUR")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(s.duration_s);
    let b = s.build(&path, std::path::Path::new(".")).unwrap();
    let t0 = std::time::Instant::now();
    let r = run_scenario(&s, &b, &mut NoRecorder);
    println!("{}", serde_json::to_string_pretty(&r.summary).unwrap());
    eprintln!("wall {:?}", t0.elapsed());
}
