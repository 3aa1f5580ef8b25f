//! The oil on the liner along the stroke, as the top ring meets it and leaves it
//! (issue 13; seed 003: "the oil supplied to each ring is dependent upon the
//! amount of the oil left on the cylinder wall by the preceding ring").
//!
//! The liner between the ring's TDC and BDC positions is cut into cells of equal
//! length, each holding a layer of oil [kg per m of circumference]. The top ring
//! trails the pack on a downstroke, so what it meets there is what the rings
//! below leave: a uniform layer `supply_m` (`operating.oil_supply_um`). It leads
//! on an upstroke, so what it meets there is what it left itself on the
//! downstroke before. Per crank step the ring sweeps the liner from s0 to s1
//! (distance from TDC):
//!
//! * met: the oil on the swept liner, rho h_supply |s1 - s0| on a downstroke, the
//!   cells' content over [s1, s0] on an upstroke (taken off the cells);
//! * the film takes in q_in dt through its leading edge ([`super::track`] sets
//!   theta_in = min(2 h / h_T, 1) from the met layer h); what it does not take is
//!   pushed ahead of the ring (the oil bank, scraped), and released at the next
//!   dead centre: at TDC onto the top land, at BDC to the rings below;
//! * left: the film's outflow q_out dt through its trailing edge, laid on the
//!   swept cells on a downstroke (what the next upstroke meets), passed to the
//!   rings below on an upstroke.
//!
//! Conservation: over a cycle every cell filled on a downstroke is emptied on
//! the following upstroke, so the oil laid on the liner equals the oil met there
//! (to round-off), and the film's own balance (taken in = left + change of what it
//! holds) is the film solver's mass balance. Units: m, kg/m (per unit
//! circumference), kg/m^3.

/// Cells along the stroke.
pub const CELLS: usize = 400;

/// The liner's oil and the cycle's bookkeeping (per unit circumference).
#[derive(Debug, Clone, PartialEq)]
pub struct LinerOil {
    /// Oil in each cell [kg/m], laid by the last downstroke.
    cells: Vec<f64>,
    /// Cell length [m].
    dx: f64,
    /// The layer the rings below leave, met on a downstroke [m].
    supply_m: f64,
    /// Oil pushed ahead of the ring since the last dead centre [kg/m].
    bank: f64,
    /// The direction of the last step (+1 down, -1 up, 0 none yet).
    direction: i8,
    /// This cycle's bookkeeping.
    pub cycle: OilLedger,
}

/// Oil moved over one cycle [kg per m of circumference].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OilLedger {
    /// Laid on the liner cells by downstrokes.
    pub laid: f64,
    /// Met on the liner cells by upstrokes.
    pub met_cells: f64,
    /// Met from the rings below on downstrokes.
    pub met_supply: f64,
    /// Taken into the film through its leading edge.
    pub taken: f64,
    /// Left through the film's trailing edge (laid, or passed below).
    pub left: f64,
    /// Released from the bank at TDC (onto the top land).
    pub to_top_land: f64,
    /// Released from the bank at BDC, and left on upstrokes: to the rings below.
    pub to_rings_below: f64,
    /// Evaporated from the cells into the chamber ([`super::evaporation`]).
    pub evaporated: f64,
}

impl LinerOil {
    /// A liner of stroke `stroke_m` whose cells hold the supply layer `supply_m`
    /// [m] of oil of density `rho` [kg/m^3] (as if a downstroke had laid it).
    pub fn new(stroke_m: f64, supply_m: f64, rho: f64) -> Self {
        let dx = stroke_m / CELLS as f64;
        Self {
            cells: vec![rho * supply_m * dx; CELLS],
            dx,
            supply_m,
            bank: 0.0,
            direction: 0,
            cycle: OilLedger::default(),
        }
    }

    /// This liner is the one [`LinerOil::new`] makes for a stroke of `stroke_m`
    /// and a supply layer of `supply_m` [m] (the same cells and supply): a state
    /// that can carry over to a march with them.
    pub fn same_liner(&self, stroke_m: f64, supply_m: f64) -> bool {
        self.dx == stroke_m / CELLS as f64 && self.supply_m == supply_m
    }

    /// Overlap of cell `i` with [a, b] (a <= b) [m].
    fn overlap(&self, i: usize, a: f64, b: f64) -> f64 {
        let (lo, hi) = (i as f64 * self.dx, (i + 1) as f64 * self.dx);
        (hi.min(b) - lo.max(a)).max(0.0)
    }

    /// Cells that [a, b] touches.
    fn span(&self, a: f64, b: f64) -> std::ops::Range<usize> {
        let lo = ((a / self.dx).floor().max(0.0) as usize).min(CELLS - 1);
        let hi = ((b / self.dx).ceil().max(0.0) as usize).clamp(lo + 1, CELLS);
        lo..hi
    }

    /// The layer [m] the ring meets moving from `s0` to `s1` (distance from TDC
    /// [m]), without taking it (for the inlet's film fraction), with the bank it
    /// pushes spread over the swept length.
    pub fn layer_ahead(&self, s0: f64, s1: f64, rho: f64) -> f64 {
        let len = (s1 - s0).abs();
        if len == 0.0 {
            return self.supply_m;
        }
        let met = if s1 > s0 {
            rho * self.supply_m * len
        } else {
            self.span(s1, s0)
                .map(|i| self.cells[i] * self.unswept_share(i, s1, s0))
                .sum()
        };
        // A bank pushed the other way stays at the dead centre just passed.
        let dir: i8 = if s1 > s0 { 1 } else { -1 };
        let bank = if dir == self.direction {
            self.bank
        } else {
            0.0
        };
        (met + bank) / (rho * len)
    }

    /// The share of cell `i`'s oil that an upstroke step from `s0` down to `s1`
    /// meets: the swept length over the cell's length not yet swept on this
    /// stroke (the cell's oil taken as uniform over it), so that the last step
    /// through a cell meets all that is left of it.
    fn unswept_share(&self, i: usize, s1: f64, s0: f64) -> f64 {
        let lo = i as f64 * self.dx;
        let left = ((i + 1) as f64 * self.dx).min(s0) - lo;
        let swept = self.overlap(i, s1, s0);
        if left > 0.0 {
            (swept / left).min(1.0)
        } else {
            0.0
        }
    }

    /// Book one step: the ring moved from `s0` to `s1`; the film took in `taken`
    /// and let out `left` [kg/m] over it.
    pub fn step(&mut self, s0: f64, s1: f64, rho: f64, taken: f64, left: f64) {
        let len = (s1 - s0).abs();
        if len == 0.0 {
            return;
        }
        let dir: i8 = if s1 > s0 { 1 } else { -1 };
        if dir != self.direction && self.direction != 0 {
            // A dead centre: the bank stays there.
            if dir == 1 {
                self.cycle.to_top_land += self.bank;
            } else {
                self.cycle.to_rings_below += self.bank;
            }
            self.bank = 0.0;
        }
        self.direction = dir;
        let met = if dir == 1 {
            let m = rho * self.supply_m * len;
            self.cycle.met_supply += m;
            m
        } else {
            let mut m = 0.0;
            for i in self.span(s1, s0) {
                let take = self.cells[i] * self.unswept_share(i, s1, s0);
                self.cells[i] -= take;
                m += take;
            }
            self.cycle.met_cells += m;
            m
        };
        self.bank += met - taken;
        self.cycle.taken += taken;
        self.cycle.left += left;
        if dir == 1 {
            for i in self.span(s0, s1) {
                let share = self.overlap(i, s0, s1) / len;
                self.cells[i] += left * share;
            }
            self.cycle.laid += left;
        } else {
            self.cycle.to_rings_below += left;
        }
    }

    /// Evaporate over `dt` [s] from the cells above `crown_s` [m from the
    /// ring's TDC position] (the liner the chamber's gas reaches) at the mass
    /// flux `flux_at(s)` [kg/(m^2 s)] of the cell centred at `s`, each cell
    /// giving at most what it holds; the oil evaporated [kg/m].
    pub fn evaporate(&mut self, crown_s: f64, dt: f64, flux_at: impl Fn(f64) -> f64) -> f64 {
        let exposed = ((crown_s / self.dx).floor().max(0.0) as usize).min(CELLS);
        let mut total = 0.0;
        for (i, c) in self.cells[..exposed].iter_mut().enumerate() {
            let s = (i as f64 + 0.5) * self.dx;
            // (Not `clamp`: a cell may hold a trace of negative oil where a
            // film's trailing edge drew oil in, and then gives none.)
            let e = (flux_at(s) * self.dx * dt).min(*c).max(0.0);
            *c -= e;
            total += e;
        }
        self.cycle.evaporated += total;
        total
    }

    /// Start a new cycle's bookkeeping.
    pub fn new_cycle(&mut self) {
        self.cycle = OilLedger::default();
    }

    /// Oil on the liner cells now [kg/m].
    pub fn on_cells(&self) -> f64 {
        self.cells.iter().sum()
    }

    /// Oil in the bank now [kg/m].
    pub fn in_bank(&self) -> f64 {
        self.bank
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn what_a_downstroke_lays_the_upstroke_meets() {
        let rho = 850.0;
        let mut l = LinerOil::new(0.08, 1e-6, rho);
        let before = l.on_cells();
        // Down in uneven steps laying 2e-7 kg/m each, then up in other steps
        // taking everything it meets.
        let down: Vec<f64> = (0..=37)
            .map(|k| 0.08 * (k as f64 / 37.0).powf(1.3))
            .collect();
        for w in down.windows(2) {
            l.step(w[0], w[1], rho, 0.0, 2e-7);
        }
        let laid = l.cycle.laid;
        let up: Vec<f64> = (0..=53).map(|k| 0.08 * (1.0 - k as f64 / 53.0)).collect();
        for w in up.windows(2) {
            let m = l.layer_ahead(w[0], w[1], rho) * rho * (w[0] - w[1]);
            l.step(w[0], w[1], rho, m, 0.0);
        }
        // A downstroke meets the supply, not the cells: it adds what it lays to
        // what they held, and the upstroke meets all of it.
        let met = l.cycle.met_cells;
        assert!(
            ((before + laid) - met).abs() <= 1e-12 * met,
            "{before} {laid} {met}"
        );
        assert!(l.on_cells().abs() <= 1e-12 * met);
    }

    #[test]
    fn evaporation_takes_only_the_exposed_cells_and_at_most_their_oil() {
        let rho = 850.0;
        let mut l = LinerOil::new(0.08, 1e-6, rho);
        let before = l.on_cells();
        let dx = 0.08 / CELLS as f64;
        // A flux that would take 10x a cell's oil in the step: the exposed
        // cells (the first 100) are emptied, the others untouched.
        let cell = rho * 1e-6 * dx;
        let e = l.evaporate(100.5 * dx, 1.0, |_| 10.0 * cell / dx);
        assert!((e - 100.0 * cell).abs() <= 1e-12 * e, "{e}");
        assert!((before - l.on_cells() - e).abs() <= 1e-12 * before);
        assert_eq!(l.cycle.evaporated, e);
        // A crown above the liner exposes nothing.
        assert_eq!(l.evaporate(-1e-3, 1.0, |_| 1.0), 0.0);
    }
}
