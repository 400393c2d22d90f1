//! Trajectory rows, the CSV recorder and an in-memory recorder.

use std::io::Write;

use rlv_dynamics::{idx, RlvPlant};

use crate::engine::{Recorder, StepRecord};

/// The trajectory columns: SI units and radians, the unit in each name.
pub const COLUMNS: [&str; 50] = [
    "t_s",
    "h_m",
    "v_mps",
    "gamma_rad",
    "chi_rad",
    "lat_rad",
    "lon_rad",
    "alpha_rad",
    "beta_rad",
    "mu_rad",
    "p_radps",
    "q_radps",
    "r_radps",
    "alpha_cmd_rad",
    "beta_cmd_rad",
    "mu_cmd_rad",
    "p_cmd_radps",
    "q_cmd_radps",
    "r_cmd_radps",
    "eta1",
    "eta2",
    "eta3",
    "eta1_dot",
    "eta2_dot",
    "eta3_dot",
    "roll_moment_cmd_nm",
    "pitch_moment_cmd_nm",
    "yaw_moment_cmd_nm",
    "delta_a_rad",
    "delta_f_rad",
    "delta_t_rad",
    "d_omega1",
    "d_omega2",
    "d_omega3",
    "d_omega_hat1",
    "d_omega_hat2",
    "d_omega_hat3",
    "d_w1",
    "d_w2",
    "d_w3",
    "d_w_hat1",
    "d_w_hat2",
    "d_w_hat3",
    "rho_kgpm3",
    "mach",
    "qbar_pa",
    "sat_a",
    "sat_f",
    "sat_t",
    "psi_dot_norm_radps2",
];

/// One trajectory row, in [`COLUMNS`] order.
pub type Row = [f64; 50];

/// The row of one sample.
pub fn row(plant: &RlvPlant, r: &StepRecord<'_, RlvPlant>, h: f64) -> Row {
    let x = r.x;
    let air = plant.air_data(x[idx::H], x[idx::V]).ok();
    let d = r.input.deflections;
    let mut out = [0.0; 50];
    let values = [
        r.k as f64 * h,
        x[idx::H],
        x[idx::V],
        x[idx::GAMMA],
        x[idx::CHI],
        x[idx::LAT],
        x[idx::LON],
        x[idx::ALPHA],
        x[idx::BETA],
        x[idx::MU],
        x[idx::P],
        x[idx::Q],
        x[idx::R],
    ];
    out[..13].copy_from_slice(&values);
    let vecs = [r.reference.omega_d, r.control.rate_command];
    for (j, v) in vecs.iter().enumerate() {
        out[13 + 3 * j..16 + 3 * j].copy_from_slice(v.as_slice());
    }
    for k in 0..3 {
        out[19 + k] = x[idx::ETA + k];
        out[22 + k] = x[idx::ETA_DOT + k];
    }
    let tail = [
        r.control.u,
        nalgebra::Vector3::new(d.aileron, d.flap, d.tail),
        r.true_disturbance.d_omega,
        r.estimate.d_omega,
        r.true_disturbance.d_w,
        r.estimate.d_w,
    ];
    for (j, v) in tail.iter().enumerate() {
        out[25 + 3 * j..28 + 3 * j].copy_from_slice(v.as_slice());
    }
    out[43] = air.map_or(f64::NAN, |a| a.density);
    out[44] = air.map_or(f64::NAN, |a| a.mach);
    out[45] = air.map_or(f64::NAN, |a| a.qbar);
    for k in 0..3 {
        out[46 + k] = r.input.saturated[k] as u8 as f64;
    }
    out[49] = r.control.rate_reference_dot.norm();
    out
}

/// Writes rows as CSV (one header row, then one row per decimated sample).
pub struct CsvRecorder<'a, W: Write> {
    plant: &'a RlvPlant,
    h: f64,
    out: W,
    header_written: bool,
    line: String,
}

impl<'a, W: Write> CsvRecorder<'a, W> {
    /// A recorder writing to `out`.
    pub fn new(plant: &'a RlvPlant, h: f64, out: W) -> Self {
        Self {
            plant,
            h,
            out,
            header_written: false,
            line: String::with_capacity(50 * 17),
        }
    }

    /// Flushes and returns the writer.
    pub fn finish(mut self) -> std::io::Result<W> {
        if !self.header_written {
            writeln!(self.out, "{}", COLUMNS.join(","))?;
        }
        self.out.flush()?;
        Ok(self.out)
    }
}

impl<W: Write> Recorder<RlvPlant> for CsvRecorder<'_, W> {
    fn record(&mut self, r: &StepRecord<'_, RlvPlant>) -> Result<bool, String> {
        let io = |e: std::io::Error| format!("writing the trajectory failed: {e}");
        if !self.header_written {
            writeln!(self.out, "{}", COLUMNS.join(",")).map_err(io)?;
            self.header_written = true;
        }
        use std::fmt::Write as _;
        let row = row(self.plant, r, self.h);
        self.line.clear();
        for (i, v) in row.iter().enumerate() {
            let sep = if i > 0 { "," } else { "" };
            let _ = write!(self.line, "{sep}{v:.9e}");
        }
        writeln!(self.out, "{}", self.line).map_err(io)?;
        Ok(true)
    }
}

/// Keeps the rows in memory (for figures and tests).
pub struct MemoryRecorder<'a> {
    plant: &'a RlvPlant,
    h: f64,
    /// The rows recorded.
    pub rows: Vec<Row>,
}

impl<'a> MemoryRecorder<'a> {
    /// An empty recorder.
    pub fn new(plant: &'a RlvPlant, h: f64) -> Self {
        Self {
            plant,
            h,
            rows: Vec::new(),
        }
    }

    /// One column by name.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = COLUMNS.iter().position(|c| *c == name)?;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }
}

impl Recorder<RlvPlant> for MemoryRecorder<'_> {
    fn record(&mut self, r: &StepRecord<'_, RlvPlant>) -> Result<bool, String> {
        self.rows.push(row(self.plant, r, self.h));
        Ok(true)
    }
}
