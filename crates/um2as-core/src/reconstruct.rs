//! From 2-D views of every camera to a 3-D trial: each marker-frame triangulated from the
//! cameras that see it (see [`crate::triangulate`]).

use crate::dlt::Camera;
use crate::trial::{Trial, TrialError};
use crate::triangulate::batch;
use crate::units::LengthUnit;

/// One camera's image coordinates of every marker: `frames × markers × (u, v)` in pixels,
/// frame-major; NaN where the camera did not see the marker.
#[derive(Clone, Debug, PartialEq)]
pub struct Views {
    /// Marker labels, in column order.
    pub labels: Vec<String>,
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// `frames × markers × 2`, pixels.
    pub uv: Vec<f64>,
}

impl Views {
    /// Number of frames.
    pub fn frames(&self) -> usize {
        if self.labels.is_empty() {
            0
        } else {
            self.uv.len() / (2 * self.labels.len())
        }
    }

    /// Image position of one marker in one frame.
    pub fn get(&self, frame: usize, marker: usize) -> [f64; 2] {
        let k = 2 * (frame * self.labels.len() + marker);
        [self.uv[k], self.uv[k + 1]]
    }
}

/// Why the views could not be reconstructed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReconstructError {
    /// Not as many cameras as views.
    #[error("{cameras} camera(s) for {views} view file(s): give one camera per view")]
    CountMismatch {
        /// Cameras given.
        cameras: usize,
        /// Views given.
        views: usize,
    },
    /// Fewer than two cameras.
    #[error("reconstruction needs at least 2 cameras, got {0}")]
    TooFewCameras(usize),
    /// Two views disagree on labels or frame count.
    #[error("view {index} (0-based) has other markers or frames than view 0")]
    Inconsistent {
        /// The view that differs.
        index: usize,
    },
    /// The result is not a valid trial.
    #[error("{0}")]
    Trial(#[from] TrialError),
}

/// A reconstructed trial and the reprojection error of each marker-frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Reconstruction {
    /// The 3-D trial, in the unit of the calibration object.
    pub trial: Trial,
    /// RMS reprojection error per marker-frame, pixels (NaN where not reconstructed).
    pub rms_px: Vec<f64>,
    /// Marker-frames seen by fewer than two cameras (left missing).
    pub too_few_views: usize,
    /// Marker-frames whose rays were parallel (left missing).
    pub degenerate: usize,
}

/// Triangulates every marker-frame seen by at least two cameras; the others are missing (NaN)
/// and counted.
///
/// Each marker-frame gets exactly (to the bit) what
/// [`triangulate`](crate::triangulate::triangulate) gives for its views; the marker-frames are
/// processed in SIMD-friendly chunks, in one thread.
///
/// ```
/// use um2as_core::dlt::Camera;
/// use um2as_core::reconstruct::{Views, reconstruct};
/// use um2as_core::units::LengthUnit;
/// let a = Camera { l: [1000.0, 0.0, 0.0, 320.0, 0.0, 1000.0, 0.0, 240.0, 0.0, 0.0, 0.4] };
/// let b = Camera { l: [0.0, 0.0, 1000.0, 320.0, 0.0, 1000.0, 0.0, 240.0, -0.4, 0.0, 0.0] };
/// let p = [0.1, 0.2, 0.3];
/// // One marker, two frames; camera b misses it in the second.
/// let view = |uv: Vec<f64>| Views { labels: vec!["M".into()], rate_hz: 100.0, uv };
/// let [ua, va] = a.project(p).unwrap();
/// let [ub, vb] = b.project(p).unwrap();
/// let views = [view(vec![ua, va, ua, va]), view(vec![ub, vb, f64::NAN, f64::NAN])];
/// let rec = reconstruct(&[a, b], &views, LengthUnit::Metre).unwrap();
/// assert!((rec.trial.position(0, 0)[2] - 0.3).abs() < 1e-12 && rec.rms_px[0] < 1e-9);
/// assert!(rec.trial.position(1, 0)[0].is_nan() && rec.too_few_views == 1);
/// ```
///
/// # Errors
/// [`ReconstructError`] when cameras and views do not match.
pub fn reconstruct(
    cameras: &[Camera],
    views: &[Views],
    unit: LengthUnit,
) -> Result<Reconstruction, ReconstructError> {
    if cameras.len() != views.len() {
        return Err(ReconstructError::CountMismatch {
            cameras: cameras.len(),
            views: views.len(),
        });
    }
    if cameras.len() < 2 {
        return Err(ReconstructError::TooFewCameras(cameras.len()));
    }
    let first = &views[0];
    for (index, v) in views.iter().enumerate().skip(1) {
        if v.labels != first.labels || v.uv.len() != first.uv.len() {
            return Err(ReconstructError::Inconsistent { index });
        }
    }
    let n = first.frames() * first.labels.len();
    let uv: Vec<&[f64]> = views.iter().map(|v| &v.uv[..2 * n]).collect();
    let mut xyz = vec![0.0; 3 * n];
    let mut rms_px = vec![0.0; n];
    let failures = batch::triangulate_all(cameras, &uv, &mut xyz, &mut rms_px);
    let trial = Trial::new(first.labels.clone(), first.rate_hz, unit, xyz)?;
    Ok(Reconstruction {
        trial,
        rms_px,
        too_few_views: failures.too_few_views,
        degenerate: failures.degenerate,
    })
}
