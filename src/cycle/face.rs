//! The face load of the collapse balance where the film pushes the ring off the
//! liner (see [`crate::gas::collapse`]).
//!
//! The gas model decides whether the top ring stands on the liner or off it on a
//! gas gap, by the radial balance (p_2 + p_e) - p_face >= 0, with seed 001's
//! linear face profile p_face = (p_1 + p_3)/2 while a film carries the ring. The
//! film decides whether one does: the load balance of [`super::load_balance`] has
//! a root in (h_min, h_max] unless the film carries more than the load
//! W = (p_e + p_2) b at every gap up to h_max = 0.5 mm.
//!
//! Where the gas held the ring on the liner and the film is pushed off at every
//! gap, the two disagree, and the film, which resolves the face, is taken. The
//! film is pushed off because its cavity is vented at the trailing edge's gas
//! (src/film/reynolds.rs): where the trailing land holds the higher pressure (the
//! second land above a top land blown down in the exhaust stroke, the top land
//! above a groove at second-land pressure after TDC), that gas fills the face's
//! diverging side, and the wider the gap the more of the face, until at h_max the
//! film's cavity reaches the leading edge's node and the face carries the
//! trailing pressure (measured on diesel-95x117 at 5000 rpm: 99.5 % of the way
//! from the leading land's pressure to the trailing one's). The next coupling pass
//! therefore gives the gas the face at the trailing land's pressure,
//!
//!   p_face = p_1 (liner moving toward the head, u >= 0), p_3 (u < 0),
//!
//! the ring leaves the liner where p_2 + p_e < p_face, and its face gap opens
//! until the face flow has brought the trailing land down to p_2 + p_e. The face
//! load is held while the ring is off the liner (no film is solved there) and
//! returns to the linear profile once it is back on. Should the gas keep the ring
//! on the liner even so, the step is reported as failed.
//!
//! With the linear mean the gas kept the ring on the liner while no film could
//! carry it, and those steps failed (diesel-95x117 above 4500 rpm,
//! turnbull2021-si at 7000 rpm: docs/validation.md section 8). A lumped closure of
//! our own: the seeds name radial collapse but give no model. The widest-gap film
//! it rests on holds less oil than it lets out (its film fraction goes negative:
//! the mass-conserving film has no bound theta >= 0 for a gap emptied of oil);
//! only its pressure, the trailing gas on the face, is used. `2d` keeps the
//! linear profile (its ring solve does not report a push-off).

use crate::gas::collapse::FaceLoad;

/// The face load of a ring pushed off the liner by its trailing land's gas, the
/// liner moving at `u` in the ring's frame (+ toward the head): the top land's
/// pressure when the liner moves toward the head (the top edge trails), the second
/// land's when it moves toward the crank.
pub fn pushed_off(u: f64) -> FaceLoad {
    FaceLoad {
        upper_weight: if u >= 0.0 { 1.0 } else { 0.0 },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gas::collapse::margin;
    use crate::gas::pack::tests::test_pack;

    #[test]
    fn the_trailing_land_pushes_off_a_ring_the_linear_profile_holds() {
        let mut pack = test_pack();
        pack.top.elastic_pressure_pa = 2.5e5;
        // Exhaust stroke, ring on its lower flank (groove at the top land's 2 bar),
        // 5.1 bar in the second land, the liner moving toward the crank: the second
        // land trails. Linear: 2 + 2.5 - 3.55 > 0; the face at 5.1 bar: < 0.
        let lands = [2e5, 2e5, 5.1e5, 1e5, 1e5];
        assert!(margin(&pack, &lands, FaceLoad::LINEAR) > 0.0);
        let m = margin(&pack, &lands, pushed_off(-8.0));
        assert!((m + 0.6e5).abs() < 1e-6, "{m}");
        // After TDC the liner moves toward the head and the top land trails.
        assert_eq!(pushed_off(3.0).pressure(40e5, 30e5), 40e5);
        assert_eq!(pushed_off(-3.0).pressure(40e5, 30e5), 30e5);
    }
}
