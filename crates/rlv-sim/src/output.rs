//! The trajectory: one typed column schema, the CSV recorder and an in-memory recorder.
//!
//! The columns are declared once, in [`TrajectoryRow`]: each field is a column, its name carries
//! the unit (SI and radians), and the CSV header, [`COLUMNS`] and [`TrajectoryRow::values`] are
//! generated from that one declaration.

use std::io::Write;

use cascade_sim::{Flow, Probe, ProbeError, Record};
use rlv_dynamics::{idx, RlvInput, RlvPlant, State};

/// Declares the row struct, the column names and the values in field order, from one list.
macro_rules! trajectory_columns {
    ($($(#[doc = $doc:literal])* $name:ident,)*) => {
        /// One trajectory row: a column per field, the unit in each name.
        #[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
        pub struct TrajectoryRow {
            $($(#[doc = $doc])* pub $name: f64,)*
        }

        /// The column names, in order (the CSV header).
        pub const COLUMNS: &[&str] = &[$(stringify!($name)),*];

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
    t_s,
    /// Altitude, m.
    h_m,
    /// Speed, m/s.
    v_mps,
    /// Flight-path angle γ, rad.
    gamma_rad,
    /// Heading χ, rad.
    chi_rad,
    /// Latitude, rad.
    lat_rad,
    /// Longitude, rad.
    lon_rad,
    /// Angle of attack α, rad.
    alpha_rad,
    /// Sideslip β, rad.
    beta_rad,
    /// Bank μ, rad.
    mu_rad,
    /// Roll rate p, rad/s.
    p_radps,
    /// Pitch rate q, rad/s.
    q_radps,
    /// Yaw rate r, rad/s.
    r_radps,
    /// Commanded α, rad.
    alpha_cmd_rad,
    /// Commanded β, rad.
    beta_cmd_rad,
    /// Commanded μ, rad.
    mu_cmd_rad,
    /// Virtual rate command w̄_d (Eq. (39)), roll, rad/s.
    p_cmd_radps,
    /// Virtual rate command, pitch, rad/s.
    q_cmd_radps,
    /// Virtual rate command, yaw, rad/s.
    r_cmd_radps,
    /// Elastic mode 1 generalized coordinate η₁ (Eq. (1)), normalised so that the vehicle file's
    /// mode shapes give the slopes.
    eta1,
    /// η₂.
    eta2,
    /// η₃.
    eta3,
    /// η̇₁, 1/s.
    eta1_dot,
    /// η̇₂, 1/s.
    eta2_dot,
    /// η̇₃, 1/s.
    eta3_dot,
    /// Commanded roll moment L̄, N·m.
    roll_moment_cmd_nm,
    /// Commanded pitch moment M̄, N·m.
    pitch_moment_cmd_nm,
    /// Commanded yaw moment N̄, N·m.
    yaw_moment_cmd_nm,
    /// Aileron deflection, rad.
    delta_a_rad,
    /// Flap deflection, rad.
    delta_f_rad,
    /// Rudder (tail) deflection, rad.
    delta_t_rad,
    /// True attitude-loop disturbance d_Ω, α component, rad/s.
    d_omega1,
    /// d_Ω, β component, rad/s.
    d_omega2,
    /// d_Ω, μ component, rad/s.
    d_omega3,
    /// Estimate d̂_Ω, α component, rad/s.
    d_omega_hat1,
    /// d̂_Ω, β component, rad/s.
    d_omega_hat2,
    /// d̂_Ω, μ component, rad/s.
    d_omega_hat3,
    /// True rate-loop disturbance d_w, roll, rad/s².
    d_w1,
    /// d_w, pitch, rad/s².
    d_w2,
    /// d_w, yaw, rad/s².
    d_w3,
    /// Estimate d̂_w, roll, rad/s².
    d_w_hat1,
    /// d̂_w, pitch, rad/s².
    d_w_hat2,
    /// d̂_w, yaw, rad/s².
    d_w_hat3,
    /// Air density, kg/m³.
    rho_kgpm3,
    /// Mach number.
    mach,
    /// Dynamic pressure, Pa.
    qbar_pa,
    /// 1 when the aileron is at its limit, else 0.
    sat_a,
    /// 1 when the flap is at its limit, else 0.
    sat_f,
    /// 1 when the rudder is at its limit, else 0.
    sat_t,
    /// ‖ψ̇_w1‖, the filtered rate reference's derivative (Eq. (51)), rad/s².
    psi_dot_norm_radps2,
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

fn csv_error(e: csv::Error) -> ProbeError {
    match e.into_kind() {
        csv::ErrorKind::Io(error) => ProbeError::Io {
            what: "the trajectory",
            error,
        },
        // Rows are flat structs of numbers: only a writer's IO can fail; anything else is named.
        kind => ProbeError::Other {
            what: "writing the trajectory",
            error: format!("{kind:?}").into(),
        },
    }
}

/// Writes the trajectory as CSV: the header, then one row per sample it is shown (decimate it
/// with [`cascade_sim::Every`]). Numbers are written in the shortest form that reads back to
/// the same bits.
pub struct CsvRecorder<'a, W: Write> {
    plant: &'a RlvPlant,
    out: csv::Writer<W>,
    rows: u64,
}

impl<'a, W: Write> CsvRecorder<'a, W> {
    /// A recorder writing to `out`.
    pub fn new(plant: &'a RlvPlant, out: W) -> Self {
        Self {
            plant,
            out: csv::WriterBuilder::new().has_headers(true).from_writer(out),
            rows: 0,
        }
    }

    /// Writes the header if no row was written, flushes, and returns the writer.
    pub fn finish(mut self) -> Result<W, ProbeError> {
        if self.rows == 0 {
            self.out.write_record(COLUMNS).map_err(csv_error)?;
        }
        self.out.flush().map_err(|error| ProbeError::Io {
            what: "the trajectory",
            error,
        })?;
        self.out.into_inner().map_err(|e| ProbeError::Io {
            what: "the trajectory",
            error: std::io::Error::new(e.error().kind(), e.error().to_string()),
        })
    }
}

impl<W: Write> Probe<State, RlvInput> for CsvRecorder<'_, W> {
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        self.out
            .serialize(TrajectoryRow::of(self.plant, r))
            .map_err(csv_error)?;
        self.rows += 1;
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
