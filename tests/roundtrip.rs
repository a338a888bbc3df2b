//! The round trip, property-tested: random smooth trajectories → Gen_Mark → TDC file → core →
//! angles equal to the truth, for the thesis's model, the UM²AS upper-limb model and the
//! both-sides whole body.
//!
//! Tolerance: 1e-9°. The chain is exact mathematics in f64; what remains is round-off
//! (about 1e-13° for well-conditioned rotations), amplified near gimbal lock by 1/|cos θ|. Frames
//! within 0.06° of exact lock (|cos θ| < 1e-3, where 1e-15 of round-off in a rotation becomes
//! up to 1e-12 rad in φ and ψ) are left out of the comparison (there only φ ± ψ is
//! defined by the markers, and the split is tested separately in the core's rotation tests).
//!
//! A rotation does not say which of its two angle sets, nor which multiple of 360°, a motion
//! started from: the core starts in the principal range and then follows the motion
//! continuously. So the truth is compared after mapping it, once, at the first frame, to the
//! equivalent angle set the core started from; every later frame must then agree with that one
//! mapping — any branch jump or lost turn would show as an error of 180° or 360°.

use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};
use um2as_core::model::{BodyModel, builtin};
use um2as_genmark::motion::{Motion, Range, random_smooth};
use um2as_tests::{angles, markers, through_tdc};

const TOLERANCE_DEG: f64 = 1e-9;

fn r(centre: f64, amplitude: f64) -> Range {
    Range { centre, amplitude }
}

/// The truth mapped to the representation that agrees with `got0` at the first frame:
/// either angle set, each angle shifted by whole turns.
fn mapping(want0: [f64; 3], got0: [f64; 3], full: bool) -> (bool, [f64; 3]) {
    let alt = |w: [f64; 3]| [w[0] + PI, PI - w[1], w[2] + PI];
    let candidates: &[bool] = if full { &[false, true] } else { &[false] };
    let mut best = (false, [0.0; 3], f64::INFINITY);
    for &swap in candidates {
        let c = if swap { alt(want0) } else { want0 };
        let turns = [0, 1, 2].map(|n| ((got0[n] - c[n]) / (2.0 * PI)).round() * 2.0 * PI);
        let miss: f64 = (0..3)
            .filter(|n| got0[*n].is_finite())
            .map(|n| (c[n] + turns[n] - got0[n]).abs())
            .sum();
        if miss < best.2 {
            best = (swap, turns, miss);
        }
    }
    (best.0, best.1)
}

/// Max error away from lock, and the number of frames compared.
fn check(model: &BodyModel, motion: &Motion) -> (f64, usize) {
    let trial = through_tdc(&markers(model, motion));
    let table = angles(model, &trial, motion);
    let mut worst: f64 = 0.0;
    let mut compared = 0;
    for (c, col) in table.columns.iter().enumerate() {
        let j = motion.column(&col.id).unwrap();
        let full = col.dofs.count() == 3;
        let (swap, turns) = mapping(motion.get(0, j), table.angles(0, c).to_array(), full);
        for f in 0..table.frames() {
            let mut want = motion.get(f, j);
            if want[1].cos().abs() < 1e-3 && full {
                continue;
            }
            if swap {
                want = [want[0] + PI, PI - want[1], want[2] + PI];
            }
            let got = table.angles(f, c).to_array();
            for n in 0..3 {
                if col.dofs.to_array()[n] {
                    worst = worst.max((got[n] - want[n] - turns[n]).to_degrees().abs());
                }
            }
            compared += 1;
        }
    }
    (worst, compared)
}

/// A rotation range: centre anywhere, amplitude up to 150°; θ's centre may sit at ±90° so that
/// θ runs past gimbal lock.
fn wide(seed: u64) -> [Range; 3] {
    let mut g = um2as_genmark::rng::Rng::new(seed);
    let theta_centre = [0.0, FRAC_PI_2, -FRAC_PI_2, PI][(g.next_u64() % 4) as usize];
    [
        r(g.range(-PI, PI), g.range(0.2, 2.6)),
        r(theta_centre + g.range(-0.3, 0.3), g.range(0.2, 1.2)),
        r(g.range(-PI, PI), g.range(0.2, 2.6)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn thesis_model_all_eight_joints(seed in any::<u64>()) {
        let model = builtin::thesis();
        let ids: Vec<String> = model.joints.iter().map(|j| j.id.clone()).collect();
        let ranges: Vec<[Range; 3]> = (0..ids.len()).map(|k| wide(seed.wrapping_add(k as u64))).collect();
        let motion = random_smooth(&ids, &ranges, 150, 50.0, seed);
        let (worst, n) = check(&model, &motion);
        prop_assert!(n > 1000);
        prop_assert!(worst <= TOLERANCE_DEG, "max error {worst:e}°");
    }

    #[test]
    fn whole_body_both_sides(seed in any::<u64>()) {
        let model = builtin::whole_body();
        let ids: Vec<String> = model.joints.iter().map(|j| j.id.clone()).collect();
        let ranges: Vec<[Range; 3]> = (0..ids.len()).map(|k| wide(seed ^ (k as u64) << 7)).collect();
        let motion = random_smooth(&ids, &ranges, 100, 50.0, seed);
        let (worst, _) = check(&model, &motion);
        prop_assert!(worst <= TOLERANCE_DEG, "max error {worst:e}°");
    }

    /// The UM²AS upper-limb model. Its geometry needs a flexed elbow (a straight arm has no
    /// plane, see `builtin::upper_limb`) and a wrist deviation below 90°.
    #[test]
    fn upper_limb_model(seed in any::<u64>()) {
        let model = builtin::upper_limb();
        let ids: Vec<String> = model.joints.iter().map(|j| j.id.clone()).collect();
        let ranges = vec![
            wide(seed),
            [r(90f64.to_radians(), 60f64.to_radians()), r(0.0, 0.0), r(0.0, 2.5)],
            [r(0.0, 1.2), r(0.0, 1.2), r(0.0, 0.0)],
        ];
        let motion = random_smooth(&ids, &ranges, 100, 50.0, seed);
        let (worst, _) = check(&model, &motion);
        prop_assert!(worst <= TOLERANCE_DEG, "max error {worst:e}°");
    }
}
