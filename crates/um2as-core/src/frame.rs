//! Segment frames from markers, as data.
//!
//! A [`FrameDefinition`] says which markers give a segment's frame; [`ResolvedFrame::build`]
//! is the one function that builds any of them, frame after frame. Two kinds cover the thesis
//! and the literature:
//!
//! * [`FrameDefinition::Axes`]: an origin (the mean of some markers), a *primary* axis from one
//!   point to another (each the mean of some markers), and a *secondary* axis that a second
//!   vector approximates. Like OpenSim's `StationDefinedFrame`, the primary axis is kept exactly,
//!   the secondary vector is made perpendicular to it (Gram–Schmidt: its component along the
//!   primary axis is removed) and the third axis completes a right-handed frame. This covers the
//!   thesis's 3-marker units (front x, back x, y marker: eq. 3.8–3.14), its 2-marker units whose
//!   y axis runs from the pair's midpoint to the proximal unit's midpoint (eq. 3.22), and the
//!   original UM²AS upper-limb frames (eq. 2.19).
//! * [`FrameDefinition::Cluster`]: three or more markers whose positions in the segment frame
//!   are known, fitted by least squares (Söderkvist & Wedin 1993, by singular value
//!   decomposition); markers missing in a frame are left out while three remain.
//!
//! Coincident or collinear markers, and missing markers, give a typed [`FrameError`], never a
//! NaN frame.

use crate::euler::Axis;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

mod bulk;
mod transpose;
pub use bulk::MarkerLanes;
pub(crate) use bulk::{Ahead, BLOCK, aligned, aligned_mut, lane_buffer, lane_stride};

/// How a segment's frame is built from markers (marker labels, resolved against a trial).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FrameDefinition {
    /// Origin, an exact primary axis and an approximate secondary axis.
    Axes {
        /// The origin is the mean of these markers.
        origin: Vec<String>,
        /// The primary axis, kept exactly.
        primary: AxisDefinition,
        /// The secondary axis, made perpendicular to the primary.
        secondary: AxisDefinition,
    },
    /// A least-squares fit of markers with known positions in the segment frame.
    Cluster {
        /// The markers and where they sit in the segment frame.
        markers: Vec<ClusterMarker>,
    },
}

/// An axis given by the vector from one point to another, each the mean of some markers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AxisDefinition {
    /// Which axis of the segment frame this vector gives.
    pub axis: Axis,
    /// The vector starts at the mean of these markers.
    pub from: Vec<String>,
    /// The vector ends at the mean of these markers.
    pub to: Vec<String>,
}

/// A marker of a [`FrameDefinition::Cluster`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClusterMarker {
    /// Marker label.
    pub label: String,
    /// Position in the segment frame, in the trial's length unit.
    pub position: [f64; 3],
}

/// A segment's pose in one frame: `lab_from_segment`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Rotation whose columns are the segment's x, y, z axes in lab coordinates.
    pub rotation: Matrix3<f64>,
    /// The segment frame's origin in the lab.
    pub origin: Vector3<f64>,
}

impl Pose {
    /// `lab_from_segment * point_in_segment`.
    pub fn transform(&self, point_in_segment: Vector3<f64>) -> Vector3<f64> {
        self.rotation * point_in_segment + self.origin
    }

    /// `segment_from_lab * point_in_lab`.
    pub fn inverse_transform(&self, point_in_lab: Vector3<f64>) -> Vector3<f64> {
        self.rotation.transpose() * (point_in_lab - self.origin)
    }
}

/// Why a definition cannot be used with a trial's labels.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DefinitionError {
    /// A marker label is not in the trial.
    #[error("marker '{label}' is not in the trial")]
    UnknownMarker {
        /// The label.
        label: String,
    },
    /// A point is the mean of no marker.
    #[error("the {what} names no marker")]
    EmptyPoint {
        /// Which point: "origin", "primary axis start", …
        what: &'static str,
    },
    /// Primary and secondary axes are the same axis.
    #[error("primary and secondary axes are both {0:?}")]
    SameAxis(Axis),
    /// A cluster needs at least three markers.
    #[error("a cluster needs at least 3 markers, got {found}")]
    ClusterTooSmall {
        /// Markers given.
        found: usize,
    },
}

/// Why a frame could not be built in one time frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum FrameError {
    /// A marker the frame needs is missing (NaN) in this frame.
    #[error("marker #{marker} is missing")]
    MissingMarker {
        /// Index of the marker in the trial.
        marker: usize,
    },
    /// The two points of the primary axis coincide.
    #[error("the primary axis has zero length (coincident markers)")]
    Coincident,
    /// The secondary vector is parallel to the primary axis.
    #[error("the secondary vector is parallel to the primary axis (collinear markers)")]
    Collinear,
}

/// Smallest sine of the angle between primary axis and secondary vector before the markers
/// count as collinear: below this the secondary axis is not determined to better than about
/// 1e-6 rad per unit of marker noise.
pub const COLLINEAR_SIN: f64 = 1e-6;

/// A [`FrameDefinition`] with its labels resolved to marker indices in one trial.
#[derive(Clone, Debug, PartialEq)]
pub enum ResolvedFrame {
    /// See [`FrameDefinition::Axes`].
    Axes {
        /// Origin marker indices.
        origin: Vec<usize>,
        /// Primary axis and its start and end marker indices.
        primary: (Axis, Vec<usize>, Vec<usize>),
        /// Secondary axis and its start and end marker indices.
        secondary: (Axis, Vec<usize>, Vec<usize>),
    },
    /// See [`FrameDefinition::Cluster`].
    Cluster {
        /// Marker indices and positions in the segment frame.
        markers: Vec<(usize, Vector3<f64>)>,
    },
}

impl FrameDefinition {
    /// The thesis's 3-marker unit (eq. 3.8–3.14): origin midway between the front and back
    /// x-markers, x from back to front, y towards the y-marker.
    pub fn three_marker(front: &str, back: &str, y: &str) -> Self {
        let fb = vec![front.to_owned(), back.to_owned()];
        Self::Axes {
            origin: fb.clone(),
            primary: AxisDefinition {
                axis: Axis::X,
                from: vec![back.into()],
                to: vec![front.into()],
            },
            secondary: AxisDefinition {
                axis: Axis::Y,
                from: fb,
                to: vec![y.to_owned()],
            },
        }
    }

    /// The thesis's 2-marker unit (eq. 3.22): origin midway between the pair, x from back to
    /// front, y from the pair's midpoint to the midpoint of the proximal unit's pair.
    pub fn two_marker(front: &str, back: &str, proximal_front: &str, proximal_back: &str) -> Self {
        let fb = vec![front.to_owned(), back.to_owned()];
        Self::Axes {
            origin: fb.clone(),
            primary: AxisDefinition {
                axis: Axis::X,
                from: vec![back.into()],
                to: vec![front.into()],
            },
            secondary: AxisDefinition {
                axis: Axis::Y,
                from: fb,
                to: vec![proximal_front.to_owned(), proximal_back.to_owned()],
            },
        }
    }

    /// Every marker label the definition uses, each once, in order of first use.
    pub fn labels(&self) -> Vec<&str> {
        let all: Vec<&str> = match self {
            Self::Axes {
                origin,
                primary,
                secondary,
            } => origin
                .iter()
                .chain(&primary.from)
                .chain(&primary.to)
                .chain(&secondary.from)
                .chain(&secondary.to)
                .map(String::as_str)
                .collect(),
            Self::Cluster { markers } => markers.iter().map(|m| m.label.as_str()).collect(),
        };
        let mut out: Vec<&str> = Vec::with_capacity(all.len());
        for l in all {
            if !out.contains(&l) {
                out.push(l);
            }
        }
        out
    }

    /// Resolves labels to marker indices with `index_of`.
    ///
    /// # Errors
    /// [`DefinitionError`] for an unknown label, an empty point, equal axes, or a cluster of
    /// fewer than three markers.
    pub fn resolve(
        &self,
        index_of: impl Fn(&str) -> Option<usize>,
    ) -> Result<ResolvedFrame, DefinitionError> {
        let find = |labels: &[String], what: &'static str| -> Result<Vec<usize>, DefinitionError> {
            if labels.is_empty() {
                return Err(DefinitionError::EmptyPoint { what });
            }
            labels
                .iter()
                .map(|l| {
                    index_of(l).ok_or_else(|| DefinitionError::UnknownMarker { label: l.clone() })
                })
                .collect()
        };
        match self {
            Self::Axes {
                origin,
                primary,
                secondary,
            } => {
                if primary.axis == secondary.axis {
                    return Err(DefinitionError::SameAxis(primary.axis));
                }
                Ok(ResolvedFrame::Axes {
                    origin: find(origin, "origin")?,
                    primary: (
                        primary.axis,
                        find(&primary.from, "primary axis start")?,
                        find(&primary.to, "primary axis end")?,
                    ),
                    secondary: (
                        secondary.axis,
                        find(&secondary.from, "secondary axis start")?,
                        find(&secondary.to, "secondary axis end")?,
                    ),
                })
            }
            Self::Cluster { markers } => {
                if markers.len() < 3 {
                    return Err(DefinitionError::ClusterTooSmall {
                        found: markers.len(),
                    });
                }
                let idx = markers
                    .iter()
                    .map(|m| {
                        index_of(&m.label)
                            .map(|i| (i, Vector3::from(m.position)))
                            .ok_or_else(|| DefinitionError::UnknownMarker {
                                label: m.label.clone(),
                            })
                    })
                    .collect::<Result<_, _>>()?;
                Ok(ResolvedFrame::Cluster { markers: idx })
            }
        }
    }
}

impl ResolvedFrame {
    /// Every marker index used.
    pub fn markers(&self) -> Vec<usize> {
        let mut out = Vec::new();
        match self {
            Self::Axes {
                origin,
                primary,
                secondary,
            } => {
                for i in origin
                    .iter()
                    .chain(&primary.1)
                    .chain(&primary.2)
                    .chain(&secondary.1)
                    .chain(&secondary.2)
                {
                    if !out.contains(i) {
                        out.push(*i);
                    }
                }
            }
            Self::Cluster { markers } => out.extend(markers.iter().map(|m| m.0)),
        }
        out
    }

    /// Builds the segment's pose from one frame of marker positions, laid out
    /// `[marker][x, y, z]` (`frame.len()` = 3 × markers).
    ///
    /// ```
    /// use um2as_core::frame::FrameDefinition;
    /// let def = FrameDefinition::three_marker("front", "back", "up");
    /// let labels = ["front", "back", "up"];
    /// let r = def.resolve(|l| labels.iter().position(|x| *x == l)).unwrap();
    /// let pose = r.build(&[1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0, 0.0]).unwrap();
    /// assert_eq!(pose.rotation, nalgebra::Matrix3::identity());
    /// ```
    ///
    /// # Errors
    /// [`FrameError`] for a missing marker, coincident or collinear markers.
    pub fn build(&self, frame: &[f64]) -> Result<Pose, FrameError> {
        match self {
            Self::Axes {
                origin,
                primary,
                secondary,
            } => {
                let o = mean(frame, origin)?;
                let p = mean(frame, &primary.2)? - mean(frame, &primary.1)?;
                let q = mean(frame, &secondary.2)? - mean(frame, &secondary.1)?;
                let rotation = axes_from(primary.0, p, secondary.0, q)?;
                Ok(Pose {
                    rotation,
                    origin: o,
                })
            }
            Self::Cluster { markers } => fit_cluster(frame, markers),
        }
    }
}

fn marker(frame: &[f64], i: usize) -> Result<Vector3<f64>, FrameError> {
    let v = Vector3::new(frame[3 * i], frame[3 * i + 1], frame[3 * i + 2]);
    if v.iter().all(|c| c.is_finite()) {
        Ok(v)
    } else {
        Err(FrameError::MissingMarker { marker: i })
    }
}

fn mean(frame: &[f64], idx: &[usize]) -> Result<Vector3<f64>, FrameError> {
    let mut s = Vector3::zeros();
    for &i in idx {
        s += marker(frame, i)?;
    }
    Ok(s / idx.len() as f64)
}

/// The unit vector along `v`, or `None` when `v` has zero length or is not finite.
pub fn unit(v: Vector3<f64>) -> Option<Vector3<f64>> {
    let n = v.norm();
    (n > 0.0 && n.is_finite()).then(|| v / n)
}

/// A rotation whose column `a` is along `p` and whose column `b` is the part of `q`
/// perpendicular to `p`; the third column completes a right-handed frame.
///
/// # Errors
/// [`FrameError::Coincident`] when `p` is zero; [`FrameError::Collinear`] when `q` is parallel
/// to `p` (sine of their angle below [`COLLINEAR_SIN`]).
///
/// # Panics
/// When `a == b` (a programming error: [`FrameDefinition::resolve`] refuses such a definition).
pub fn axes_from(
    a: Axis,
    p: Vector3<f64>,
    b: Axis,
    q: Vector3<f64>,
) -> Result<Matrix3<f64>, FrameError> {
    let kernel = |p, q| match (a.index(), b.index()) {
        (0, 1) => bulk::kernel::<0, 1>(p, q),
        (0, 2) => bulk::kernel::<0, 2>(p, q),
        (1, 0) => bulk::kernel::<1, 0>(p, q),
        (1, 2) => bulk::kernel::<1, 2>(p, q),
        (2, 0) => bulk::kernel::<2, 0>(p, q),
        (2, 1) => bulk::kernel::<2, 1>(p, q),
        _ => unreachable!("axes_from: two distinct axes (checked by FrameDefinition::resolve)"),
    };
    let (p, q) = ([p.x, p.y, p.z], [q.x, q.y, q.z]);
    let (mut m, mut status) = kernel(p, q);
    if status != 0 {
        // Lengths far from 1 (beyond about 1e±50) leave the kernel's range: again at unit
        // scale, by a power of two (exact: the same directions). Only for frames that failed.
        let largest = p.iter().chain(&q).fold(0.0_f64, |m, v| m.max(v.abs()));
        if largest > 0.0 && largest.is_finite() {
            let s = 2f64.powi((-largest.log2().floor()).clamp(-1000.0, 1000.0) as i32);
            (m, status) = kernel(p.map(|v| v * s), q.map(|v| v * s));
        }
    }
    if status & bulk::COINCIDENT != 0 {
        Err(FrameError::Coincident)
    } else if status & bulk::COLLINEAR != 0 {
        Err(FrameError::Collinear)
    } else {
        Ok(Matrix3::from_row_slice(&m))
    }
}

/// Söderkvist & Wedin (1993): the rotation and translation that best map the cluster's
/// segment-frame positions onto the measured ones, using the markers present in this frame.
fn fit_cluster(frame: &[f64], markers: &[(usize, Vector3<f64>)]) -> Result<Pose, FrameError> {
    let mut first_missing = None;
    let mut present: [(Vector3<f64>, Vector3<f64>); 64] =
        [(Vector3::zeros(), Vector3::zeros()); 64];
    let mut n = 0;
    for &(i, local) in markers.iter().take(64) {
        match marker(frame, i) {
            Ok(m) => {
                present[n] = (local, m);
                n += 1;
            }
            Err(e) => {
                first_missing.get_or_insert(e);
            }
        }
    }
    if n < 3 {
        return Err(first_missing.unwrap_or(FrameError::Collinear));
    }
    let pts = &present[..n];
    let (lc, mc) = pts
        .iter()
        .fold((Vector3::zeros(), Vector3::zeros()), |(a, b), (l, m)| {
            (a + l, b + m)
        });
    let (lc, mc) = (lc / n as f64, mc / n as f64);
    let mut h = Matrix3::zeros();
    for (l, m) in pts {
        h += (m - mc) * (l - lc).transpose();
    }
    let svd = h.svd(true, true);
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        return Err(FrameError::Collinear);
    };
    let sv = svd.singular_values;
    let (k_min, _) = sv.argmin();
    let (s_max, s_min) = (sv.max(), sv.min());
    let s_mid = sv.sum() - s_max - s_min;
    if s_mid.partial_cmp(&(COLLINEAR_SIN * s_max)) != Some(std::cmp::Ordering::Greater) {
        return Err(if s_max > 0.0 {
            FrameError::Collinear
        } else {
            FrameError::Coincident
        });
    }
    // The reflection fix belongs on the smallest singular value's direction.
    let mut diag = Vector3::new(1.0, 1.0, 1.0);
    diag[k_min] = (u * v_t).determinant().signum();
    let rotation = u * Matrix3::from_diagonal(&diag) * v_t;
    Ok(Pose {
        rotation,
        origin: mc - rotation * lc,
    })
}
