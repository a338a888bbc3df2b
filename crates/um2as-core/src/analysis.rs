//! The one analysis entry point: a trial, a model and a selection give an angle table.

use crate::angle_table::{AngleColumn, AngleTable, Flags};
use crate::continuity::Tracker;
use crate::dofs::{Dofs, DofsError};
use crate::frame::{DefinitionError, FrameError, ResolvedFrame};
use crate::model::{BodyModel, LAB};
use crate::trial::Trial;
use nalgebra::Matrix3;
use std::ops::Range;

/// Which joints, which of their rotations, and which frames to analyse.
#[derive(Clone, Debug, PartialEq)]
pub struct Selection {
    /// Joint ids with the rotations to compute, in output order.
    pub joints: Vec<(String, Dofs)>,
    /// Frames (0-based indices into the trial); `None` for all.
    pub frames: Option<Range<usize>>,
}

impl Selection {
    /// Every joint of the model with its default rotations, every frame.
    pub fn all(model: &BodyModel) -> Self {
        Self {
            joints: model
                .joints
                .iter()
                .map(|j| (j.id.clone(), j.dofs))
                .collect(),
            frames: None,
        }
    }

    /// Only these joints (by id), with their default rotations, every frame.
    pub fn joints(model: &BodyModel, ids: &[&str]) -> Self {
        let joints = model
            .joints
            .iter()
            .filter(|j| ids.contains(&j.id.as_str()))
            .map(|j| (j.id.clone(), j.dofs))
            .collect();
        Self {
            joints,
            frames: None,
        }
    }
}

/// Why an analysis could not run. Per-frame problems (missing markers, collinear markers) are
/// not errors: they are NaN angles with [`Flags`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The selection names a joint the model does not have.
    #[error("the model has no joint '{0}'")]
    UnknownJoint(String),
    /// A segment's frame definition does not fit the trial (e.g. a marker label is absent).
    #[error("segment '{segment}': {source}")]
    Definition {
        /// Segment id.
        segment: String,
        /// Why.
        source: DefinitionError,
    },
    /// A joint's selected rotations cannot be computed.
    #[error("joint '{joint}': {source}")]
    Dofs {
        /// Joint id.
        joint: String,
        /// Why.
        source: DofsError,
    },
    /// A joint names a segment that the model does not have.
    #[error("joint '{joint}' names unknown segment '{segment}'")]
    UnknownSegment {
        /// Joint id.
        joint: String,
        /// Segment id.
        segment: String,
    },
    /// The frame range is empty or past the trial's end.
    #[error("frame range {start}..{end} is not inside the trial's {frames} frames")]
    BadRange {
        /// Start of the range.
        start: usize,
        /// End of the range.
        end: usize,
        /// Frames in the trial.
        frames: usize,
    },
    /// Nothing is selected.
    #[error("no joint is selected")]
    NothingSelected,
}

struct PlannedJoint {
    proximal: Option<usize>,
    distal: usize,
    tracker: Tracker,
    signs: [f64; 3],
}

/// Frames built per pass; the buffers are allocated once per analysis, never per frame.
const CHUNK: usize = 512;

/// Computes the selected joint angles of a trial (eq. 3.21 and §3.4).
///
/// For every frame, each segment's pose is built from its markers, each joint's relative
/// rotation `B = A_proximal⁻¹·A_distal` is decomposed in its sequence, and the angle set that
/// keeps the series continuous is kept. A joint whose segments cannot be built in a frame gets
/// NaN angles and a flag in that frame.
///
/// ```
/// use um2as_core::analysis::{analyse, Selection};
/// use um2as_core::model::builtin;
/// use um2as_core::{trial::Trial, units::LengthUnit};
/// // A thorax and a head, each a 3-marker unit; the head flexed by 30° about z.
/// let model = builtin::thesis();
/// let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
/// let mut labels = Vec::new();
/// let mut xyz = Vec::new();
/// for (seg, rot) in [("head", [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]), ("thorax", [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])] {
///     for (m, local) in [("front", [50.0, 0.0, 0.0]), ("back", [-50.0, 0.0, 0.0]), ("y", [0.0, 80.0, 0.0])] {
///         labels.push(format!("{seg}_{m}"));
///         for r in rot { xyz.push(r[0] * local[0] + r[1] * local[1] + r[2] * local[2]); }
///     }
/// }
/// let trial = Trial::new(labels, 100.0, LengthUnit::Millimetre, xyz).unwrap();
/// let table = analyse(&trial, &model, &Selection::joints(&model, &["c7_t1"])).unwrap();
/// let phi = table.angles(0, 0).to_degrees()[0];
/// assert!((phi - 30.0).abs() < 1e-12);
/// ```
///
/// # Errors
/// [`AnalysisError`] when the selection or the model does not fit the trial.
pub fn analyse(
    trial: &Trial,
    model: &BodyModel,
    selection: &Selection,
) -> Result<AngleTable, AnalysisError> {
    if selection.joints.is_empty() {
        return Err(AnalysisError::NothingSelected);
    }
    let range = selection.frames.clone().unwrap_or(0..trial.frames());
    if range.start >= range.end || range.end > trial.frames() {
        return Err(AnalysisError::BadRange {
            start: range.start,
            end: range.end,
            frames: trial.frames(),
        });
    }
    let mut used: Vec<usize> = Vec::new();
    let mut resolved: Vec<ResolvedFrame> = Vec::new();
    let mut slot = |seg_id: &str, joint: &str| -> Result<usize, AnalysisError> {
        let si = model
            .segment_index(seg_id)
            .ok_or_else(|| AnalysisError::UnknownSegment {
                joint: joint.to_owned(),
                segment: seg_id.to_owned(),
            })?;
        if let Some(k) = used.iter().position(|u| *u == si) {
            return Ok(k);
        }
        let seg = &model.segments[si];
        let r = seg.frame.resolve(|l| trial.index_of(l)).map_err(|source| {
            AnalysisError::Definition {
                segment: seg.id.clone(),
                source,
            }
        })?;
        used.push(si);
        resolved.push(r);
        Ok(used.len() - 1)
    };
    let mut planned = Vec::new();
    let mut columns = Vec::new();
    for (id, dofs) in &selection.joints {
        let j = model
            .joint(id)
            .ok_or_else(|| AnalysisError::UnknownJoint(id.clone()))?;
        let tracker = Tracker::new(j.sequence, *dofs).map_err(|source| AnalysisError::Dofs {
            joint: id.clone(),
            source,
        })?;
        let proximal = if j.proximal == LAB {
            None
        } else {
            Some(slot(&j.proximal, id)?)
        };
        let distal = slot(&j.distal, id)?;
        planned.push(PlannedJoint {
            proximal,
            distal,
            tracker,
            signs: j.signs.map(|s| s.factor()),
        });
        columns.push(AngleColumn {
            id: j.id.clone(),
            name: j.name.clone(),
            short: j.short.clone(),
            sequence: j.sequence,
            dofs: *dofs,
            motions: j.motions.clone(),
        });
    }
    let mut table = AngleTable::with_capacity(columns, range.start, trial.rate_hz(), range.len());
    let nseg = resolved.len();
    let mut poses: Vec<Result<Matrix3<f64>, FrameError>> =
        vec![Ok(Matrix3::identity()); nseg * CHUNK];
    let mut start = range.start;
    while start < range.end {
        let end = (start + CHUNK).min(range.end);
        for (k, f) in (start..end).enumerate() {
            let frame = trial.frame(f);
            for (s, r) in resolved.iter().enumerate() {
                poses[k * nseg + s] = r.build(frame).map(|p| p.rotation);
            }
        }
        for k in 0..end - start {
            for pj in &mut planned {
                let p = match pj.proximal {
                    Some(i) => poses[k * nseg + i],
                    None => Ok(Matrix3::identity()),
                };
                let d = poses[k * nseg + pj.distal];
                match (p, d) {
                    (Ok(p), Ok(d)) => {
                        let t = pj.tracker.next(&(p.transpose() * d));
                        let a = t.angles.to_array();
                        table.angles.extend((0..3).map(|n| a[n] * pj.signs[n]));
                        let mut fl = Flags::NONE;
                        if t.gimbal_lock {
                            fl = fl.with(Flags::GIMBAL_LOCK);
                        }
                        if t.near_lock {
                            fl = fl.with(Flags::NEAR_GIMBAL_LOCK);
                        }
                        table.flags.push(fl);
                    }
                    (Err(e), _) | (_, Err(e)) => {
                        pj.tracker.gap();
                        table.angles.extend([f64::NAN; 3]);
                        table.flags.push(flag_of(e));
                    }
                }
            }
        }
        start = end;
    }
    Ok(table)
}

fn flag_of(e: FrameError) -> Flags {
    match e {
        FrameError::MissingMarker { .. } => Flags::MISSING_MARKER,
        FrameError::Coincident => Flags::COINCIDENT,
        FrameError::Collinear => Flags::COLLINEAR,
    }
}
