//! Shared helpers of the workspace tests: the closed loop from ground-truth angles through
//! Gen_Mark (and optionally virtual cameras) to the core's analysis.

use um2as_core::analysis::{Selection, analyse};
use um2as_core::angle_table::AngleTable;
use um2as_core::dlt::{ControlPoint, calibrate};
use um2as_core::model::BodyModel;
use um2as_core::reconstruct::reconstruct;
use um2as_core::trial::Trial;
use um2as_core::units::LengthUnit;
use um2as_genmark::cameras::{Imaging, Rig, calibration_object, image_points, place, views};
use um2as_genmark::motion::Motion;
use um2as_genmark::rng::Rng;
use um2as_genmark::skeleton::{Anthropometry, for_model};

/// Markers of `model` for `motion` (exact, mm) for a subject 1.75 m tall.
pub fn markers(model: &BodyModel, motion: &Motion) -> Trial {
    let sk = for_model(model, &Anthropometry::from_height(1.75)).expect("built-in model");
    um2as_genmark::kinematics::generate(model, &sk, motion).expect("generate")
}

/// The trial through a TDC file and back.
pub fn through_tdc(trial: &Trial) -> Trial {
    let mut bytes = Vec::new();
    um2as_core::io::tdc::write(trial, &mut bytes).expect("write");
    um2as_core::io::tdc::parse(&bytes).expect("read")
}

/// Every joint of the motion, with the model's default rotations, analysed.
pub fn angles(model: &BodyModel, trial: &Trial, motion: &Motion) -> AngleTable {
    let ids: Vec<&str> = motion.joints.iter().map(String::as_str).collect();
    analyse(trial, model, &Selection::joints(model, &ids)).expect("analyse")
}

/// Largest |computed − truth| over all frames, joints and computed rotations, degrees.
pub fn max_error_deg(table: &AngleTable, motion: &Motion) -> f64 {
    let mut worst: f64 = 0.0;
    for (c, col) in table.columns.iter().enumerate() {
        let j = motion.column(&col.id).expect("joint in motion");
        for f in 0..table.frames() {
            let got = table.angles(f, c).to_array();
            let want = motion.get(f, j);
            for n in 0..3 {
                if col.dofs.to_array()[n] {
                    worst = worst.max((got[n] - want[n]).to_degrees().abs());
                }
            }
        }
    }
    worst
}

/// The angle set equivalent to `got` (either solution of the same rotation, each angle shifted
/// by whole turns) nearest to `want`; reduced joints only shift by turns.
pub fn nearest_equivalent(got: [f64; 3], want: [f64; 3], full: bool) -> [f64; 3] {
    use std::f64::consts::{PI, TAU};
    let shift = |g: [f64; 3]| [0, 1, 2].map(|n| g[n] + TAU * ((want[n] - g[n]) / TAU).round());
    let a = shift(got);
    if !full {
        return a;
    }
    let b = shift([got[0] + PI, PI - got[1], got[2] + PI]);
    let d = |x: [f64; 3]| (0..3).map(|n| (x[n] - want[n]).powi(2)).sum::<f64>();
    if d(b) < d(a) { b } else { a }
}

/// Per joint: RMS of (computed − truth) per rotation, degrees, and the RMS of the angle of the
/// rotation between computed and true joint rotations (representation-free), degrees.
/// Frames flagged near gimbal lock are left out of the per-rotation RMS (there φ and ψ are
/// ill-conditioned, and the flag tells the user so); each frame's angles are compared in the
/// representation nearest the truth, since a rotation does not say which of its two angle sets
/// a noisy motion took through a near-lock stretch.
pub fn rms_error_deg(
    model: &BodyModel,
    table: &AngleTable,
    motion: &Motion,
) -> Vec<([f64; 3], f64)> {
    table
        .columns
        .iter()
        .enumerate()
        .map(|(c, col)| {
            let j = motion.column(&col.id).expect("joint in motion");
            let joint = model.joint(&col.id).expect("joint in model");
            let full = col.dofs.count() == 3;
            let (mut sq, mut n, mut rot_sq, mut rot_n) = ([0.0; 3], 0usize, 0.0, 0usize);
            for f in 0..table.frames() {
                let got = table.angles(f, c).to_array();
                if got
                    .iter()
                    .enumerate()
                    .any(|(k, g)| col.dofs.to_array()[k] && g.is_nan())
                {
                    continue;
                }
                let want = motion.get(f, j);
                let signed = |a: [f64; 3]| [0, 1, 2].map(|k| a[k] * joint.signs[k].factor());
                let rg = col.dofs.matrix(col.sequence, signed(got));
                let rt = col.dofs.matrix(col.sequence, signed(want));
                let cos = (((rg.transpose() * rt).trace() - 1.0) / 2.0).clamp(-1.0, 1.0);
                rot_sq += cos.acos().to_degrees().powi(2);
                rot_n += 1;
                if table
                    .flags(f, c)
                    .contains(um2as_core::angle_table::Flags::NEAR_GIMBAL_LOCK)
                {
                    continue;
                }
                let got = nearest_equivalent(got, want, full);
                n += 1;
                for r in 0..3 {
                    if col.dofs.to_array()[r] {
                        sq[r] += (got[r] - want[r]).to_degrees().powi(2);
                    }
                }
            }
            (
                sq.map(|s| (s / n.max(1) as f64).sqrt()),
                (rot_sq / rot_n.max(1) as f64).sqrt(),
            )
        })
        .collect()
}

/// The result of filming a trial with virtual cameras and reconstructing it.
pub struct Filmed {
    /// The reconstructed trial.
    pub trial: Trial,
    /// Calibration RMS reprojection error per camera, pixels.
    pub calibration_rms_px: Vec<f64>,
    /// 3-D RMS error of the reconstructed markers against the truth, mm.
    pub rms_3d_mm: f64,
}

/// Films `truth` with `cameras` virtual cameras, calibrates each on the calibration object,
/// and reconstructs the markers: the thesis's whole chain.
pub fn film(truth: &Trial, cameras: usize, pixel_noise: f64, seed: u64) -> Filmed {
    let rig = Rig {
        cameras,
        ..Rig::default()
    };
    let cams = place(&rig);
    let object = calibration_object(rig.target);
    let imaging = Imaging {
        pixel_noise,
        occlusion: 0.0,
        seed,
    };
    let mut rng = Rng::new(seed);
    let mut fitted = Vec::new();
    let mut calibration_rms_px = Vec::new();
    let mut all_views = Vec::new();
    for (k, cam) in cams.iter().enumerate() {
        let seen = image_points(&cam.camera, &object, &imaging, &mut rng);
        let cps: Vec<ControlPoint> = object
            .iter()
            .zip(&seen)
            .map(|((_, w), (_, uv))| ControlPoint {
                world: *w,
                image: *uv,
            })
            .collect();
        let fit = calibrate(&cps).expect("calibrate");
        calibration_rms_px.push(fit.rms_px);
        fitted.push(fit.camera);
        all_views.push(views(&cam.camera, truth, &imaging, k as u64 + 1));
    }
    let rec = reconstruct(&fitted, &all_views, LengthUnit::Millimetre).expect("reconstruct");
    let (mut sq, mut n) = (0.0, 0usize);
    for (a, b) in rec
        .trial
        .positions()
        .chunks(3)
        .zip(truth.positions().chunks(3))
    {
        if a[0].is_finite() {
            sq += (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>();
            n += 1;
        }
    }
    Filmed {
        trial: rec.trial,
        calibration_rms_px,
        rms_3d_mm: (sq / n.max(1) as f64).sqrt(),
    }
}
