//! DLT calibration and triangulation: calibrate on projected points → residual ≈ 0, and
//! project → triangulate, on random cameras.

use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use um2as_core::dlt::{CalibrationError, Camera, ControlPoint, calibrate};
use um2as_core::triangulate::{TriangulationError, triangulate};

/// A pinhole camera `distance` mm from the origin at azimuth `az` and elevation `el`, looking
/// at the origin, focal length `f` pixels, principal point (640, 512).
fn pinhole(az: f64, el: f64, distance: f64, f: f64) -> Camera {
    let c = Vector3::new(el.cos() * az.cos(), el.sin(), el.cos() * az.sin()) * distance
        + Vector3::new(0.0, 1000.0, 0.0);
    let target = Vector3::new(0.0, 1000.0, 0.0);
    let fwd = (target - c) / (target - c).norm();
    let right = fwd.cross(&Vector3::y());
    let right = right / right.norm();
    let down = fwd.cross(&right);
    let r = Matrix3::from_rows(&[right.transpose(), down.transpose(), fwd.transpose()]);
    let k = Matrix3::new(f, 0.0, 640.0, 0.0, f, 512.0, 0.0, 0.0, 1.0);
    let kr = k * r;
    let kt = -(k * r * c);
    let s = kt[2];
    let mut l = [0.0; 11];
    for i in 0..3 {
        for j in 0..4 {
            let v = if j < 3 { kr[(i, j)] } else { kt[i] };
            if i * 4 + j < 11 {
                l[i * 4 + j] = v / s;
            }
        }
    }
    Camera { l }
}

fn camera() -> impl Strategy<Value = Camera> {
    (
        0.0..std::f64::consts::TAU,
        -0.3f64..0.5,
        2000.0f64..4000.0,
        800.0f64..2000.0,
    )
        .prop_map(|(az, el, d, f)| pinhole(az, el, d, f))
}

fn point() -> impl Strategy<Value = [f64; 3]> {
    (-600.0f64..600.0, 200.0f64..1800.0, -600.0f64..600.0).prop_map(|(x, y, z)| [x, y, z])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Calibrating on exact projections of ≥ 6 non-coplanar points gives back the camera:
    /// reprojection residuals ≈ 0 px and the same projection of new points.
    #[test]
    fn calibrate_on_projected_points(cam in camera(), pts in prop::collection::vec(point(), 8..30), probe in point()) {
        let cps: Vec<ControlPoint> = pts.iter().map(|&w| ControlPoint { world: w, image: cam.project(w).unwrap() }).collect();
        let fit = match calibrate(&cps) {
            Ok(f) => f,
            // Random points can be nearly coplanar; that is refused, not guessed.
            Err(CalibrationError::Coplanar { .. }) => return Ok(()),
            Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
        };
        prop_assert!(fit.rms_px < 1e-6, "rms {}", fit.rms_px);
        let (a, b) = (cam.project(probe).unwrap(), fit.camera.project(probe).unwrap());
        prop_assert!((a[0] - b[0]).abs() < 1e-5 && (a[1] - b[1]).abs() < 1e-5);
    }

    /// project → triangulate gives the point back, from 2 to 4 cameras.
    #[test]
    fn project_then_triangulate(cams in prop::collection::vec(camera(), 2..5), p in point()) {
        let views: Vec<(Camera, [f64; 2])> = cams.iter().map(|c| (*c, c.project(p).unwrap())).collect();
        match triangulate(&views) {
            Ok(t) => {
                for k in 0..3 {
                    prop_assert!((t.point[k] - p[k]).abs() < 1e-6, "{:?} vs {:?}", t.point, p);
                }
                prop_assert!(t.rms_px < 1e-6);
            }
            // Two cameras on (nearly) the same ray are refused, not guessed.
            Err(TriangulationError::Degenerate) => {}
            Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
        }
    }
}

#[test]
fn calibration_refuses_too_few_coplanar_and_non_finite_points() {
    let cam = pinhole(0.5, 0.1, 2400.0, 1200.0);
    let cp = |w: [f64; 3]| ControlPoint {
        world: w,
        image: cam.project(w).unwrap(),
    };
    let five: Vec<_> = (0..5)
        .map(|i| {
            cp([
                i as f64 * 100.0,
                1000.0 + (i * i) as f64 * 30.0,
                50.0 * i as f64,
            ])
        })
        .collect();
    assert_eq!(
        calibrate(&five),
        Err(CalibrationError::TooFewPoints { found: 5 })
    );
    let flat: Vec<_> = (0..9)
        .map(|i| cp([(i % 3) as f64 * 300.0, 1000.0 + (i / 3) as f64 * 300.0, 0.0]))
        .collect();
    assert!(matches!(
        calibrate(&flat),
        Err(CalibrationError::Coplanar { .. })
    ));
    let mut bad: Vec<_> = (0..8)
        .map(|i| {
            cp([
                (i & 1) as f64 * 500.0,
                800.0 + (i & 2) as f64 * 250.0,
                (i & 4) as f64 * 125.0,
            ])
        })
        .collect();
    bad[3].image[1] = f64::NAN;
    assert_eq!(
        calibrate(&bad),
        Err(CalibrationError::NonFinite { index: 3 })
    );
}

#[test]
fn triangulation_skips_missing_views_and_refuses_one_view() {
    let (a, b, c) = (
        pinhole(0.0, 0.1, 2400.0, 1200.0),
        pinhole(1.5, 0.1, 2400.0, 1200.0),
        pinhole(3.0, 0.1, 2400.0, 1200.0),
    );
    let p = [100.0, 900.0, -50.0];
    let views = [
        (a, a.project(p).unwrap()),
        (b, [f64::NAN; 2]),
        (c, c.project(p).unwrap()),
    ];
    let t = triangulate(&views).unwrap();
    assert_eq!(t.views, 2);
    assert!((t.point[0] - 100.0).abs() < 1e-6);
    let one = [(a, a.project(p).unwrap()), (b, [f64::NAN, 3.0])];
    assert_eq!(
        triangulate(&one),
        Err(TriangulationError::TooFewViews { found: 1 })
    );
}
