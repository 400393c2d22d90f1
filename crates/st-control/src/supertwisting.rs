//! The paper's cascade super-twisting controller, Theorems 2 and 4.

use cascade_core::{
    over_norm_pow, unit, BlockError, CascadeSample, CommandFilter, ControlOutput, Controller,
    DisturbanceEstimate, OutputAhead, Power, Reference, Vec3,
};

use crate::{invert, same_bits, ControlError, KeptInverse, ReachingGains, SurfaceGains};

/// Which derivative of the fast surface the law uses (paper notes, item 11).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum SurfaceDerivative {
    /// ((m+n)/n) l₁|E|^{m/n} + ((n+m)/m) l₂|E|^{n/m}: the derivative of (37)/(60).
    Corrected,
    /// (m/n) l₁|E|^{m/n} + (n/m) l₂|E|^{n/m}: the coefficients as printed in (39)/(62).
    AsPrinted,
}

/// How the Ė inside laws (39) and (62) is obtained (paper notes, item 12).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum AlgebraicLoop {
    /// Solve (l₀I + D)Ė = reaching law exactly for the command.
    Exact,
    /// Evaluate Ė with the measured rate (or last input), a literal reading of (39)/(62).
    MeasuredRate,
}

/// Where the command filter starts (paper notes, item 26).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum FilterStart {
    /// At the first virtual command w̄_d(0): no step into the inner loop at t = 0.
    FirstCommand,
    /// At the measured rate w(0).
    MeasuredRate,
}

/// One loop: surface and reaching-law gains, and the two choices above.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StLoop {
    surface: SurfaceGains,
    reaching: ReachingGains,
    derivative: SurfaceDerivative,
    algebraic_loop: AlgebraicLoop,
    /// The exponents m/n and n/m, classified once at construction.
    exponents: [Power; 2],
}

impl StLoop {
    /// A checked loop.
    pub fn new(
        which: &str,
        surface: SurfaceGains,
        reaching: ReachingGains,
        derivative: SurfaceDerivative,
        algebraic_loop: AlgebraicLoop,
    ) -> Result<Self, ControlError> {
        surface.validate(which)?;
        reaching.validate(which)?;
        Ok(Self {
            surface,
            reaching,
            derivative,
            algebraic_loop,
            exponents: [
                Power::new(surface.m / surface.n),
                Power::new(surface.n / surface.m),
            ],
        })
    }

    /// Surface (37) or (60).
    pub fn surface_gains(&self) -> &SurfaceGains {
        &self.surface
    }

    /// Reaching law (38) or (61).
    pub fn reaching_gains(&self) -> &ReachingGains {
        &self.reaching
    }

    /// Surface derivative.
    pub fn derivative(&self) -> SurfaceDerivative {
        self.derivative
    }

    /// Algebraic loop.
    pub fn algebraic_loop(&self) -> AlgebraicLoop {
        self.algebraic_loop
    }

    /// The fast surface S(E) of Eq. (37)/(60).
    pub fn surface(&self, e: &Vec3) -> Vec3 {
        self.surface_from(e, &self.powers(e))
    }

    /// |E_i|^{m/n} and |E_i|^{n/m}: the two powers both S and D(E) are built from, since
    /// sig^{(m+n)/n}(E) = E|E|^{m/n} and d/dE of it is ((m+n)/n)|E|^{m/n}.
    fn powers(&self, e: &Vec3) -> (Vec3, Vec3) {
        let [mn, nm] = self.exponents;
        (e.map(|x| mn.of_abs(x.abs())), e.map(|x| nm.of_abs(x.abs())))
    }

    fn surface_from(&self, e: &Vec3, (p1, p2): &(Vec3, Vec3)) -> Vec3 {
        let g = &self.surface;
        g.l0 * e + g.l1 * e.component_mul(p1) + g.l2 * e.component_mul(p2)
    }

    /// The diagonal of D(E), where Ṡ = (l₀I + D(E))Ė.
    fn d_diag(&self, (p1, p2): &(Vec3, Vec3)) -> Vec3 {
        let g = &self.surface;
        let (c1, c2) = match self.derivative {
            SurfaceDerivative::Corrected => ((g.m + g.n) / g.n, (g.n + g.m) / g.m),
            SurfaceDerivative::AsPrinted => (g.m / g.n, g.n / g.m),
        };
        g.l1 * c1 * p1 + g.l2 * c2 * p2
    }

    /// The reaching-law value ρ = −λ₁S − λ₂S/‖S‖^{1/2} + z of Eq. (38)/(61).
    fn reaching_law(&self, s: &Vec3, z: &Vec3) -> Vec3 {
        let r = &self.reaching;
        -r.lambda1 * s - r.lambda2 * over_norm_pow(s, 0.5) + z
    }

    /// ż = −λ₃S − λ₄S/‖S‖.
    fn z_rate(&self, s: &Vec3) -> Vec3 {
        -self.reaching.lambda3 * s - self.reaching.lambda4 * unit(s)
    }

    /// The Ė that the command must produce, given the tracking error E, the reaching-law value
    /// ρ and (for MeasuredRate) the error rate Ė at the measured state.
    fn commanded_error_rate(
        &self,
        powers: &(Vec3, Vec3),
        rho: &Vec3,
        e_dot_measured: &Vec3,
    ) -> Vec3 {
        let d = self.d_diag(powers);
        let l0 = self.surface.l0;
        match self.algebraic_loop {
            AlgebraicLoop::Exact => rho.component_div(&d.add_scalar(l0)),
            AlgebraicLoop::MeasuredRate => (rho - d.component_mul(e_dot_measured)) / l0,
        }
    }
}

/// The cascade super-twisting controller: outer loop (Theorem 2), command filter (Theorem 3),
/// inner loop (Theorem 4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SuperTwistingCascade<F> {
    /// Attitude loop (37)–(39).
    pub outer: StLoop,
    /// Rate loop (60)–(62).
    pub inner: StLoop,
    /// Command filter giving ψ_w1, ψ̇_w1.
    pub filter: F,
    /// Where the filter starts.
    pub filter_start: FilterStart,
}

/// Controller state: the super-twisting integrators z_Ω, z_w, the filter state and the last input.
#[derive(Debug, Clone)]
pub struct StState<S> {
    /// z_Ω of Eq. (39).
    pub z_omega: Vec3,
    /// z_w of Eq. (62).
    pub z_w: Vec3,
    /// The command filter's state.
    pub filter: S,
    /// The input of the previous sample (for [`AlgebraicLoop::MeasuredRate`] in the inner loop).
    pub last_u: Vec3,
    /// F_w⁻¹ of Eq. (62), kept while F_w is unchanged.
    pub f_w_inverse: KeptInverse,
}

impl<F: CommandFilter> SuperTwistingCascade<F> {
    /// The virtual rate command w̄_d of Eq. (39) and the surface S_Ω.
    pub fn virtual_rate_command(
        &self,
        z_omega: &Vec3,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
    ) -> Result<(Vec3, Vec3), BlockError> {
        // First in program order: the inversion depends on the sample only, so its divisions
        // overlap the fractional powers of the surface.
        let g_inv = invert(&y.terms.g_omega, "G_Ω", y.t)?;
        let e = y.omega - r.omega_d;
        let powers = self.outer.powers(&e);
        let s = self.outer.surface_from(&e, &powers);
        let rho = self.outer.reaching_law(&s, z_omega);
        let e_dot_measured = y.terms.attitude_drift(&y.w) + d_hat.d_omega - r.omega_d_dot;
        let e_dot = self
            .outer
            .commanded_error_rate(&powers, &rho, &e_dot_measured);
        Ok((
            g_inv * (e_dot - y.terms.f_omega - d_hat.d_omega + r.omega_d_dot),
            s,
        ))
    }

    /// The moment command u of Eq. (62) and the surface S_w, for the reference (ψ, ψ̇), with
    /// the integrator z_w, the previous input and the kept F_w⁻¹ of `st`.
    pub fn moment_command(
        &self,
        st: &mut StState<F::State>,
        y: &CascadeSample,
        psi: &Vec3,
        psi_dot: &Vec3,
        d_hat: &DisturbanceEstimate,
    ) -> Result<(Vec3, Vec3), BlockError> {
        let part = self.inner_surface(&st.z_w, y, psi);
        Ok((self.inner_input(&part, st, y, psi_dot, d_hat)?, part.s))
    }

    /// The part of the inner loop (60)–(61) that needs the reference ψ but not ψ̇: the error,
    /// its powers, the surface S_w and the reaching-law value.
    fn inner_surface(&self, z_w: &Vec3, y: &CascadeSample, psi: &Vec3) -> InnerSurface {
        let e = y.w - psi;
        let powers = self.inner.powers(&e);
        let s = self.inner.surface_from(&e, &powers);
        InnerSurface {
            psi: *psi,
            rho: self.inner.reaching_law(&s, z_w),
            powers,
            s,
        }
    }

    /// The input of Eq. (62) from the inner surface terms and ψ̇.
    fn inner_input(
        &self,
        part: &InnerSurface,
        st: &mut StState<F::State>,
        y: &CascadeSample,
        psi_dot: &Vec3,
        d_hat: &DisturbanceEstimate,
    ) -> Result<Vec3, BlockError> {
        let e_dot_measured = y.terms.rate_drift(&y.w, &st.last_u) + d_hat.d_w - psi_dot;
        let e_dot = self
            .inner
            .commanded_error_rate(&part.powers, &part.rho, &e_dot_measured);
        let f_inv = st.f_w_inverse.of(&y.terms.f_w, "F_w", y.t)?;
        Ok(f_inv * (e_dot - y.terms.g_w * y.w - d_hat.d_w + psi_dot))
    }
}

/// The inner loop's terms that precede ψ̇ (see [`SuperTwistingCascade::moment_command`]).
struct InnerSurface {
    /// The reference they were computed for.
    psi: Vec3,
    powers: (Vec3, Vec3),
    s: Vec3,
    rho: Vec3,
}

impl<F: OutputAhead> Controller for SuperTwistingCascade<F> {
    type State = StState<F::State>;

    fn init(
        &self,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
    ) -> Result<Self::State, BlockError> {
        let start = match self.filter_start {
            FilterStart::FirstCommand => self.virtual_rate_command(&Vec3::zeros(), y, r, d_hat)?.0,
            FilterStart::MeasuredRate => y.w,
        };
        Ok(StState {
            z_omega: Vec3::zeros(),
            z_w: Vec3::zeros(),
            filter: self.filter.init(&start),
            last_u: Vec3::zeros(),
            f_w_inverse: KeptInverse::default(),
        })
    }

    fn step(
        &self,
        st: &mut Self::State,
        y: &CascadeSample,
        r: &Reference,
        d_hat: &DisturbanceEstimate,
        dt: f64,
    ) -> Result<ControlOutput, BlockError> {
        // The filter's output at this sample does not depend on the command it is given now
        // (`OutputAhead::output`), so the inner surface is computed first and its latency
        // overlaps the outer loop's; the order of the arithmetic, hence every bit, is unchanged.
        let early = self
            .filter
            .output(&st.filter)
            .map(|psi| self.inner_surface(&st.z_w, y, &psi));
        let (w_d, s_omega) = self.virtual_rate_command(&st.z_omega, y, r, d_hat)?;
        let (psi, psi_dot) = self.filter.step(&mut st.filter, &w_d, dt);
        let inner = match early {
            Some(part) if same_bits(part.psi.as_slice(), psi.as_slice()) => part,
            _ => self.inner_surface(&st.z_w, y, &psi),
        };
        let u = self.inner_input(&inner, st, y, &psi_dot, d_hat)?;
        let s_w = inner.s;
        if !cascade_core::all_finite(&u) {
            return Err(BlockError::NonFinite {
                quantity: "moment command u",
                t: y.t,
                hint: "check the measurements and the model terms for NaN",
            });
        }
        st.z_omega += dt * self.outer.z_rate(&s_omega);
        st.z_w += dt * self.inner.z_rate(&s_w);
        st.last_u = u;
        Ok(ControlOutput {
            u,
            rate_command: w_d,
            rate_reference: psi,
            rate_reference_dot: psi_dot,
            direct: None,
        })
    }
}
