//! The trajectory: one typed column schema, the CSV and Parquet recorders and an in-memory
//! recorder.
//!
//! The columns are declared once, in [`TrajectoryRow`]: each field is a column with its unit
//! (SI and radians; the name carries it too), and the CSV header, [`COLUMNS`], [`UNITS`],
//! [`TrajectoryRow::values`] and the Parquet schema are generated from that one declaration.

use std::io::Write;

use cascade_sim::{Flow, Probe, ProbeError, Record};
use rlv_dynamics::{idx, RlvInput, RlvPlant, State};

mod parquet_recorder;

pub use parquet_recorder::{
    trajectory_schema, writer_properties, ParquetRecorder, ROW_GROUP_ROWS, SCENARIO_KEY, UNIT_KEY,
    VERSION_KEY,
};

/// Declares the row struct, the column names and the values in field order, from one list.
macro_rules! trajectory_columns {
    ($($(#[doc = $doc:literal])* $name:ident = $unit:literal,)*) => {
        /// One trajectory row: a column per field, the unit in each name.
        #[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
        pub struct TrajectoryRow {
            $($(#[doc = $doc])* pub $name: f64,)*
        }

        /// The column names, in order (the CSV header).
        pub const COLUMNS: &[&str] = &[$(stringify!($name)),*];

        /// The unit of each column, in [`COLUMNS`] order (SI; `1` for a dimensionless number),
        /// as the Parquet schema states it.
        pub const UNITS: [&str; COLUMNS.len()] = [$($unit),*];

        impl TrajectoryRow {
            /// The values in [`COLUMNS`] order.
            pub fn values(&self) -> [f64; COLUMNS.len()] {
                [$(self.$name),*]
            }
        }
    };
}

trajectory_columns! {
    /// Time, s.
    t_s = "s",
    /// Altitude, m.
    h_m = "m",
    /// Speed, m/s.
    v_mps = "m/s",
    /// Flight-path angle γ, rad.
    gamma_rad = "rad",
    /// Heading χ, rad.
    chi_rad = "rad",
    /// Latitude, rad.
    lat_rad = "rad",
    /// Longitude, rad.
    lon_rad = "rad",
    /// Angle of attack α, rad.
    alpha_rad = "rad",
    /// Sideslip β, rad.
    beta_rad = "rad",
    /// Bank μ, rad.
    mu_rad = "rad",
    /// Roll rate p, rad/s.
    p_radps = "rad/s",
    /// Pitch rate q, rad/s.
    q_radps = "rad/s",
    /// Yaw rate r, rad/s.
    r_radps = "rad/s",
    /// Commanded α, rad.
    alpha_cmd_rad = "rad",
    /// Commanded β, rad.
    beta_cmd_rad = "rad",
    /// Commanded μ, rad.
    mu_cmd_rad = "rad",
    /// Virtual rate command w̄_d (Eq. (39)), roll, rad/s.
    p_cmd_radps = "rad/s",
    /// Virtual rate command, pitch, rad/s.
    q_cmd_radps = "rad/s",
    /// Virtual rate command, yaw, rad/s.
    r_cmd_radps = "rad/s",
    /// Elastic mode 1 generalized coordinate η₁ (Eq. (1)), normalised so that the vehicle file's
    /// mode shapes give the slopes.
    eta1 = "1",
    /// η₂.
    eta2 = "1",
    /// η₃.
    eta3 = "1",
    /// η̇₁, 1/s.
    eta1_dot = "1/s",
    /// η̇₂, 1/s.
    eta2_dot = "1/s",
    /// η̇₃, 1/s.
    eta3_dot = "1/s",
    /// Commanded roll moment L̄, N·m.
    roll_moment_cmd_nm = "N m",
    /// Commanded pitch moment M̄, N·m.
    pitch_moment_cmd_nm = "N m",
    /// Commanded yaw moment N̄, N·m.
    yaw_moment_cmd_nm = "N m",
    /// Aileron deflection, rad.
    delta_a_rad = "rad",
    /// Flap deflection, rad.
    delta_f_rad = "rad",
    /// Rudder (tail) deflection, rad.
    delta_t_rad = "rad",
    /// True attitude-loop disturbance d_Ω, α component, rad/s.
    d_omega1 = "rad/s",
    /// d_Ω, β component, rad/s.
    d_omega2 = "rad/s",
    /// d_Ω, μ component, rad/s.
    d_omega3 = "rad/s",
    /// Estimate d̂_Ω, α component, rad/s.
    d_omega_hat1 = "rad/s",
    /// d̂_Ω, β component, rad/s.
    d_omega_hat2 = "rad/s",
    /// d̂_Ω, μ component, rad/s.
    d_omega_hat3 = "rad/s",
    /// True rate-loop disturbance d_w, roll, rad/s².
    d_w1 = "rad/s^2",
    /// d_w, pitch, rad/s².
    d_w2 = "rad/s^2",
    /// d_w, yaw, rad/s².
    d_w3 = "rad/s^2",
    /// Estimate d̂_w, roll, rad/s².
    d_w_hat1 = "rad/s^2",
    /// d̂_w, pitch, rad/s².
    d_w_hat2 = "rad/s^2",
    /// d̂_w, yaw, rad/s².
    d_w_hat3 = "rad/s^2",
    /// Air density, kg/m³.
    rho_kgpm3 = "kg/m^3",
    /// Mach number.
    mach = "1",
    /// Dynamic pressure, Pa.
    qbar_pa = "Pa",
    /// 1 when the aileron is at its limit, else 0.
    sat_a = "1",
    /// 1 when the flap is at its limit, else 0.
    sat_f = "1",
    /// 1 when the rudder is at its limit, else 0.
    sat_t = "1",
    /// ‖ψ̇_w1‖, the filtered rate reference's derivative (Eq. (51)), rad/s².
    psi_dot_norm_radps2 = "rad/s^2",
}

impl TrajectoryRow {
    /// The row of one sample.
    pub fn of(plant: &RlvPlant, r: &Record<State, RlvInput>) -> Self {
        let x = &r.x;
        let air = plant.air_data(x[idx::H], x[idx::V]).ok();
        let (d, cmd, w_cmd) = (
            r.input.deflections,
            r.reference.omega_d,
            r.control.rate_command,
        );
        let (u, sat) = (r.control.u, r.input.saturated);
        let (td, est) = (r.true_disturbance, r.estimate);
        let flag = |s: bool| if s { 1.0 } else { 0.0 };
        Self {
            t_s: r.t,
            h_m: x[idx::H],
            v_mps: x[idx::V],
            gamma_rad: x[idx::GAMMA],
            chi_rad: x[idx::CHI],
            lat_rad: x[idx::LAT],
            lon_rad: x[idx::LON],
            alpha_rad: x[idx::ALPHA],
            beta_rad: x[idx::BETA],
            mu_rad: x[idx::MU],
            p_radps: x[idx::P],
            q_radps: x[idx::Q],
            r_radps: x[idx::R],
            alpha_cmd_rad: cmd[0],
            beta_cmd_rad: cmd[1],
            mu_cmd_rad: cmd[2],
            p_cmd_radps: w_cmd[0],
            q_cmd_radps: w_cmd[1],
            r_cmd_radps: w_cmd[2],
            eta1: x[idx::ETA],
            eta2: x[idx::ETA + 1],
            eta3: x[idx::ETA + 2],
            eta1_dot: x[idx::ETA_DOT],
            eta2_dot: x[idx::ETA_DOT + 1],
            eta3_dot: x[idx::ETA_DOT + 2],
            roll_moment_cmd_nm: u[0],
            pitch_moment_cmd_nm: u[1],
            yaw_moment_cmd_nm: u[2],
            delta_a_rad: d.aileron,
            delta_f_rad: d.flap,
            delta_t_rad: d.tail,
            d_omega1: td.d_omega[0],
            d_omega2: td.d_omega[1],
            d_omega3: td.d_omega[2],
            d_omega_hat1: est.d_omega[0],
            d_omega_hat2: est.d_omega[1],
            d_omega_hat3: est.d_omega[2],
            d_w1: td.d_w[0],
            d_w2: td.d_w[1],
            d_w3: td.d_w[2],
            d_w_hat1: est.d_w[0],
            d_w_hat2: est.d_w[1],
            d_w_hat3: est.d_w[2],
            rho_kgpm3: air.map_or(f64::NAN, |a| a.density),
            mach: air.map_or(f64::NAN, |a| a.mach),
            qbar_pa: air.map_or(f64::NAN, |a| a.qbar),
            sat_a: flag(sat[0]),
            sat_f: flag(sat[1]),
            sat_t: flag(sat[2]),
            psi_dot_norm_radps2: r.control.rate_reference_dot.norm(),
        }
    }
}

/// Bytes the CSV recorder gathers before it hands them to its writer.
const CSV_BUFFER: usize = 1 << 16;

/// Writes the trajectory as CSV: the header, then one row per sample it is shown (decimate it
/// with [`cascade_sim::Every`]). Numbers are written in the shortest form that reads back to
/// the same bits (`ryu`; `NaN`, `inf` and `-inf` as such), separated by commas, each row ended by
/// a line feed: the bytes the `csv` crate writes for these rows, without its per-field quoting
/// checks (no number needs quotes).
pub struct CsvRecorder<'a, W: Write> {
    plant: &'a RlvPlant,
    out: W,
    buf: Vec<u8>,
    rows: u64,
}

fn csv_io(error: std::io::Error) -> ProbeError {
    ProbeError::Io {
        what: "the trajectory",
        error,
    }
}

impl<'a, W: Write> CsvRecorder<'a, W> {
    /// A recorder writing to `out`.
    pub fn new(plant: &'a RlvPlant, out: W) -> Self {
        Self {
            plant,
            out,
            buf: Vec::with_capacity(CSV_BUFFER + 4096),
            rows: 0,
        }
    }

    /// Writes the header if no row was written, flushes, and returns the writer.
    pub fn finish(mut self) -> Result<W, ProbeError> {
        if self.rows == 0 {
            self.header();
        }
        self.out.write_all(&self.buf).map_err(csv_io)?;
        self.buf.clear();
        self.out.flush().map_err(csv_io)?;
        Ok(self.out)
    }

    fn header(&mut self) {
        for (i, c) in COLUMNS.iter().enumerate() {
            if i > 0 {
                self.buf.push(b',');
            }
            self.buf.extend_from_slice(c.as_bytes());
        }
        self.buf.push(b'\n');
    }
}

impl<W: Write> CsvRecorder<'_, W> {
    /// Writes one row (what [`Probe::observe`] does with the row of a sample).
    pub fn write_row(&mut self, row: &TrajectoryRow) -> Result<(), ProbeError> {
        if self.rows == 0 {
            self.header();
        }
        let mut number = ryu::Buffer::new();
        for (i, v) in row.values().iter().enumerate() {
            if i > 0 {
                self.buf.push(b',');
            }
            self.buf.extend_from_slice(number.format(*v).as_bytes());
        }
        self.buf.push(b'\n');
        self.rows += 1;
        if self.buf.len() >= CSV_BUFFER {
            self.out.write_all(&self.buf).map_err(csv_io)?;
            self.buf.clear();
        }
        Ok(())
    }
}

impl<W: Write> Probe<State, RlvInput> for CsvRecorder<'_, W> {
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        self.write_row(&TrajectoryRow::of(self.plant, r))?;
        Ok(Flow::Continue)
    }
}

/// Which trajectory files a run writes (`rlv-sim run --format`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Format {
    /// `trajectory.csv` only.
    #[default]
    Csv,
    /// `trajectory.parquet` only.
    Parquet,
    /// Both files, with the same rows.
    Both,
    /// No trajectory file: `summary.json` only (the summary is measured at the full rate
    /// whatever the format).
    None,
}

impl Format {
    /// Whether the CSV file is written.
    pub fn csv(self) -> bool {
        matches!(self, Format::Csv | Format::Both)
    }

    /// Whether the Parquet file is written.
    pub fn parquet(self) -> bool {
        matches!(self, Format::Parquet | Format::Both)
    }
}

/// The trajectory recorders of one run, fed the same rows (each computed once per sample shown):
/// CSV, Parquet, both or neither.
pub struct TrajectoryRecorders<'a, C: Write, P: Write + Send> {
    plant: &'a RlvPlant,
    /// The CSV recorder, if the CSV is written.
    pub csv: Option<CsvRecorder<'a, C>>,
    /// The Parquet recorder, if the Parquet file is written.
    pub parquet: Option<ParquetRecorder<'a, P>>,
}

impl<'a, C: Write, P: Write + Send> TrajectoryRecorders<'a, C, P> {
    /// Recorders for the rows of `plant`'s samples.
    pub fn new(
        plant: &'a RlvPlant,
        csv: Option<CsvRecorder<'a, C>>,
        parquet: Option<ParquetRecorder<'a, P>>,
    ) -> Self {
        Self {
            plant,
            csv,
            parquet,
        }
    }

    /// Finishes every recorder (CSV first) and returns their writers; the first error stops.
    pub fn finish(self) -> Result<(Option<C>, Option<P>), ProbeError> {
        let csv = self.csv.map(CsvRecorder::finish).transpose()?;
        let parquet = self.parquet.map(ParquetRecorder::finish).transpose()?;
        Ok((csv, parquet))
    }
}

impl<C: Write, P: Write + Send> Probe<State, RlvInput> for TrajectoryRecorders<'_, C, P> {
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        if self.csv.is_none() && self.parquet.is_none() {
            return Ok(Flow::Continue);
        }
        let row = TrajectoryRow::of(self.plant, r);
        if let Some(csv) = &mut self.csv {
            csv.write_row(&row)?;
        }
        if let Some(parquet) = &mut self.parquet {
            parquet.write_row(&row)?;
        }
        Ok(Flow::Continue)
    }
}

/// Keeps the rows in memory (for figures and tests).
pub struct MemoryRecorder<'a> {
    plant: &'a RlvPlant,
    /// The rows recorded.
    pub rows: Vec<TrajectoryRow>,
}

impl<'a> MemoryRecorder<'a> {
    /// An empty recorder.
    pub fn new(plant: &'a RlvPlant) -> Self {
        Self {
            plant,
            rows: Vec::new(),
        }
    }

    /// One column by name.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = COLUMNS.iter().position(|c| *c == name)?;
        Some(self.rows.iter().map(|r| r.values()[j]).collect())
    }
}

impl Probe<State, RlvInput> for MemoryRecorder<'_> {
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        self.rows.push(TrajectoryRow::of(self.plant, r));
        Ok(Flow::Continue)
    }
}
