//! `reconstruct` gives every marker-frame exactly what `triangulate` gives it: the chunked SIMD
//! path against the one-marker function, to the bit (a stronger check than any tolerance), on
//! random cameras (2 to 5, so both the fused and the one-pass-per-camera loops; some nearly
//! copies of another, across the singularity threshold; some broken), points and missing
//! views, with chunk tails of every length; and on the edge cases by construction: parallel
//! rays, a point in a camera's focal plane, too few views, a broken camera.

use proptest::prelude::*;
use um2as_core::dlt::Camera;
use um2as_core::reconstruct::{
    ReconstructError, Reconstruction, Views, reconstruct, reconstruct_into,
};
use um2as_core::triangulate::{TriangulationError, triangulate};
use um2as_core::units::LengthUnit;

/// The failures `reconstruct` counted.
#[derive(Debug, Default, PartialEq)]
struct Counts {
    too_few_views: usize,
    degenerate: usize,
}

/// Checks `reconstruct` against `triangulate` on every marker-frame, bit for bit; returns what
/// `triangulate` refused, by reason.
fn check(cameras: &[Camera], views: &[Views]) -> Result<Counts, TestCaseError> {
    let rec = reconstruct(cameras, views, LengthUnit::Millimetre).expect("consistent views");
    let markers = views[0].labels.len();
    let mut expected = Counts::default();
    for f in 0..views[0].frames() {
        for m in 0..markers {
            let obs: Vec<(Camera, [f64; 2])> = cameras
                .iter()
                .zip(views)
                .map(|(c, v)| (*c, v.get(f, m)))
                .collect();
            let (point, rms) = (rec.trial.position(f, m), rec.rms_px[f * markers + m]);
            match triangulate(&obs) {
                Ok(t) => {
                    prop_assert_eq!(point.map(f64::to_bits), t.point.map(f64::to_bits));
                    prop_assert_eq!(rms.to_bits(), t.rms_px.to_bits(), "{:?}", obs);
                }
                Err(e) => {
                    prop_assert!(point.iter().all(|c| c.is_nan()) && rms.is_nan());
                    match e {
                        TriangulationError::TooFewViews { .. } => expected.too_few_views += 1,
                        TriangulationError::Degenerate => expected.degenerate += 1,
                    }
                }
            }
        }
    }
    let got = Counts {
        too_few_views: rec.too_few_views,
        degenerate: rec.degenerate,
    };
    prop_assert_eq!(&got, &expected);
    Ok(got)
}

/// One camera's views of `frames × markers` marker-frames, `uv` frame-major.
fn views(markers: usize, uv: Vec<f64>) -> Views {
    Views {
        labels: (0..markers).map(|m| format!("M{m}")).collect(),
        rate_hz: 100.0,
        uv,
    }
}

/// A pinhole camera at `centre` looking at the origin, focal length `f` px, principal point
/// (640, 512), as DLT coefficients.
fn pinhole(centre: [f64; 3], f: f64) -> Camera {
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let unit = |v: [f64; 3]| v.map(|c| c / norm(v));
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let fwd = unit(centre.map(|c| -c));
    let right = unit(cross(fwd, [0.0, 1.0, 0.0]));
    let down = cross(fwd, right);
    let k = [[f, 0.0, 640.0], [0.0, f, 512.0], [0.0, 0.0, 1.0]];
    let r = [right, down, fwd];
    let mut p = [[0.0; 4]; 3];
    for i in 0..3 {
        for j in 0..3 {
            p[i][j] = (0..3).map(|n| k[i][n] * r[n][j]).sum();
        }
        p[i][3] = -(0..3).map(|j| p[i][j] * centre[j]).sum::<f64>();
    }
    let s = p[2][3];
    let mut l = [0.0; 11];
    for (k, l) in l.iter_mut().enumerate() {
        *l = p[k / 4][k % 4] / s;
    }
    Camera { l }
}

/// Cameras a lab would have, or coefficients any numbers.
fn camera() -> impl Strategy<Value = Camera> {
    let pinhole = (
        (0.0..std::f64::consts::TAU, -0.5f64..0.8, 2.0f64..6.0),
        500.0f64..3000.0,
    )
        .prop_map(|((az, el, d), f)| {
            let c = [el.cos() * az.cos(), el.sin(), el.cos() * az.sin()].map(|c| c * d);
            pinhole(c, f)
        });
    let raw = prop::array::uniform11(-1000.0f64..1000.0).prop_map(|mut l| {
        for c in &mut l[8..] {
            *c /= 1000.0;
        }
        Camera { l }
    });
    prop_oneof![8 => pinhole, 3 => raw]
}

/// What a camera makes of a point.
#[derive(Clone, Copy, Debug)]
enum Observation {
    /// Its projection plus this noise, px.
    Seen(f64, f64),
    /// NaN, NaN.
    Missing,
    /// One coordinate NaN.
    HalfMissing,
    /// An infinite coordinate.
    Infinite,
}

fn observation() -> impl Strategy<Value = Observation> {
    prop_oneof![
        14 => (-2.0f64..2.0, -2.0f64..2.0).prop_map(|(u, v)| Observation::Seen(u, v)),
        4 => Just(Observation::Missing),
        1 => Just(Observation::HalfMissing),
        1 => Just(Observation::Infinite),
    ]
}

/// Image coordinates of `p` in `cam` as `obs` says; NaN where `p` is in its focal plane.
fn observe(cam: &Camera, p: [f64; 3], obs: Observation) -> [f64; 2] {
    match (obs, cam.project(p)) {
        (Observation::Seen(du, dv), Some([u, v])) => [u + du, v + dv],
        (Observation::HalfMissing, Some([u, _])) => [u, f64::NAN],
        (Observation::Infinite, _) => [f64::INFINITY, 0.0],
        _ => [f64::NAN; 2],
    }
}

/// How a camera of a scene is made from the first ones.
#[derive(Clone, Copy, Debug)]
enum Variant {
    /// As drawn.
    Own,
    /// A copy of camera `i % k` (camera `k` itself is the `k`-th), every coefficient off by a
    /// relative `10^-e` or so (`e = 16`: an exact copy): parallel rays, or nearly, where only
    /// copies see a marker, across the singularity threshold.
    Copy(usize, i32),
    /// Broken after imaging: coefficient `c` becomes NaN or ∞ (a damaged calibration file).
    Broken(usize, f64),
}

fn variant() -> impl Strategy<Value = Variant> {
    prop_oneof![
        6 => Just(Variant::Own),
        3 => (0usize..5, 4i32..=16).prop_map(|(i, e)| Variant::Copy(i, e)),
        1 => (0usize..11, prop_oneof![Just(f64::NAN), Just(f64::INFINITY)])
            .prop_map(|(c, x)| Variant::Broken(c, x)),
    ]
}

/// Cameras and their views of random points: 2 to 5 cameras, some of them (near) copies of
/// another or broken, 1 to 200 marker-frames.
fn scene() -> impl Strategy<Value = (Vec<Camera>, Vec<Views>)> {
    (2usize..=5, 1usize..=4, 1usize..=50)
        .prop_flat_map(|(cameras, markers, frames)| {
            let n = markers * frames;
            (
                prop::collection::vec(camera(), cameras),
                prop::collection::vec(variant(), cameras),
                prop::collection::vec(prop::array::uniform3(-1.0f64..1.0), n),
                prop::collection::vec(observation(), n * cameras),
                Just(markers),
            )
        })
        .prop_map(|(mut cameras, variants, points, obs, markers)| {
            for (k, variant) in variants.iter().enumerate().skip(1) {
                if let Variant::Copy(i, e) = *variant {
                    let mut l = cameras[i % k].l;
                    for (c, l) in l.iter_mut().enumerate() {
                        *l *= 1.0 + 10f64.powi(-e) * ((c + k) as f64).sin();
                    }
                    cameras[k] = Camera { l };
                }
            }
            let views = cameras
                .iter()
                .enumerate()
                .map(|(k, cam)| {
                    let o = &obs[k * points.len()..];
                    let uv = points.iter().zip(o).flat_map(|(&p, &o)| observe(cam, p, o));
                    views(markers, uv.collect())
                })
                .collect();
            for (cam, variant) in cameras.iter_mut().zip(&variants) {
                if let Variant::Broken(c, x) = *variant {
                    cam.l[c] = x;
                }
            }
            (cameras, views)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Bit for bit what `triangulate` gives, and the same failures counted.
    #[test]
    fn reconstruct_is_triangulate_per_marker_frame((cameras, views) in scene()) {
        check(&cameras, &views)?;
    }

    /// Into the memory of another scene's reconstruction (longer or shorter, more or fewer
    /// markers), bit for bit what a fresh `reconstruct` gives.
    #[test]
    fn issue_6_reconstruct_into_is_reconstruct((old_cams, old_views) in scene(), (cameras, views) in scene()) {
        let mut rec = reconstruct(&old_cams, &old_views, LengthUnit::Metre).expect("consistent views");
        reconstruct_into(&cameras, &views, LengthUnit::Millimetre, &mut rec).expect("consistent views");
        let fresh = reconstruct(&cameras, &views, LengthUnit::Millimetre).expect("consistent views");
        prop_assert_eq!(bits(&rec), bits(&fresh));
    }
}

/// A reconstruction's trial (labels, rate, unit, first frame; positions), its errors and its
/// counts, numbers as bits (so that NaN equals NaN).
type Bits = (
    (Vec<String>, u64, LengthUnit, u32),
    Vec<u64>,
    Vec<u64>,
    (usize, usize),
);

/// Everything in a reconstruction, with its numbers as bits.
fn bits(rec: &Reconstruction) -> Bits {
    let t = &rec.trial;
    let b = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    (
        (
            t.labels().to_vec(),
            t.rate_hz().to_bits(),
            t.unit(),
            t.first_frame(),
        ),
        b(t.positions()),
        b(&rec.rms_px),
        (rec.too_few_views, rec.degenerate),
    )
}

#[test]
fn issue_6_reconstruct_into_leaves_its_output_on_an_error() {
    let cams: Vec<Camera> = (0..2).map(|k| ring(k as f64 * 1.3)).collect();
    let good = exact_views(&cams, &points(70));
    let mut rec = reconstruct(&cams, &good, LengthUnit::Metre).expect("consistent views");
    let before = bits(&rec);
    let mut part = good.clone();
    for v in &mut part {
        v.uv.pop();
    }
    let mut other = good.clone();
    other[1].labels = vec!["other".into()];
    let cases = [
        (&cams[..1], &good[..1], ReconstructError::TooFewCameras(1)),
        (
            &cams[..],
            &good[..1],
            ReconstructError::CountMismatch {
                cameras: 2,
                views: 1,
            },
        ),
        (
            &cams[..],
            &other[..],
            ReconstructError::Inconsistent { index: 1 },
        ),
        (&cams[..], &part[..], ReconstructError::PartFrame),
    ];
    for (cameras, views, error) in cases {
        assert_eq!(
            reconstruct(cameras, views, LengthUnit::Metre),
            Err(error.clone())
        );
        assert_eq!(
            reconstruct_into(cameras, views, LengthUnit::Metre, &mut rec),
            Err(error)
        );
        assert_eq!(bits(&rec), before);
    }
}

/// A camera at `centre` on a circle of radius 3 around the lab's y axis.
fn ring(angle: f64) -> Camera {
    pinhole([3.0 * angle.cos(), 0.5, 3.0 * angle.sin()], 1000.0)
}

/// `n` points along a curve through the capture volume.
fn points(n: usize) -> Vec<[f64; 3]> {
    (0..n)
        .map(|i| {
            let t = i as f64 * 0.37;
            [0.5 * t.sin(), 0.3 * (1.7 * t).cos(), 0.4 * (0.6 * t).sin()]
        })
        .collect()
}

/// Each camera's exact views of `points`, one marker.
fn exact_views(cameras: &[Camera], points: &[[f64; 3]]) -> Vec<Views> {
    cameras
        .iter()
        .map(|c| {
            views(
                1,
                points.iter().flat_map(|&p| c.project(p).unwrap()).collect(),
            )
        })
        .collect()
}

#[test]
fn chunk_tails_of_every_length_match() {
    for cameras in 2..=5 {
        let cams: Vec<Camera> = (0..cameras).map(|k| ring(k as f64 * 1.3)).collect();
        for n in [1, 2, 63, 64, 65, 127, 128, 129, 200] {
            let counts = check(&cams, &exact_views(&cams, &points(n))).unwrap();
            assert_eq!(
                counts,
                Counts::default(),
                "{cameras} cameras, {n} marker-frames"
            );
        }
    }
}

/// Two copies of one camera: every ray pair is parallel, so every marker-frame is degenerate.
#[test]
fn parallel_rays_are_degenerate() {
    let cam = ring(0.0);
    let cams = [cam, cam];
    let counts = check(&cams, &exact_views(&cams, &points(100))).unwrap();
    assert_eq!(counts.degenerate, 100);
}

/// A point that the least-squares solution puts exactly in camera B's focal plane (`w = 0`):
/// A images (x, y), B's projection has `w = 1 − x`, and the views give x = 1 exactly. The
/// normal equations are regular; the projection test makes it degenerate.
#[test]
fn solution_in_a_focal_plane_is_degenerate() {
    let a = Camera {
        l: [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    };
    let b = Camera {
        l: [0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0],
    };
    let obs = [(a, [1.0, 0.5]), (b, [0.0, 0.0])];
    assert_eq!(triangulate(&obs), Err(TriangulationError::Degenerate));
    let views = [views(1, vec![1.0, 0.5]), views(1, vec![0.0, 0.0])];
    let counts = check(&[a, b], &views).unwrap();
    assert_eq!(counts.degenerate, 1);
}

/// Seen by one camera, by none, or with one coordinate missing: too few views, whichever
/// camera it is and however many there are.
#[test]
fn too_few_views_are_counted() {
    for cameras in 2..=5 {
        let cams: Vec<Camera> = (0..cameras).map(|k| ring(k as f64 * 1.1)).collect();
        let pts = points(3 * cameras);
        let mut views = exact_views(&cams, &pts);
        for (k, v) in views.iter_mut().enumerate() {
            for (i, uv) in v.uv.chunks_exact_mut(2).enumerate() {
                // Marker-frame i is seen only by camera i % cameras if i < 2·cameras, else by
                // none; camera k keeps u but loses v in the rest.
                if i % cameras != k || i >= 2 * cameras {
                    uv[1] = f64::NAN;
                }
            }
        }
        let counts = check(&cams, &views).unwrap();
        assert_eq!(counts.too_few_views, 3 * cameras);
    }
}

/// A camera with a NaN coefficient spoils exactly the marker-frames it sees.
#[test]
fn broken_camera_spoils_only_what_it_sees() {
    let mut cams = vec![ring(0.0), ring(1.5), ring(3.0)];
    let pts = points(70);
    let mut views = exact_views(&cams, &pts);
    cams[2].l[5] = f64::NAN;
    for uv in views[2].uv.chunks_exact_mut(2).step_by(2) {
        uv.fill(f64::NAN);
    }
    let counts = check(&cams, &views).unwrap();
    assert_eq!(counts.degenerate, 35);
}
