//! Cylinder (combustion-chamber) gas pressure over the engine cycle.
//!
//! * [`PressureTrace`]: a measured or generated trace `p(θ)` \[Pa\] over one
//!   cycle, interpolated periodically with a monotone (Fritsch–Carlson)
//!   cubic Hermite so that peaks are never overshot.
//! * [`SingleZone`]: a built-in single-zone model (a documented model, not a
//!   measurement) that produces fired and motored traces ([`Cycles`]) with the
//!   fired peak calibrated to a requested value.
//!
//! Crank angle in degrees, 0 = firing TDC; the cycle is 720 deg (four-stroke)
//! or 360 deg (two-stroke).

use super::kinematics::{Geometry, Strokes};
use super::{check_open, check_positive, EngineError};

/// Time constant of the exponential blowdown after exhaust opening, and of
/// the relaxation to intake/scavenge pressure \[crank deg\].
///
/// Value chosen as typical of measured blowdown traces (the cylinder reaches
/// the manifold pressure within ~3τ ≈ 75 deg); it only shapes the low-pressure
/// part of the cycle.
pub const BLOWDOWN_TAU_DEG: f64 = 25.0;

/// Maximum RK4 step used internally to integrate the closed part \[crank deg\].
pub const INTERNAL_STEP_DEG: f64 = 0.1;

/// Allowed output resolution of [`SingleZone::generate`] \[deg\].
const STEP_MIN_DEG: f64 = 0.01;
const STEP_MAX_DEG: f64 = 10.0;

/// Wrap `x` into `[0, cycle)`.
fn wrap(x: f64, cycle: f64) -> f64 {
    let t = x.rem_euclid(cycle);
    if t < cycle {
        t
    } else {
        0.0
    }
}

// ---------------------------------------------------------------------------
// PressureTrace
// ---------------------------------------------------------------------------

/// Cylinder-pressure trace, periodic over the cycle (measured or generated).
///
/// Nodes: crank angles \[deg\], strictly increasing, spanning less than one
/// cycle (`last - first < cycle_deg`), and pressures \[Pa\], finite and > 0.
///
/// Interpolation ([`PressureTrace::at`]) is a periodic piecewise-cubic
/// Hermite with Fritsch–Carlson monotone slopes (Fritsch & Carlson 1980,
/// SIAM J. Numer. Anal. 17:238; the weighted-harmonic-mean slope formula of
/// Fritsch & Butland 1984, as in MATLAB/SciPy `pchip`). The interval from
/// the last node to the first node + one cycle closes the loop. The slope is
/// set to zero at every local extremum of the node data and each interval is
/// monotone, so the interpolant never exceeds the node maximum: the peak of
/// the trace *is* its largest node. The interpolant is C¹.
#[derive(Debug, Clone, PartialEq)]
pub struct PressureTrace {
    crank_deg: Vec<f64>,
    pressure_pa: Vec<f64>,
    /// node slopes dp/dθ \[Pa/deg\]
    slope: Vec<f64>,
    cycle_deg: f64,
}

impl PressureTrace {
    /// Validated trace: `cycle_deg` finite > 0; `crank_deg` and `pressure_pa`
    /// of the same length >= 3; angles finite, strictly increasing, span
    /// `< cycle_deg`; pressures finite and > 0 \[Pa\].
    pub fn new(
        crank_deg: Vec<f64>,
        pressure_pa: Vec<f64>,
        cycle_deg: f64,
    ) -> Result<Self, EngineError> {
        check_positive("cycle_deg", cycle_deg)?;
        let n = crank_deg.len();
        if n < 3 {
            return Err(EngineError::invalid(
                "crank_deg.len()",
                n as f64,
                ">= 3 points",
            ));
        }
        if pressure_pa.len() != n {
            return Err(EngineError::invalid(
                "pressure_pa.len()",
                pressure_pa.len() as f64,
                format!("equal to crank_deg.len() = {n}"),
            ));
        }
        for (i, &x) in crank_deg.iter().enumerate() {
            if !x.is_finite() {
                return Err(EngineError::invalid(format!("crank_deg[{i}]"), x, "finite"));
            }
            if i > 0 && x <= crank_deg[i - 1] {
                return Err(EngineError::invalid(
                    format!("crank_deg[{i}]"),
                    x,
                    format!(
                        "strictly increasing: > crank_deg[{}] = {}",
                        i - 1,
                        crank_deg[i - 1]
                    ),
                ));
            }
        }
        let span = crank_deg[n - 1] - crank_deg[0];
        // span and cycle_deg are finite here
        if span >= cycle_deg {
            return Err(EngineError::invalid(
                format!("crank_deg[{}]", n - 1),
                crank_deg[n - 1],
                format!(
                    "< crank_deg[0] + cycle_deg = {} (span must be < one cycle)",
                    crank_deg[0] + cycle_deg
                ),
            ));
        }
        for (i, &p) in pressure_pa.iter().enumerate() {
            if !(p.is_finite() && p > 0.0) {
                return Err(EngineError::invalid(
                    format!("pressure_pa[{i}]"),
                    p,
                    "finite, > 0 Pa",
                ));
            }
        }
        let slope = pchip_periodic_slopes(&crank_deg, &pressure_pa, cycle_deg);
        Ok(PressureTrace {
            crank_deg,
            pressure_pa,
            slope,
            cycle_deg,
        })
    }

    /// Length of the interval starting at node `i` (the last one wraps) \[deg\].
    fn interval(&self, i: usize) -> (f64, usize) {
        let n = self.crank_deg.len();
        if i + 1 < n {
            (self.crank_deg[i + 1] - self.crank_deg[i], i + 1)
        } else {
            (self.crank_deg[0] + self.cycle_deg - self.crank_deg[i], 0)
        }
    }

    /// Pressure \[Pa\] at `crank_deg`, any value: the angle is first wrapped
    /// periodically into `[first node, first node + cycle)` (for traces with
    /// nodes in `[0, cycle)` this is `[0, cycle)`), then the monotone periodic
    /// cubic Hermite is evaluated. Passes through the nodes exactly; returns
    /// NaN for a non-finite angle.
    pub fn at(&self, crank_deg: f64) -> f64 {
        if !crank_deg.is_finite() {
            return f64::NAN;
        }
        let x0 = self.crank_deg[0];
        let x = x0 + wrap(crank_deg - x0, self.cycle_deg);
        let j = self
            .crank_deg
            .partition_point(|&c| c <= x)
            .saturating_sub(1);
        let (h, k) = self.interval(j);
        let u = ((x - self.crank_deg[j]) / h).clamp(0.0, 1.0);
        let (p0, p1) = (self.pressure_pa[j], self.pressure_pa[k]);
        let (m0, m1) = (self.slope[j], self.slope[k]);
        let v = 1.0 - u;
        let h00 = (1.0 + 2.0 * u) * v * v;
        let h10 = u * v * v;
        let h01 = u * u * (3.0 - 2.0 * u);
        let h11 = -u * u * v;
        h00 * p0 + h10 * h * m0 + h01 * p1 + h11 * h * m1
    }

    /// Net indicated work per cycle, the loop integral of p dV [J] (pumping
    /// included), by the midpoint rule on a 0.25 deg grid against the exact
    /// volume of `geom`.
    pub fn indicated_work_j(&self, geom: &Geometry) -> f64 {
        let cycle = self.cycle_deg;
        let n = (cycle / 0.25).round() as usize;
        let mut w = 0.0;
        for i in 0..n {
            let a = cycle * i as f64 / n as f64;
            let b = cycle * (i + 1) as f64 / n as f64;
            w += self.at(0.5 * (a + b)) * (geom.volume_m3(b) - geom.volume_m3(a));
        }
        w
    }

    /// Peak of the trace: `(crank angle \[deg\], pressure \[Pa\])` of the largest
    /// node (the monotone interpolant never exceeds it). First one on ties.
    pub fn peak(&self) -> (f64, f64) {
        let mut best = (self.crank_deg[0], self.pressure_pa[0]);
        for (&c, &p) in self.crank_deg.iter().zip(&self.pressure_pa) {
            if p > best.1 {
                best = (c, p);
            }
        }
        best
    }

    /// Node crank angles \[deg\], strictly increasing.
    pub fn crank_deg(&self) -> &[f64] {
        &self.crank_deg
    }

    /// Node pressures \[Pa\].
    pub fn pressure_pa(&self) -> &[f64] {
        &self.pressure_pa
    }

    /// Cycle length \[deg\] (720 four-stroke, 360 two-stroke).
    pub fn cycle_deg(&self) -> f64 {
        self.cycle_deg
    }
}

/// Periodic Fritsch–Carlson / Fritsch–Butland node slopes \[Pa/deg\].
fn pchip_periodic_slopes(x: &[f64], p: &[f64], cycle: f64) -> Vec<f64> {
    let n = x.len();
    let h: Vec<f64> = (0..n)
        .map(|i| {
            if i + 1 < n {
                x[i + 1] - x[i]
            } else {
                x[0] + cycle - x[i]
            }
        })
        .collect();
    let d: Vec<f64> = (0..n).map(|i| (p[(i + 1) % n] - p[i]) / h[i]).collect();
    (0..n)
        .map(|i| {
            let ip = (i + n - 1) % n;
            let (hp, dp, hn, dn) = (h[ip], d[ip], h[i], d[i]);
            if dp * dn <= 0.0 || !(dp * dn).is_finite() {
                0.0
            } else {
                let w1 = 2.0 * hn + hp;
                let w2 = hn + 2.0 * hp;
                (w1 + w2) / (w1 / dp + w2 / dn)
            }
        })
        .collect()
}

// ---------------------------------------------------------------------------
// SingleZone model
// ---------------------------------------------------------------------------

/// Built-in single-zone cylinder-pressure model (a documented model, not a
/// measurement).
///
/// **Closed part** (IVC → EVO, through firing TDC; for both cycle types the
/// integration runs in an unwrapped angle from `ivc` to `evo + cycle`):
/// first law for an ideal gas with a polytropic (heat-loss) exponent `k`,
///
/// ```text
/// dp/dθ = [ (k - 1) dQ/dθ - k p dV/dθ ] / V
/// k     = γc + (γe - γc) x_b            (blend by mass fraction burnt)
/// dQ/dθ = Q dx_b/dθ,   x_b = 1 - exp(-a ((θ - θ_soc)/Δθ)^(m+1)),  θ >= θ_soc
/// ```
///
/// (Heywood, *Internal Combustion Engine Fundamentals*, §9.2 heat-release
/// analysis and §9.2.5 Wiebe function.) `x_b` follows the Wiebe formula for
/// all θ >= SOC (asymptotic to 1, `x_b(SOC + Δθ) = 1 - e^-a`); `Q` is the
/// Wiebe total. Integrated with classical RK4 at steps
/// <= [`INTERNAL_STEP_DEG`], the step boundaries landing exactly on every
/// output node, on SOC and on EVO. Starting pressure at IVC = intake pressure.
/// The motored trace is the same with no heat release, hence `x_b = 0` and
/// `k = γc` throughout (`p V^γc = const`).
///
/// **Calibration**: `Q` is found by a bracketed Illinois (modified
/// regula-falsi secant) iteration so that the fired peak — the largest node of
/// the delivered trace — equals `peak_pressure_pa` (to 1e-10 relative). The
/// target must not be below the motored peak.
///
/// **Open part** (EVO → IVC), built to be continuous with the closed part at
/// both ends, so the periodic loop closes exactly by construction (the closed
/// part ends at EVO with `p_EVO` where the open part starts; the open part
/// ends at IVC with exactly the intake pressure where the closed part starts):
///
/// * four-stroke: blowdown `p = p_exh + (p_EVO - p_exh) exp(-(θ - EVO)/τ)` up
///   to the gas-exchange TDC (360 deg; the exhaust stroke is then at exhaust
///   pressure to within `exp(-(360 - EVO)/τ)`), then a relaxation from
///   `p(360)` to the intake pressure through the intake stroke,
///   `p = p_in + (p(360) - p_in) g(θ - 360, IVC - 360)`, which reaches `p_in`
///   after ~3τ and exactly at IVC (also for IVC before or after BDC 540);
/// * two-stroke (uniflow-scavenged crosshead engine): from exhaust valve
///   opening, blowdown toward the scavenge (intake) pressure,
///   `p = p_sc + (p_EVO - p_sc) g(θ - EVO, 180 - EVO)`, pinned to reach `p_sc`
///   exactly at BDC (180 deg); `p = p_sc` from BDC to port closure (IVC). The
///   ports open at `360 - IVC` (symmetric about BDC), so the scavenge
///   pressure acts (to within the blowdown tail) while they are open.
///   `exhaust_pressure_pa` is not used by the two-stroke model.
///
/// with `τ` = [`BLOWDOWN_TAU_DEG`] and the end-pinned exponential
/// `g(x, L) = (e^{-x/τ} - e^{-L/τ}) / (1 - e^{-L/τ})` (`g(0) = 1`, `g(L) = 0`).
/// Fired and motored traces share the open-part formulas, so
/// `p_fired - p_motored = (p_EVO,f - p_EVO,m) · (decay) >= 0` there.
///
/// Angles `ivc_deg`, `evo_deg`, `soc_deg` are taken modulo the cycle (so
/// `soc_deg = -10` and `710` are the same for a four-stroke).
#[derive(Debug, Clone, PartialEq)]
pub struct SingleZone {
    /// Intake (four-stroke) or scavenge (two-stroke) pressure \[Pa\]; also the
    /// pressure at IVC.
    pub intake_pressure_pa: f64,
    /// Exhaust back pressure \[Pa\] (four-stroke blowdown target).
    pub exhaust_pressure_pa: f64,
    /// Intake/scavenge temperature \[K\]. Not used by the pressure model;
    /// validated and carried for callers (e.g. gas temperature
    /// `T = T_in p V / (p_in V_IVC)` in the closed part).
    pub intake_temperature_k: f64,
    /// Polytropic index before the burn, `γc` (e.g. 1.32) \[-\].
    pub gamma_compression: f64,
    /// Polytropic index after the burn, `γe` (e.g. 1.28) \[-\].
    pub gamma_expansion: f64,
    /// Inlet valve (or scavenge port) closure \[deg\]: four-stroke
    /// `360 < IVC < 720`, two-stroke `180 < IVC < 360` (mod cycle).
    pub ivc_deg: f64,
    /// Exhaust (valve) opening \[deg\]: four-stroke `0 < EVO < 360`, two-stroke
    /// `0 < EVO < 180` (mod cycle).
    pub evo_deg: f64,
    /// Start of combustion \[deg\] (mod cycle), inside the closed part IVC..EVO.
    pub soc_deg: f64,
    /// Burn duration `Δθ` \[deg\], `0 < Δθ <= 180`.
    pub burn_duration_deg: f64,
    /// Wiebe efficiency parameter `a` \[-\], `0 < a <= 50` (a = 5: 99.3 % burnt at Δθ).
    pub wiebe_a: f64,
    /// Wiebe form factor `m` \[-\], `0 <= m <= 10`.
    pub wiebe_m: f64,
    /// Target fired peak pressure \[Pa\]; the heat release is calibrated to it.
    pub peak_pressure_pa: f64,
}

/// Scavenge port opening of the two-stroke model [deg]: the ports open at
/// `360 - IVC`, symmetric about BDC with their closure at IVC ([`SingleZone`]).
pub fn scavenge_port_opening_deg(ivc_deg: f64) -> f64 {
    360.0 - ivc_deg
}

/// Fired and motored traces of one [`SingleZone::generate`] call.
#[derive(Debug, Clone, PartialEq)]
pub struct Cycles {
    /// Fired trace, peak = `peak_pressure_pa` \[Pa\].
    pub fired: PressureTrace,
    /// Motored trace (same model, no heat release).
    pub motored: PressureTrace,
    /// Calibrated Wiebe total heat release `Q` \[J\].
    pub heat_release_j: f64,
}

/// Validated, wrapped and unwrapped event angles \[deg\].
#[derive(Debug, Clone, Copy)]
struct Phases {
    cycle: f64,
    strokes: Strokes,
    /// IVC in [0, cycle)
    ivc: f64,
    /// EVO in [0, cycle)
    evo: f64,
    /// SOC unwrapped into (ivc, evo + cycle)
    soc_u: f64,
}

impl Phases {
    fn evo_u(&self) -> f64 {
        self.evo + self.cycle
    }
}

impl SingleZone {
    fn phases(&self, geom: &Geometry) -> Result<Phases, EngineError> {
        geom.validate()?;
        check_positive("intake_pressure_pa", self.intake_pressure_pa)?;
        check_positive("exhaust_pressure_pa", self.exhaust_pressure_pa)?;
        check_open(
            "intake_temperature_k",
            self.intake_temperature_k,
            100.0,
            1500.0,
            false,
            " K",
        )?;
        check_open(
            "gamma_compression",
            self.gamma_compression,
            1.0,
            1.7,
            true,
            "",
        )?;
        check_open("gamma_expansion", self.gamma_expansion, 1.0, 1.7, true, "")?;
        check_open(
            "burn_duration_deg",
            self.burn_duration_deg,
            0.0,
            180.0,
            true,
            " deg",
        )?;
        check_open("wiebe_a", self.wiebe_a, 0.0, 50.0, true, "")?;
        if !(self.wiebe_m.is_finite() && (0.0..=10.0).contains(&self.wiebe_m)) {
            return Err(EngineError::invalid(
                "wiebe_m",
                self.wiebe_m,
                "finite, 0 <= wiebe_m <= 10",
            ));
        }
        check_positive("peak_pressure_pa", self.peak_pressure_pa)?;
        let strokes = geom.strokes;
        let cycle = strokes.cycle_deg();
        for (name, v) in [
            ("ivc_deg", self.ivc_deg),
            ("evo_deg", self.evo_deg),
            ("soc_deg", self.soc_deg),
        ] {
            if !v.is_finite() {
                return Err(EngineError::invalid(
                    name,
                    v,
                    "finite (taken modulo the cycle)",
                ));
            }
        }
        let ivc = wrap(self.ivc_deg, cycle);
        let evo = wrap(self.evo_deg, cycle);
        let (ivc_lo, evo_hi, kind) = match strokes {
            Strokes::Four => (360.0, 360.0, "four-stroke"),
            Strokes::Two => (180.0, 180.0, "two-stroke"),
        };
        if !(ivc > ivc_lo && ivc < cycle) {
            return Err(EngineError::invalid(
                "ivc_deg",
                self.ivc_deg,
                format!("{ivc_lo} < ivc_deg < {cycle} (mod {cycle}, {kind}: before firing TDC)"),
            ));
        }
        if !(evo > 0.0 && evo < evo_hi) {
            return Err(EngineError::invalid(
                "evo_deg",
                self.evo_deg,
                format!("0 < evo_deg < {evo_hi} (mod {cycle}, {kind}: after firing TDC)"),
            ));
        }
        let soc = wrap(self.soc_deg, cycle);
        let soc_u = if soc >= ivc { soc } else { soc + cycle };
        if !(soc_u > ivc && soc_u < evo + cycle) {
            return Err(EngineError::invalid(
                "soc_deg",
                self.soc_deg,
                format!(
                    "inside the closed part: ivc_deg = {ivc} < soc < evo_deg = {evo} (mod {cycle})"
                ),
            ));
        }
        Ok(Phases {
            cycle,
            strokes,
            ivc,
            evo,
            soc_u,
        })
    }

    /// Validate all parameters against `geom` (which is validated too):
    /// pressures finite > 0 \[Pa\]; 100 K < intake temperature < 1500 K;
    /// 1 < γc, γe <= 1.7; 0 < burn duration <= 180 deg; 0 < a <= 50;
    /// 0 <= m <= 10; IVC/EVO in the ranges documented on the fields; SOC
    /// strictly inside the closed part IVC..EVO.
    pub fn validate(&self, geom: &Geometry) -> Result<(), EngineError> {
        self.phases(geom).map(|_| ())
    }

    /// Wiebe mass fraction burnt and its derivative \[1/deg\] at `dth` deg after SOC.
    fn wiebe(&self, dth: f64) -> (f64, f64) {
        if dth <= 0.0 {
            return (0.0, 0.0);
        }
        let (a, m, dur) = (self.wiebe_a, self.wiebe_m, self.burn_duration_deg);
        let tau = dth / dur;
        let e = (-a * tau.powf(m + 1.0)).exp();
        (1.0 - e, a * (m + 1.0) / dur * tau.powf(m) * e)
    }

    /// dp/dθ \[Pa/deg\] of the closed part at unwrapped angle `th`.
    fn rhs(&self, geom: &Geometry, ph: &Phases, q_j: f64, fired: bool, th: f64, p: f64) -> f64 {
        let v = geom.volume_m3(th);
        // dV/dθ per degree = dV/drad · π/180
        let dv = geom.dvolume_drad(th).to_radians();
        let (xb, dxb) = if fired {
            self.wiebe(th - ph.soc_u)
        } else {
            (0.0, 0.0)
        };
        let k = self.gamma_compression + (self.gamma_expansion - self.gamma_compression) * xb;
        ((k - 1.0) * q_j * dxb - k * p * dv) / v
    }

    /// Integrate the closed part; returns the pressure at each unwrapped node
    /// of `nodes_u` (ascending, inside `\[ivc, evo_u\]`) and at EVO.
    fn closed(
        &self,
        geom: &Geometry,
        ph: &Phases,
        q_j: f64,
        fired: bool,
        nodes_u: &[f64],
    ) -> (Vec<f64>, f64) {
        let mut targets: Vec<(f64, Option<usize>)> = nodes_u
            .iter()
            .enumerate()
            .map(|(i, &t)| (t, Some(i)))
            .collect();
        targets.push((ph.soc_u, None));
        targets.push((ph.evo_u(), None));
        targets.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut out = vec![self.intake_pressure_pa; nodes_u.len()];
        let mut th = ph.ivc;
        let mut p = self.intake_pressure_pa;
        let f = |t: f64, p: f64| self.rhs(geom, ph, q_j, fired, t, p);
        for (target, idx) in targets {
            let span = target - th;
            if span > 0.0 {
                let n = (span / INTERNAL_STEP_DEG).ceil().max(1.0) as usize;
                let h = span / n as f64;
                for i in 0..n {
                    let t = th + h * i as f64;
                    let k1 = f(t, p);
                    let k2 = f(t + 0.5 * h, p + 0.5 * h * k1);
                    let k3 = f(t + 0.5 * h, p + 0.5 * h * k2);
                    let k4 = f(t + h, p + h * k3);
                    p += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
                }
                th = target;
            }
            if let Some(i) = idx {
                out[i] = p;
            }
        }
        (out, p)
    }

    /// Open-part pressure \[Pa\] at `th` in `\[evo, ivc\]` (see the type docs).
    fn open(&self, ph: &Phases, p_evo: f64, th: f64) -> f64 {
        let tau = BLOWDOWN_TAU_DEG;
        // end-pinned exponential g(x, L): 1 at x = 0, 0 at x = L
        let g = |x: f64, l: f64| -> f64 {
            let x = x.clamp(0.0, l);
            (-x / tau).exp() * (-(l - x) / tau).exp_m1() / (-l / tau).exp_m1()
        };
        let p_in = self.intake_pressure_pa;
        match ph.strokes {
            Strokes::Four => {
                let half = 0.5 * ph.cycle;
                let p_exh = self.exhaust_pressure_pa;
                let blow = |t: f64| p_exh + (p_evo - p_exh) * (-(t - ph.evo) / tau).exp();
                if th <= half {
                    blow(th)
                } else {
                    p_in + (blow(half) - p_in) * g(th - half, ph.ivc - half)
                }
            }
            Strokes::Two => {
                let bdc = 0.5 * ph.cycle;
                p_in + (p_evo - p_in) * g(th - ph.evo, bdc - ph.evo)
            }
        }
    }

    /// Pressures at all output `nodes` (closed part integrated, open part
    /// from its formulas); `closed_idx[i]` is the node at unwrapped `nodes_u[i]`.
    #[allow(clippy::too_many_arguments)]
    fn node_pressures(
        &self,
        geom: &Geometry,
        ph: &Phases,
        q_j: f64,
        fired: bool,
        nodes: &[f64],
        closed_idx: &[usize],
        nodes_u: &[f64],
    ) -> Vec<f64> {
        let (closed_p, p_evo) = self.closed(geom, ph, q_j, fired, nodes_u);
        let mut p: Vec<f64> = nodes.iter().map(|&t| self.open(ph, p_evo, t)).collect();
        for (&i, &pc) in closed_idx.iter().zip(&closed_p) {
            p[i] = pc;
        }
        p
    }

    /// The validated phases and the output nodes at `step_deg`, with the closed
    /// part's nodes (indices, unwrapped angles in ascending order).
    #[allow(clippy::type_complexity)]
    fn grid(
        &self,
        geom: &Geometry,
        step_deg: f64,
    ) -> Result<(Phases, Vec<f64>, Vec<usize>, Vec<f64>), EngineError> {
        let ph = self.phases(geom)?;
        if !(step_deg.is_finite() && (STEP_MIN_DEG..=STEP_MAX_DEG).contains(&step_deg)) {
            return Err(EngineError::invalid(
                "step_deg",
                step_deg,
                format!("finite, {STEP_MIN_DEG} <= step_deg <= {STEP_MAX_DEG} deg"),
            ));
        }
        let n = ((ph.cycle / step_deg) - 1e-9).ceil().max(3.0) as usize;
        let nodes: Vec<f64> = (0..n).map(|i| i as f64 * step_deg).collect();
        let mut closed_idx = Vec::new();
        let mut nodes_u = Vec::new();
        for (i, &t) in nodes.iter().enumerate() {
            if t >= ph.ivc {
                closed_idx.push(i);
                nodes_u.push(t);
            }
        }
        for (i, &t) in nodes.iter().enumerate() {
            if t <= ph.evo {
                closed_idx.push(i);
                nodes_u.push(t + ph.cycle);
            }
        }
        Ok((ph, nodes, closed_idx, nodes_u))
    }

    /// Fired and motored traces with a given Wiebe total heat release `q_j` [J]
    /// instead of the calibration to `peak_pressure_pa` (which is not used): the
    /// built-in model of a cylinder whose fuel is set by another condition (a
    /// firing cylinder under CDA). Errors as [`Self::generate`], and for `q_j`
    /// not finite or negative.
    pub fn generate_with_heat_release(
        &self,
        geom: &Geometry,
        step_deg: f64,
        q_j: f64,
    ) -> Result<Cycles, EngineError> {
        if !(q_j.is_finite() && q_j >= 0.0) {
            return Err(EngineError::invalid(
                "heat_release_j",
                q_j,
                "finite, >= 0 J",
            ));
        }
        let (ph, nodes, closed_idx, nodes_u) = self.grid(geom, step_deg)?;
        let mot_p = self.node_pressures(geom, &ph, 0.0, false, &nodes, &closed_idx, &nodes_u);
        let fir_p = self.node_pressures(geom, &ph, q_j, true, &nodes, &closed_idx, &nodes_u);
        Ok(Cycles {
            fired: PressureTrace::new(nodes.clone(), fir_p, ph.cycle)?,
            motored: PressureTrace::new(nodes, mot_p, ph.cycle)?,
            heat_release_j: q_j,
        })
    }

    /// Fired and motored traces at resolution `step_deg` (0.01 ..= 10 deg;
    /// nodes at `0, step, 2 step, ... < cycle`) over the whole cycle, plus the
    /// calibrated Wiebe total heat release `Q` \[J\] that makes the fired peak
    /// (largest node) equal `peak_pressure_pa`.
    ///
    /// Errors: any invalid parameter (see [`SingleZone::validate`]),
    /// [`EngineError::PeakBelowMotored`] if the target is below the motored
    /// peak, [`EngineError::CalibrationFailed`] if the iteration fails.
    pub fn generate(&self, geom: &Geometry, step_deg: f64) -> Result<Cycles, EngineError> {
        let (ph, nodes, closed_idx, nodes_u) = self.grid(geom, step_deg)?;
        let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);

        let mot_p = self.node_pressures(geom, &ph, 0.0, false, &nodes, &closed_idx, &nodes_u);
        let motored_peak = max(&mot_p);
        let target = self.peak_pressure_pa;
        if target < motored_peak {
            return Err(EngineError::PeakBelowMotored {
                target_pa: target,
                motored_peak_pa: motored_peak,
            });
        }
        // the calibrated peak is the largest node of the whole delivered trace
        // (normally in the closed part; with a very late burn it can be just after EVO)
        let peak_minus_target = |q: f64| {
            max(&self.node_pressures(geom, &ph, q, true, &nodes, &closed_idx, &nodes_u)) - target
        };

        // bracket [q_lo, q_hi] with g(q_lo) < 0 <= g(q_hi)
        let tol = 1e-10 * target;
        let (mut q_lo, mut g_lo) = (0.0, peak_minus_target(0.0));
        let q = if g_lo.abs() <= tol {
            0.0
        } else if g_lo > 0.0 {
            // only possible when gamma_expansion > gamma_compression: the
            // k blend alone raises the pressure above the motored trace
            return Err(EngineError::invalid(
                "peak_pressure_pa",
                target,
                format!(
                    ">= {} Pa, the fired peak at zero heat release (gamma_expansion > \
                     gamma_compression raises it above the motored peak {} Pa)",
                    g_lo + target,
                    motored_peak
                ),
            ));
        } else {
            let scale = (target - motored_peak).max(tol) * geom.clearance_volume_m3()
                / (self.gamma_expansion - 1.0);
            let mut q_hi = scale.max(1e-9);
            let mut g_hi = peak_minus_target(q_hi);
            let mut doublings = 0;
            while g_hi < 0.0 {
                if doublings >= 200 || !g_hi.is_finite() {
                    return Err(EngineError::CalibrationFailed {
                        reason: format!("no heat release up to {q_hi} J reaches {target} Pa"),
                    });
                }
                q_lo = q_hi;
                g_lo = g_hi;
                q_hi *= 2.0;
                g_hi = peak_minus_target(q_hi);
                doublings += 1;
            }
            if !g_hi.is_finite() {
                return Err(EngineError::CalibrationFailed {
                    reason: format!("non-finite peak at Q = {q_hi} J"),
                });
            }
            // Illinois (modified regula falsi) iteration
            let mut side = 0;
            let mut best = if g_hi.abs() < g_lo.abs() {
                (q_hi, g_hi)
            } else {
                (q_lo, g_lo)
            };
            for _ in 0..200 {
                if best.1.abs() <= tol || q_hi - q_lo <= 1e-15 * q_hi {
                    break;
                }
                let mut q = (q_lo * g_hi - q_hi * g_lo) / (g_hi - g_lo);
                if !(q > q_lo && q < q_hi) {
                    q = 0.5 * (q_lo + q_hi);
                }
                let g = peak_minus_target(q);
                if !g.is_finite() {
                    return Err(EngineError::CalibrationFailed {
                        reason: format!("non-finite peak at Q = {q} J"),
                    });
                }
                if g.abs() < best.1.abs() {
                    best = (q, g);
                }
                if g < 0.0 {
                    q_lo = q;
                    g_lo = g;
                    if side == -1 {
                        g_hi *= 0.5;
                    }
                    side = -1;
                } else {
                    q_hi = q;
                    g_hi = g;
                    if side == 1 {
                        g_lo *= 0.5;
                    }
                    side = 1;
                }
            }
            if best.1.abs() > 1e-6 * target {
                return Err(EngineError::CalibrationFailed {
                    reason: format!(
                        "peak error {} Pa after 200 iterations (Q = {} J)",
                        best.1, best.0
                    ),
                });
            }
            best.0
        };

        let fir_p = self.node_pressures(geom, &ph, q, true, &nodes, &closed_idx, &nodes_u);
        let fired = PressureTrace::new(nodes.clone(), fir_p, ph.cycle)?;
        let motored = PressureTrace::new(nodes, mot_p, ph.cycle)?;
        Ok(Cycles {
            fired,
            motored,
            heat_release_j: q,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geom4() -> Geometry {
        Geometry::new(0.08904, 0.03975, 0.1381, 10.5, Strokes::Four).unwrap()
    }

    /// the reference four-stroke case of the brief
    fn model4() -> SingleZone {
        SingleZone {
            intake_pressure_pa: 1.0e5,
            exhaust_pressure_pa: 1.1e5,
            intake_temperature_k: 320.0,
            gamma_compression: 1.32,
            gamma_expansion: 1.28,
            ivc_deg: 580.0,
            evo_deg: 130.0,
            soc_deg: 705.0,
            burn_duration_deg: 50.0,
            wiebe_a: 5.0,
            wiebe_m: 2.0,
            peak_pressure_pa: 65e5,
        }
    }

    fn geom2() -> Geometry {
        // large uniflow crosshead engine (long stroke)
        Geometry::new(0.5, 1.0, 2.5, 17.0, Strokes::Two).unwrap()
    }

    fn model2() -> SingleZone {
        SingleZone {
            intake_pressure_pa: 3.5e5,
            exhaust_pressure_pa: 3.2e5,
            intake_temperature_k: 320.0,
            gamma_compression: 1.34,
            gamma_expansion: 1.28,
            ivc_deg: 250.0,
            evo_deg: 110.0,
            soc_deg: -2.0,
            burn_duration_deg: 60.0,
            wiebe_a: 5.0,
            wiebe_m: 1.0,
            peak_pressure_pa: 160e5,
        }
    }

    fn in_closed(ph: &Phases, t: f64) -> bool {
        t >= ph.ivc || t <= ph.evo
    }

    #[test]
    fn trace_rejects_decreasing_angles_naming_the_field() {
        let e = PressureTrace::new(vec![0.0, 20.0, 10.0], vec![1e5; 3], 720.0).unwrap_err();
        let s = e.to_string();
        assert!(s.contains("crank_deg[2]") && s.contains("10"), "{s}");
        assert!(
            matches!(e, EngineError::InvalidParameter { ref parameter, .. } if parameter == "crank_deg[2]")
        );
    }

    #[test]
    fn trace_rejects_bad_inputs() {
        let ok = || vec![0.0, 100.0, 200.0];
        assert!(PressureTrace::new(vec![0.0, 1.0], vec![1e5; 2], 720.0).is_err());
        let e = PressureTrace::new(ok(), vec![1e5; 2], 720.0).unwrap_err();
        assert!(e.to_string().contains("pressure_pa.len()"));
        let e = PressureTrace::new(ok(), vec![1e5, -1.0, 1e5], 720.0).unwrap_err();
        assert!(e.to_string().contains("pressure_pa[1]"));
        assert!(PressureTrace::new(ok(), vec![1e5, f64::NAN, 1e5], 720.0).is_err());
        assert!(PressureTrace::new(vec![0.0, f64::NAN, 2.0], vec![1e5; 3], 720.0).is_err());
        let e = PressureTrace::new(vec![0.0, 100.0, 360.0], vec![1e5; 3], 360.0).unwrap_err();
        assert!(e.to_string().contains("crank_deg[2]"), "{e}");
        let e = PressureTrace::new(ok(), vec![1e5; 3], 0.0).unwrap_err();
        assert!(e.to_string().contains("cycle_deg"));
    }

    #[test]
    fn trace_is_periodic_and_passes_through_nodes() {
        let x = vec![0.0, 90.0, 200.0, 300.0, 500.0, 650.0];
        let p = vec![40e5, 5e5, 1.2e5, 1.1e5, 1.0e5, 8e5];
        let tr = PressureTrace::new(x.clone(), p.clone(), 720.0).unwrap();
        for (xi, pi) in x.iter().zip(&p) {
            assert!((tr.at(*xi) - pi).abs() <= 1e-9 * pi);
            assert!((tr.at(*xi + 720.0) - pi).abs() <= 1e-9 * pi);
            assert!((tr.at(*xi - 1440.0) - pi).abs() <= 1e-9 * pi);
        }
        for i in 0..1000 {
            let t = i as f64 * 0.77 - 100.0;
            let a = tr.at(t);
            assert!((a - tr.at(t + 720.0)).abs() <= 1e-6 * a);
            assert!((a - tr.at(t - 720.0)).abs() <= 1e-6 * a);
        }
        // continuity across the wrap (last node -> first node + cycle)
        let (a, b) = (tr.at(720.0 - 1e-7), tr.at(1e-7));
        assert!((a - b).abs() < 1e-3 * b);
        assert!(tr.at(f64::NAN).is_nan());
        assert_eq!(tr.peak(), (0.0, 40e5));
        assert_eq!(tr.cycle_deg(), 720.0);
        assert_eq!(tr.crank_deg(), &x[..]);
        assert_eq!(tr.pressure_pa(), &p[..]);
    }

    #[test]
    fn trace_interpolation_does_not_overshoot() {
        // a sharp peak: a plain cubic spline would overshoot it
        let x: Vec<f64> = (0..12).map(|i| i as f64 * 30.0).collect();
        let mut p = vec![1e5; 12];
        p[3] = 50e5;
        p[4] = 48e5;
        let tr = PressureTrace::new(x.clone(), p.clone(), 360.0).unwrap();
        for i in 0..3600 {
            let t = i as f64 * 0.1;
            let v = tr.at(t);
            assert!(
                (1e5 * (1.0 - 1e-12)..=50e5 * (1.0 + 1e-12)).contains(&v),
                "{t}: {v}"
            );
        }
        // monotone between nodes where the data are monotone
        let mut prev = tr.at(30.0);
        for i in 1..=300 {
            let v = tr.at(30.0 + i as f64 * 0.2);
            assert!(
                v >= prev - 1e-6,
                "non-monotone at {}",
                30.0 + i as f64 * 0.2
            );
            prev = v;
        }
        // traces may start anywhere, e.g. at -360 deg
        let xs: Vec<f64> = (0..8).map(|i| -360.0 + i as f64 * 90.0).collect();
        let tr =
            PressureTrace::new(xs, vec![1e5, 2e5, 3e5, 4e5, 9e5, 4e5, 2e5, 1e5], 720.0).unwrap();
        assert!((tr.at(0.0) - 9e5).abs() < 1e-6);
        assert!((tr.at(720.0) - 9e5).abs() < 1e-6);
    }

    #[test]
    fn motored_closed_part_is_polytropic() {
        let g = geom4();
        let m = model4();
        let c = m.generate(&g, 0.5).unwrap();
        let ph = m.phases(&g).unwrap();
        let k = m.gamma_compression;
        let c0 = m.intake_pressure_pa * g.volume_m3(m.ivc_deg).powf(k);
        let mut n = 0;
        for (&t, &p) in c.motored.crank_deg().iter().zip(c.motored.pressure_pa()) {
            if in_closed(&ph, t) {
                let r = p * g.volume_m3(t).powf(k) / c0 - 1.0;
                assert!(r.abs() < 1e-6, "{t}: {r}");
                n += 1;
            }
        }
        assert!(n > 400);
    }

    #[test]
    fn fired_peak_hits_target_and_is_after_tdc() {
        let g = geom4();
        for soc in [-10.0, 710.0] {
            let m = SingleZone {
                soc_deg: soc,
                ..model4()
            };
            let c = m.generate(&g, 0.2).unwrap();
            let (deg, p) = c.fired.peak();
            assert!((p / 65e5 - 1.0).abs() < 1e-4, "{p}");
            assert!(deg > 5.0 && deg < 25.0, "peak at {deg}");
            assert!(c.heat_release_j > 0.0);
        }
    }

    #[test]
    fn fired_is_not_below_motored() {
        for (g, m) in [(geom4(), model4()), (geom2(), model2())] {
            let c = m.generate(&g, 0.5).unwrap();
            for (pf, pm) in c.fired.pressure_pa().iter().zip(c.motored.pressure_pa()) {
                assert!(*pf >= pm * (1.0 - 1e-9), "{pf} < {pm}");
            }
            // between nodes the two interpolants have different slopes near SOC
            // (the fired node after SOC is higher), a pure interpolation effect
            // of O(step²) - about 1e-4 relative at step 0.5 deg
            for i in 0..2000 {
                let t = i as f64 * 0.3;
                assert!(c.fired.at(t) >= c.motored.at(t) * (1.0 - 1e-3));
            }
        }
    }

    #[test]
    fn mfb_from_pressure_ratio_rises_through_the_burn() {
        let g = geom4();
        let m = model4();
        let c = m.generate(&g, 0.5).unwrap();
        let ph = m.phases(&g).unwrap();
        let (soc, end) = (ph.soc_u, ph.soc_u + m.burn_duration_deg);
        let mut prev = -1.0;
        let mut count = 0;
        let mut t = soc;
        while t <= end {
            let th = t % 720.0;
            let mfb = c.fired.at(th) / c.motored.at(th) - 1.0;
            assert!(mfb >= prev - 1e-9, "MFB falls at {th}: {mfb} < {prev}");
            prev = mfb;
            count += 1;
            t += 0.5;
        }
        assert!(count > 90 && prev > 0.5);
    }

    #[test]
    fn target_below_motored_is_rejected_with_both_numbers() {
        let g = geom4();
        let m = SingleZone {
            peak_pressure_pa: 10e5,
            ..model4()
        };
        let e = m.generate(&g, 1.0).unwrap_err();
        match &e {
            EngineError::PeakBelowMotored {
                target_pa,
                motored_peak_pa,
            } => {
                assert_eq!(*target_pa, 10e5);
                assert!(*motored_peak_pa > 10e5);
                let s = e.to_string();
                assert!(s.contains("1000000") && s.contains(&format!("{motored_peak_pa}")));
            }
            _ => panic!("{e}"),
        }
    }

    #[test]
    fn open_part_closes_the_loop() {
        for (g, m) in [(geom4(), model4()), (geom2(), model2())] {
            let ph = m.phases(&g).unwrap();
            let p_evo = 4e5;
            // continuity at EVO and exactly intake pressure at IVC
            assert!((m.open(&ph, p_evo, ph.evo) - p_evo).abs() < 1e-9);
            assert!((m.open(&ph, p_evo, ph.ivc) - m.intake_pressure_pa).abs() < 1e-9);
            // whole traces: no jumps between adjacent nodes, including the wrap
            let c = m.generate(&g, 0.1).unwrap();
            for tr in [&c.fired, &c.motored] {
                let p = tr.pressure_pa();
                let n = p.len();
                let max_jump = (0..n)
                    .map(|i| (p[(i + 1) % n] - p[i]).abs())
                    .fold(0.0, f64::max);
                assert!(max_jump < 0.01 * tr.peak().1, "jump {max_jump}");
                // around IVC and EVO the interpolant is continuous
                for e in [ph.ivc, ph.evo, 0.0] {
                    let (a, b) = (tr.at(e - 1e-6), tr.at(e + 1e-6));
                    assert!((a - b).abs() < 1e-3 * a.max(b), "{e}: {a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn four_stroke_gas_exchange_levels() {
        let g = geom4();
        let m = model4();
        let c = m.generate(&g, 1.0).unwrap();
        // blowdown tail exp(-170/25) of p_EVO - p_exh remains at 300 deg
        assert!((c.fired.at(300.0) / m.exhaust_pressure_pa - 1.0).abs() < 1e-2);
        assert!((c.fired.at(480.0) / m.intake_pressure_pa - 1.0).abs() < 1e-3);
        assert!((c.fired.at(580.0) / m.intake_pressure_pa - 1.0).abs() < 1e-12);
    }

    #[test]
    fn two_stroke_wraps_through_tdc() {
        let g = geom2();
        let m = model2();
        let c = m.generate(&g, 0.5).unwrap();
        assert_eq!(c.fired.cycle_deg(), 360.0);
        let (deg, p) = c.fired.peak();
        assert!((p / m.peak_pressure_pa - 1.0).abs() < 1e-4);
        assert!(deg > 0.0 && deg < 40.0, "peak at {deg}");
        // motored polytropic through the wrap 360 = 0
        let ph = m.phases(&g).unwrap();
        let k = m.gamma_compression;
        let c0 = m.intake_pressure_pa * g.volume_m3(m.ivc_deg).powf(k);
        for (&t, &p) in c.motored.crank_deg().iter().zip(c.motored.pressure_pa()) {
            if in_closed(&ph, t) {
                assert!((p * g.volume_m3(t).powf(k) / c0 - 1.0).abs() < 1e-6);
            }
        }
        // scavenge pressure while the ports are open (around BDC)
        for t in [180.0, 200.0, 249.0] {
            assert!((c.fired.at(t) / m.intake_pressure_pa - 1.0).abs() < 1e-9);
        }
    }

    #[test]
    fn validation_errors() {
        let g = geom4();
        let bad = |m: SingleZone, name: &str| {
            let e = m.validate(&g).unwrap_err();
            assert!(e.to_string().contains(name), "{e}");
        };
        bad(
            SingleZone {
                ivc_deg: 200.0,
                ..model4()
            },
            "ivc_deg",
        );
        bad(
            SingleZone {
                evo_deg: 400.0,
                ..model4()
            },
            "evo_deg",
        );
        bad(
            SingleZone {
                soc_deg: 300.0,
                ..model4()
            },
            "soc_deg",
        );
        bad(
            SingleZone {
                gamma_compression: 1.0,
                ..model4()
            },
            "gamma_compression",
        );
        bad(
            SingleZone {
                wiebe_m: -0.5,
                ..model4()
            },
            "wiebe_m",
        );
        bad(
            SingleZone {
                wiebe_a: f64::NAN,
                ..model4()
            },
            "wiebe_a",
        );
        bad(
            SingleZone {
                burn_duration_deg: 0.0,
                ..model4()
            },
            "burn_duration_deg",
        );
        bad(
            SingleZone {
                intake_pressure_pa: -1.0,
                ..model4()
            },
            "intake_pressure_pa",
        );
        bad(
            SingleZone {
                ivc_deg: f64::INFINITY,
                ..model4()
            },
            "ivc_deg",
        );
        let e = model4().generate(&g, 0.0).unwrap_err();
        assert!(e.to_string().contains("step_deg"));
        let e = model4().generate(&g, f64::NAN).unwrap_err();
        assert!(e.to_string().contains("step_deg"));
        // IVC expressed as a negative angle is accepted (mod cycle)
        assert!(SingleZone {
            ivc_deg: -140.0,
            ..model4()
        }
        .validate(&g)
        .is_ok());
        // invalid geometry built by struct literal is caught
        let gb = Geometry {
            rod_length_m: 0.01,
            ..g
        };
        assert!(model4().validate(&gb).is_err());
        // two-stroke ranges
        assert!(model2().validate(&geom2()).is_ok());
        assert!(SingleZone {
            ivc_deg: 100.0,
            ..model2()
        }
        .validate(&geom2())
        .is_err());
    }

    /// tiny deterministic generator for the no-panic sweeps
    fn lcg(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn generate_never_panics_on_arbitrary_inputs() {
        let mut st = 12345u64;
        let specials = [f64::NAN, f64::INFINITY, -1.0, 0.0, 1e300, -1e300];
        let pick = |lo: f64, hi: f64, st: &mut u64| {
            let u = lcg(st);
            if u < 0.05 {
                specials[(lcg(st) * specials.len() as f64) as usize % specials.len()]
            } else {
                lo + (hi - lo) * lcg(st)
            }
        };
        let (mut ok, mut err) = (0, 0);
        for _ in 0..150 {
            let strokes = if lcg(&mut st) < 0.5 {
                Strokes::Four
            } else {
                Strokes::Two
            };
            let cyc = strokes.cycle_deg();
            let g = Geometry {
                bore_m: pick(0.05, 1.0, &mut st),
                crank_radius_m: pick(0.02, 1.0, &mut st),
                rod_length_m: pick(0.05, 3.0, &mut st),
                compression_ratio: pick(1.0, 25.0, &mut st),
                strokes,
            };
            let m = SingleZone {
                intake_pressure_pa: pick(0.5e5, 4e5, &mut st),
                exhaust_pressure_pa: pick(0.5e5, 4e5, &mut st),
                intake_temperature_k: pick(250.0, 400.0, &mut st),
                gamma_compression: pick(1.0, 1.7, &mut st),
                gamma_expansion: pick(1.0, 1.7, &mut st),
                ivc_deg: pick(-cyc, cyc, &mut st),
                evo_deg: pick(-cyc, cyc, &mut st),
                soc_deg: pick(-cyc, cyc, &mut st),
                burn_duration_deg: pick(1.0, 180.0, &mut st),
                wiebe_a: pick(0.1, 10.0, &mut st),
                wiebe_m: pick(0.0, 4.0, &mut st),
                peak_pressure_pa: pick(1e5, 300e5, &mut st),
            };
            match m.generate(&g, pick(0.5, 5.0, &mut st)) {
                Ok(c) => {
                    ok += 1;
                    assert!(
                        (c.fired.peak().1 / m.peak_pressure_pa - 1.0).abs() < 1e-6,
                        "{g:?} {m:?} {:?} {:?} Q {}",
                        c.fired.peak(),
                        c.motored.peak(),
                        c.heat_release_j
                    );
                }
                Err(e) => {
                    err += 1;
                    assert!(!e.to_string().is_empty());
                }
            }
        }
        assert!(ok > 0 && err > 0, "ok {ok} err {err}");
    }

    #[test]
    fn trace_never_panics_on_arbitrary_queries() {
        let mut st = 7u64;
        for _ in 0..200 {
            let n = 3 + (lcg(&mut st) * 20.0) as usize;
            let mut x: Vec<f64> = (0..n).map(|_| lcg(&mut st) * 700.0).collect();
            x.sort_by(f64::total_cmp);
            let p: Vec<f64> = (0..n).map(|_| 1e5 + lcg(&mut st) * 1e7).collect();
            if let Ok(tr) = PressureTrace::new(x, p, 720.0) {
                let (_, pk) = tr.peak();
                for q in [-1e300, -1e-300, 0.0, 719.999_999_999, 1e300, f64::NAN] {
                    let v = tr.at(q);
                    assert!(v.is_nan() || v <= pk * (1.0 + 1e-12));
                }
            }
        }
    }

    #[test]
    fn reference_case_numbers() {
        let g = geom4();
        let m = model4();
        for step in [1.0, 0.1] {
            let c = m.generate(&g, step).unwrap();
            let (deg, p) = c.fired.peak();
            let (mdeg, mp) = c.motored.peak();
            let figures = format!(
                "step {step}: motored peak {mp:.1} Pa at {mdeg} deg, Q = {:.3} J, fired peak {p:.1} Pa at {deg} deg",
                c.heat_release_j
            );
            assert!(mp > 15e5 && mp < 30e5, "{figures}");
            assert!(
                c.heat_release_j > 200.0 && c.heat_release_j < 3000.0,
                "{figures}"
            );
        }
    }
}
