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
    sequence: crate::euler::Sequence,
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
        let tracker = Tracker::new(j.sequence, *dofs)
            .map_err(|source| AnalysisError::Dofs {
                joint: id.clone(),
                source,
            })?
            .with_negative_middle(j.signs[1] == crate::model::Sign::Minus);
        let proximal = if j.proximal == LAB {
            None
        } else {
            Some(slot(&j.proximal, id)?)
        };
        let distal = slot(&j.distal, id)?;
        planned.push(PlannedJoint {
            sequence: j.sequence,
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
    let mut work = Work::new(resolved.len());
    let mut start = range.start;
    while start < range.end {
        let end = (start + CHUNK).min(range.end);
        work.build_segments(trial, &resolved, start..end);
        let row0 = table.flags.len() / planned.len();
        let rows = row0 + (end - start);
        table.angles.resize(3 * rows * planned.len(), f64::NAN);
        table.flags.resize(rows * planned.len(), Flags::NONE);
        let joints = planned.len();
        for (jn, pj) in planned.iter_mut().enumerate() {
            work.joint(pj, end - start, &mut table, |t| (row0 + t) * joints + jn);
        }
        start = end;
    }
    Ok(table)
}

/// Buffers of one chunk, allocated once per analysis: segment rotations and joint rotations in
/// structure-of-arrays layout (`[element][frame]`), so the per-element loops vectorise.
struct Work {
    /// Per segment: 9 elements × CHUNK frames, row-major elements.
    segments: Vec<Vec<f64>>,
    /// Per segment and frame: why the frame could not be built.
    errors: Vec<Vec<Option<FrameError>>>,
    /// The joint rotation `B`, 9 × CHUNK.
    b: Vec<f64>,
    /// Principal angles, 3 × CHUNK.
    angles: Vec<f64>,
    lock: Vec<bool>,
}

impl Work {
    fn new(segments: usize) -> Self {
        Self {
            segments: vec![vec![0.0; 9 * CHUNK]; segments],
            errors: vec![vec![None; CHUNK]; segments],
            b: vec![0.0; 9 * CHUNK],
            angles: vec![0.0; 3 * CHUNK],
            lock: vec![false; CHUNK],
        }
    }

    fn build_segments(&mut self, trial: &Trial, resolved: &[ResolvedFrame], frames: Range<usize>) {
        for (s, r) in resolved.iter().enumerate() {
            let (rot, err) = (&mut self.segments[s], &mut self.errors[s]);
            for (k, f) in frames.clone().enumerate() {
                match r.build(trial.frame(f)) {
                    Ok(p) => {
                        for e in 0..9 {
                            rot[e * CHUNK + k] = p.rotation[(e / 3, e % 3)];
                        }
                        err[k] = None;
                    }
                    Err(e) => err[k] = Some(e),
                }
            }
        }
    }

    /// One joint over the chunk's `n` frames: `B = Pᵀ·D` for every frame, the principal
    /// solutions in bulk, then the sequential continuity choice.
    /// `slot(t)` is the index in the table's frame-major (frame, joint) order of chunk frame `t`.
    fn joint(
        &mut self,
        pj: &mut PlannedJoint,
        n: usize,
        table: &mut AngleTable,
        slot: impl Fn(usize) -> usize,
    ) {
        let d = &self.segments[pj.distal];
        match pj.proximal {
            Some(p) => {
                let p = &self.segments[p];
                for r in 0..3 {
                    for c in 0..3 {
                        let out = &mut self.b[(3 * r + c) * CHUNK..][..n];
                        let (p0, p1, p2) = (
                            &p[r * CHUNK..][..n],
                            &p[(3 + r) * CHUNK..][..n],
                            &p[(6 + r) * CHUNK..][..n],
                        );
                        let (d0, d1, d2) = (
                            &d[c * CHUNK..][..n],
                            &d[(3 + c) * CHUNK..][..n],
                            &d[(6 + c) * CHUNK..][..n],
                        );
                        for t in 0..n {
                            out[t] = p0[t] * d0[t] + p1[t] * d1[t] + p2[t] * d2[t];
                        }
                    }
                }
            }
            None => self.b[..9 * CHUNK].copy_from_slice(&d[..9 * CHUNK]),
        }
        let full = pj.tracker.is_full();
        if full {
            let m: [&[f64]; 9] = std::array::from_fn(|e| &self.b[e * CHUNK..][..n]);
            let (phi, rest) = self.angles.split_at_mut(CHUNK);
            let (theta, psi) = rest.split_at_mut(CHUNK);
            pj.sequence
                .first_solutions(m, [phi, theta, psi], &mut self.lock[..n]);
        }
        for t in 0..n {
            let failed = pj
                .proximal
                .and_then(|p| self.errors[p][t])
                .or(self.errors[pj.distal][t]);
            let at = slot(t);
            if let Some(e) = failed {
                pj.tracker.gap();
                table.angles[3 * at..3 * at + 3].fill(f64::NAN);
                table.flags[at] = flag_of(e);
                continue;
            }
            let r = Matrix3::from_fn(|row, col| self.b[(3 * row + col) * CHUNK + t]);
            let tr = if full {
                let first = [
                    self.angles[t],
                    self.angles[CHUNK + t],
                    self.angles[2 * CHUNK + t],
                ];
                pj.tracker.choose(first, self.lock[t], &r)
            } else {
                pj.tracker.next(&r)
            };
            let a = tr.angles.to_array();
            for ((out, a), sign) in table.angles[3 * at..3 * at + 3]
                .iter_mut()
                .zip(a)
                .zip(pj.signs)
            {
                *out = a * sign;
            }
            let mut fl = Flags::NONE;
            if tr.gimbal_lock {
                fl = fl.with(Flags::GIMBAL_LOCK);
            }
            if tr.near_lock {
                fl = fl.with(Flags::NEAR_GIMBAL_LOCK);
            }
            table.flags[at] = fl;
        }
    }
}

fn flag_of(e: FrameError) -> Flags {
    match e {
        FrameError::MissingMarker { .. } => Flags::MISSING_MARKER,
        FrameError::Coincident => Flags::COINCIDENT,
        FrameError::Collinear => Flags::COLLINEAR,
    }
}
