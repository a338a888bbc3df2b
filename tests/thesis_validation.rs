//! The thesis's Chapter 4 experiment reproduced: TEST8 → Gen_Mark → analysis, directly and
//! through virtual DLT cameras, with and without pixel noise.

use um2as_core::model::builtin;
use um2as_genmark::test8;
use um2as_tests::{angles, film, markers, max_error_deg, rms_error_deg, through_tdc};

/// The thesis reports relative errors of −2.5 % … +1.1 % (eq. 4.10), from single-precision
/// round-off. In f64 the same experiment is exact to round-off: ≤ 1e-9° (TEST8 never comes
/// nearer than 2° to gimbal lock, so nothing amplifies the round-off).
#[test]
fn test8_through_gen_mark_is_exact() {
    let model = builtin::thesis();
    let truth = test8::motion(50.0);
    let trial = through_tdc(&markers(&model, &truth));
    let table = angles(&model, &trial, &truth);
    assert_eq!(table.frames(), 36);
    let worst = max_error_deg(&table, &truth);
    assert!(worst <= 1e-9, "max |error| {worst:e}°");
    // Relative error (eq. 4.10) over every angle and frame, percent.
    let mut rel = Vec::new();
    for (c, col) in table.columns.iter().enumerate() {
        let j = truth.column(&col.id).unwrap();
        for f in 0..36 {
            let (got, want) = (table.angles(f, c).to_array(), truth.get(f, j));
            for n in 0..3 {
                rel.push((got[n] - want[n]) / want[n] * 100.0);
            }
        }
    }
    assert_eq!(rel.len(), 36 * 24);
    let max = rel.iter().fold(0f64, |m, r| m.max(r.abs()));
    assert!(max < 1e-9, "max relative error {max:e} %");
}

/// Calibrate two virtual cameras on the 27-point object, triangulate, analyse: with no pixel
/// noise the chain is exact to round-off of the DLT solve (≤ 1e-6°).
#[test]
fn test8_through_two_exact_cameras() {
    let model = builtin::thesis();
    let truth = test8::motion(50.0);
    let filmed = film(&markers(&model, &truth), 2, 0.0, 1);
    assert!(
        filmed.calibration_rms_px.iter().all(|r| *r < 1e-6),
        "{:?}",
        filmed.calibration_rms_px
    );
    assert!(filmed.rms_3d_mm < 1e-6, "3-D RMS {} mm", filmed.rms_3d_mm);
    let table = angles(&model, &filmed.trial, &truth);
    let worst = max_error_deg(&table, &truth);
    assert!(worst <= 1e-6, "max |error| {worst:e}°");
}

/// Two cameras 2.4 m from the subject, focal length 1200 px, 0.5 px noise on every image
/// coordinate (calibration and trial).
///
/// Physical bounds: one pixel at 2.4 m is 2400/1200 = 2 mm, so 0.5 px is σ ≈ 1 mm across each
/// ray; two rays at 90° fix all three coordinates to about that, so the 3-D RMS error should be
/// ≈ √3 · 1 mm ≈ 1.7 mm (plus a little from the noisy calibration): bound 2.5 mm. A segment's
/// orientation comes from markers about 100 mm apart: an axis through two points spaced d with
/// independent errors σ per coordinate tilts by ≈ √2·σ/d ≈ 0.8°; a joint combines two
/// segments (×√2 ≈ 1.1°), so each joint's rotation error should be about 1–2° RMS: bound 3°.
/// Per rotation, away from the frames flagged near gimbal lock, the Cardan decomposition
/// amplifies φ and ψ by at most 1/sin 5° ≈ 11 and typically ≈ 2: bound θ 3°, φ and ψ 8°.
#[test]
fn test8_through_two_noisy_cameras() {
    let model = builtin::thesis();
    let truth = test8::motion(50.0);
    let filmed = film(&markers(&model, &truth), 2, 0.5, 11);
    assert!(
        filmed.calibration_rms_px.iter().all(|r| *r < 1.0),
        "{:?}",
        filmed.calibration_rms_px
    );
    assert!(
        filmed.rms_3d_mm > 0.2 && filmed.rms_3d_mm < 2.5,
        "3-D RMS {} mm",
        filmed.rms_3d_mm
    );
    let table = angles(&model, &filmed.trial, &truth);
    let rms = rms_error_deg(&model, &table, &truth);
    for (c, (r, rot)) in rms.iter().enumerate() {
        let id = &table.columns[c].id;
        assert!(*rot < 3.0, "{id}: rotation RMS {rot}°");
        assert!(r[1] < 3.0, "{id}: θ RMS {}°", r[1]);
        assert!(r[0] < 8.0 && r[2] < 8.0, "{id}: φ, ψ RMS {r:?}");
    }
}
