//! Euler/Cardan sequences: the inverse pairs, the thesis's printed equations, continuity and
//! gimbal lock.

use nalgebra::Matrix3;
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};
use um2as_core::continuity::Tracker;
use um2as_core::dofs::Dofs;
use um2as_core::euler::{Axis, EulerAngles, Sequence, rotation_about};

fn max_diff(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    (a - b).abs().max()
}

/// Angles inside the principal range of `seq`, kept 1e-3 rad away from gimbal lock and from
/// the ±π seam where the two solutions' labels swap.
fn principal(seq: Sequence) -> impl Strategy<Value = EulerAngles> {
    let edge = PI - 1e-3;
    let middle = if seq.is_proper_euler() {
        1e-3..PI - 1e-3
    } else {
        -FRAC_PI_2 + 1e-3..FRAC_PI_2 - 1e-3
    };
    (-edge..edge, middle, -edge..edge).prop_map(|(a, b, c)| EulerAngles::new(a, b, c))
}

fn sequence() -> impl Strategy<Value = Sequence> {
    prop::sample::select(Sequence::ALL.to_vec())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// angles → rotation → angles, all 12 sequences: compare rotations for both solutions, and
    /// the angles of the principal solution.
    #[test]
    fn angles_to_rotation_to_angles((seq, angles) in sequence().prop_flat_map(|s| (Just(s), principal(s)))) {
        let r = seq.matrix(angles);
        let d = seq.solutions(&r);
        prop_assert!(!d.gimbal_lock);
        prop_assert!(max_diff(&seq.matrix(d.first), &r) < 1e-12);
        prop_assert!(max_diff(&seq.matrix(d.second), &r) < 1e-12);
        let (a, b) = (d.first.to_array(), angles.to_array());
        for n in 0..3 {
            prop_assert!((a[n] - b[n]).abs() < 1e-9, "{seq:?} {n}: {} vs {}", a[n], b[n]);
        }
    }

    /// Reduced (1- and 2-rotation) selections: the reduced product and its extraction are an
    /// inverse pair, with one sign convention for every rotation.
    #[test]
    fn reduced_angles_round_trip(seq in sequence(), mask in 1u8..7, a in -3.0f64..3.0, b in -1.5f64..1.5, c in -3.0f64..3.0) {
        let dofs = Dofs::from_array([mask & 4 != 0, mask & 2 != 0, mask & 1 != 0]);
        prop_assume!(dofs.validate(seq).is_ok());
        let angles = [a, b, c];
        let r = dofs.matrix(seq, angles);
        let mut t = Tracker::new(seq, dofs).unwrap();
        let got = t.next(&r).angles.to_array();
        for n in 0..3 {
            if dofs.to_array()[n] {
                prop_assert!((got[n] - angles[n]).abs() < 1e-9, "{seq:?} {dofs:?} {n}: {} vs {}", got[n], angles[n]);
            } else {
                prop_assert!(got[n].is_nan());
            }
        }
    }
}

/// The default sequence is `Rz(φ)·Rx(θ)·Ry(ψ)` (active), and its transpose is eq. 2.15 entry by
/// entry, which is also the product of the passive matrices eq. 2.12–2.14.
#[test]
fn default_sequence_is_eq_2_15() {
    assert_eq!(Sequence::default(), Sequence::ZXY);
    for (phi, theta, psi) in [(0.3, -0.7, 1.1), (-2.0, 1.2, 0.4), (3.0, 0.1, -2.9)] {
        let r = Sequence::ZXY.matrix(EulerAngles::new(phi, theta, psi));
        let active = rotation_about(Axis::Z, phi)
            * rotation_about(Axis::X, theta)
            * rotation_about(Axis::Y, psi);
        assert!(max_diff(&r, &active) < 1e-15);
        let (sf, cf) = f64::sin_cos(phi);
        let (st, ct) = f64::sin_cos(theta);
        let (sp, cp) = f64::sin_cos(psi);
        #[rustfmt::skip]
        let eq_2_15 = Matrix3::new(
            cf * cp - sf * st * sp, cp * sf + cf * st * sp, -ct * sp,
            -sf * ct,               cf * ct,                st,
            cf * sp + sf * st * cp, sf * sp - cf * st * cp, ct * cp,
        );
        assert!(max_diff(&r.transpose(), &eq_2_15) < 1e-15);
        // eq. 2.12–2.14: passive rotations about z, then x′, then y″.
        let pz = Matrix3::new(cf, sf, 0.0, -sf, cf, 0.0, 0.0, 0.0, 1.0);
        let px = Matrix3::new(1.0, 0.0, 0.0, 0.0, ct, st, 0.0, -st, ct);
        let py = Matrix3::new(cp, 0.0, -sp, 0.0, 1.0, 0.0, sp, 0.0, cp);
        assert!(max_diff(&(py * px * pz), &eq_2_15) < 1e-15);
        // eq. 3.1 row 1, column 2 is misprinted: sinφ·cosψ + cosφ·sinθ·cosψ is not eq. 2.15's.
        let printed_3_1 = sf * cp + cf * st * cp;
        assert!((printed_3_1 - eq_2_15[(0, 1)]).abs() > 1e-3);
        // eq. 3.15–3.17 without the misprinted minus signs recover the angles.
        let a = eq_2_15;
        assert!((a[(1, 2)].asin() - theta).abs() < 1e-12);
        assert!(((a[(2, 2)] / ct).acos() - psi.abs()).abs() < 1e-9);
        assert!(((a[(1, 1)] / ct).acos() - phi.abs()).abs() < 1e-9);
    }
}

/// A path through θ = −90° and past −180°, with φ and ψ running past ±180°, is recovered
/// without jumps, exactly.
#[test]
fn continuity_through_gimbal_lock_and_past_half_turns() {
    let seq = Sequence::ZXY;
    let mut t = Tracker::new(seq, Dofs::ALL).unwrap();
    let mut prev: Option<[f64; 3]> = None;
    for k in 0..=400 {
        let s = k as f64 / 400.0;
        // θ: +10° → −250°; φ: −170° → +250°; ψ: +170° → −300° (offsets avoid exact lock).
        let truth = EulerAngles::from_degrees(
            -170.0 + 420.0 * s,
            10.0 - 260.0 * s + 0.37,
            170.0 - 470.0 * s,
        );
        let r = seq.matrix(truth);
        let got = t.next(&r);
        assert!(max_diff(&seq.matrix(got.angles), &r) < 1e-12, "frame {k}");
        let g = got.angles.to_array();
        if let Some(p) = prev {
            for n in 0..3 {
                assert!(
                    (g[n] - p[n]).abs() < 5f64.to_radians(),
                    "jump at frame {k}, angle {n}: {} → {}",
                    p[n].to_degrees(),
                    g[n].to_degrees()
                );
            }
        }
        let want = truth.to_array();
        for n in 0..3 {
            assert!(
                (g[n] - want[n]).abs() < 1e-6,
                "frame {k} angle {n}: {} vs {}",
                g[n].to_degrees(),
                want[n].to_degrees()
            );
        }
        prev = Some(g);
    }
}

/// Exactly at θ = 90° only φ + ψ is defined: the tracker's angles still reproduce the rotation
/// to 1e-12, are flagged, and keep φ and ψ continuous with the frames before.
#[test]
fn exact_gimbal_lock_reproduces_the_rotation() {
    for seq in Sequence::ALL {
        let lock = if seq.is_proper_euler() {
            0.0
        } else {
            FRAC_PI_2
        };
        let mut t = Tracker::new(seq, Dofs::ALL).unwrap();
        // Start inside the principal range, cross the lock, leave it on the other side.
        let sign = if seq.is_proper_euler() { -1.0 } else { 1.0 };
        let path = [-0.04, -0.02, 0.0, 0.02, 0.04].map(|d| sign * d);
        let mut got = Vec::new();
        for (k, d) in path.iter().enumerate() {
            let truth = EulerAngles::new(0.2 + 0.01 * k as f64, lock + d, -0.3 + 0.02 * k as f64);
            let r = seq.matrix(truth);
            let g = t.next(&r);
            assert!(
                max_diff(&seq.matrix(g.angles), &r) < 1e-12,
                "{seq:?} frame {k}"
            );
            got.push(g);
        }
        assert!(got[2].gimbal_lock && got[2].near_lock, "{seq:?}");
        assert!(!got[0].gimbal_lock && got[0].near_lock);
        // The split at the lock follows the extrapolation of both angles: φ = 0.22, ψ = −0.26.
        let a = got[2].angles;
        assert!(
            (a.phi - 0.22).abs() < 1e-9 && (a.psi + 0.26).abs() < 1e-9,
            "{seq:?}: {a:?}"
        );
    }
}

/// Sequence names parse case-insensitively and round-trip.
#[test]
fn sequence_names() {
    for s in Sequence::ALL {
        assert_eq!(Sequence::parse(&s.name()), Some(s));
        assert_eq!(Sequence::parse(&s.name().to_lowercase()), Some(s));
    }
    assert_eq!(Sequence::parse("ZZX"), None);
}

/// The bulk decomposition used by the analysis gives the same principal solution, bit for bit,
/// as the one-matrix decomposition.
#[test]
fn bulk_and_single_decompositions_agree() {
    for seq in Sequence::ALL {
        let rots: Vec<Matrix3<f64>> = (0..64)
            .map(|k| {
                let k = k as f64;
                seq.matrix(EulerAngles::new(
                    0.37 * k - 3.0,
                    0.05 * k - 1.4,
                    2.9 - 0.41 * k,
                ))
            })
            .collect();
        let cols: Vec<Vec<f64>> = (0..9)
            .map(|e| rots.iter().map(|r| r[(e / 3, e % 3)]).collect())
            .collect();
        let m: [&[f64]; 9] = std::array::from_fn(|e| cols[e].as_slice());
        let (mut a, mut b, mut c, mut lock) =
            (vec![0.0; 64], vec![0.0; 64], vec![0.0; 64], vec![false; 64]);
        seq.first_solutions(m, [&mut a, &mut b, &mut c], &mut lock);
        for (n, r) in rots.iter().enumerate() {
            let d = seq.solutions(r);
            if d.gimbal_lock {
                assert!(lock[n]);
                continue;
            }
            assert_eq!(
                [a[n], b[n], c[n]].map(f64::to_bits),
                d.first.to_array().map(f64::to_bits),
                "{seq:?} {n}"
            );
        }
    }
}
