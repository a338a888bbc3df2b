//! Forward kinematics of the whole body (thesis eq. 4.1–4.9, Fig. 4.3): joint angles to
//! segment poses to marker positions.
//!
//! The thesis rotates the most distal segment first and works proximally (eq. 4.1–4.9); the
//! same products are computed here proximal-first, which is equivalent and needs one pose per
//! segment: `lab_from_distal = lab_from_proximal · B(angles)`, the joint centre moves with the
//! proximal segment, and the distal origin sits at a fixed offset from the centre in the distal
//! frame. `B` is the joint's sequence matrix — the reduced product of its selected rotations
//! where a joint has fewer than three (thesis Appendix A) — of the *actual* angles, i.e. the
//! reported angles times the joint's signs, so that the core reports back what went in.

use crate::motion::Motion;
use crate::skeleton::Skeleton;
use nalgebra::{Matrix3, Vector3};
use um2as_core::model::BodyModel;
use um2as_core::trial::{Trial, TrialError};
use um2as_core::units::LengthUnit;

/// Why markers could not be generated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GenerateError {
    /// The motion names a joint the model does not have.
    #[error("the model has no joint '{0}'")]
    UnknownJoint(String),
    /// The skeleton has no geometry for a model joint.
    #[error("no geometry for joint '{0}'")]
    NoGeometry(String),
    /// A joint's proximal segment is never posed (not reachable from the root).
    #[error("segment '{0}' is not reachable from the root")]
    Unreachable(String),
    /// A marker of the model is carried by no segment of the skeleton.
    #[error("no segment carries marker '{0}'")]
    UnplacedMarker(String),
    /// The markers do not make a trial.
    #[error("{0}")]
    Trial(#[from] TrialError),
}

/// Segment poses of one frame, in model segment order: `(lab_from_segment rotation, origin)`.
pub type Poses = Vec<Option<(Matrix3<f64>, Vector3<f64>)>>;

/// Poses every segment in one frame.
///
/// # Errors
/// [`GenerateError`] when the model, the skeleton and the motion do not fit together.
pub fn pose_frame(
    model: &BodyModel,
    skeleton: &Skeleton,
    motion: &Motion,
    frame: usize,
) -> Result<Poses, GenerateError> {
    let mut poses: Poses = vec![None; model.segments.len()];
    let root = model
        .segment_index(&skeleton.root)
        .ok_or_else(|| GenerateError::Unreachable(skeleton.root.clone()))?;
    let root_origin = match &motion.root_path {
        Some(p) => skeleton.root_origin + Vector3::from(p[frame.min(p.len().saturating_sub(1))]),
        None => skeleton.root_origin,
    };
    poses[root] = Some((Matrix3::identity(), root_origin));
    let mut pending: Vec<&um2as_core::model::Joint> = model.joints.iter().collect();
    while !pending.is_empty() {
        let before = pending.len();
        let mut rest = Vec::new();
        for j in pending {
            let (Some(p), Some(d)) = (
                model.segment_index(&j.proximal),
                model.segment_index(&j.distal),
            ) else {
                return Err(GenerateError::Unreachable(j.proximal.clone()));
            };
            let Some((rp, op)) = poses[p] else {
                rest.push(j);
                continue;
            };
            let g = skeleton
                .joints
                .iter()
                .find(|g| g.joint == j.id)
                .ok_or_else(|| GenerateError::NoGeometry(j.id.clone()))?;
            let reported = motion
                .column(&j.id)
                .map_or([0.0; 3], |c| motion.get(frame, c));
            let actual = [0, 1, 2].map(|n| reported[n] * j.signs[n].factor());
            let b = j.dofs.matrix(j.sequence, actual);
            let rd = rp * b;
            let centre = op + rp * g.centre_in_proximal;
            poses[d] = Some((rd, centre + rd * g.distal_origin_from_centre));
        }
        if rest.len() == before {
            return Err(GenerateError::Unreachable(rest[0].proximal.clone()));
        }
        pending = rest;
    }
    Ok(poses)
}

/// Generates the model's markers for every frame of `motion`, in millimetres, columns in the
/// model's digitising order ([`BodyModel::marker_labels`]).
///
/// ```
/// use um2as_genmark::{kinematics::generate, motion::Motion, skeleton};
/// let model = um2as_core::model::builtin::thesis();
/// let sk = skeleton::thesis(&skeleton::Anthropometry::from_height(1.75));
/// let still = Motion { joints: vec![], rate_hz: 50.0, angles: vec![], root_path: None };
/// assert!(generate(&model, &sk, &still).unwrap().frames() == 0);
/// ```
///
/// # Errors
/// [`GenerateError`] when the model, the skeleton and the motion do not fit together.
pub fn generate(
    model: &BodyModel,
    skeleton: &Skeleton,
    motion: &Motion,
) -> Result<Trial, GenerateError> {
    for id in &motion.joints {
        if model.joint(id).is_none() {
            return Err(GenerateError::UnknownJoint(id.clone()));
        }
    }
    let labels = model.marker_labels();
    let mut carriers = Vec::with_capacity(labels.len());
    for l in &labels {
        let found = skeleton.segments.iter().find_map(|s| {
            let seg = model.segment_index(&s.segment)?;
            s.markers
                .iter()
                .find(|(n, _)| n == l)
                .map(|(_, p)| (seg, *p))
        });
        carriers.push(found.ok_or_else(|| GenerateError::UnplacedMarker(l.clone()))?);
    }
    let frames = motion.frames();
    let mut xyz = Vec::with_capacity(frames * labels.len() * 3);
    for f in 0..frames {
        let poses = pose_frame(model, skeleton, motion, f)?;
        for (seg, local) in &carriers {
            let (r, o) = poses[*seg]
                .ok_or_else(|| GenerateError::Unreachable(model.segments[*seg].id.clone()))?;
            xyz.extend_from_slice((o + r * local).as_slice());
        }
    }
    Ok(Trial::new(
        labels,
        motion.rate_hz,
        LengthUnit::Millimetre,
        xyz,
    )?)
}
