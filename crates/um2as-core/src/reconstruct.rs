//! From 2-D views of every camera to a 3-D trial: each marker-frame triangulated from the
//! cameras that see it (see [`crate::triangulate`]).

use crate::dlt::Camera;
use crate::trial::{Trial, TrialError};
use crate::triangulate::{TriangulationError, triangulate};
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
    let (frames, markers) = (first.frames(), first.labels.len());
    let mut xyz = Vec::with_capacity(frames * markers * 3);
    let mut rms_px = Vec::with_capacity(frames * markers);
    let (mut too_few_views, mut degenerate) = (0, 0);
    let mut obs: Vec<(Camera, [f64; 2])> = Vec::with_capacity(cameras.len());
    for f in 0..frames {
        for m in 0..markers {
            obs.clear();
            obs.extend(cameras.iter().zip(views).map(|(c, v)| (*c, v.get(f, m))));
            match triangulate(&obs) {
                Ok(t) => {
                    xyz.extend_from_slice(&t.point);
                    rms_px.push(t.rms_px);
                }
                Err(e) => {
                    match e {
                        TriangulationError::TooFewViews { .. } => too_few_views += 1,
                        TriangulationError::Degenerate => degenerate += 1,
                    }
                    xyz.extend_from_slice(&[f64::NAN; 3]);
                    rms_px.push(f64::NAN);
                }
            }
        }
    }
    let trial = Trial::new(first.labels.clone(), first.rate_hz, unit, xyz)?;
    Ok(Reconstruction {
        trial,
        rms_px,
        too_few_views,
        degenerate,
    })
}
