//! Body models as data: segments (each with its [`FrameDefinition`]) and joints (proximal,
//! distal, sequence, rotations, signs). One generic analysis handles every model.
//!
//! Built-in models are in [`builtin`]; a lab's own marker set is the same structure read from
//! TOML ([`BodyModel::from_toml`]).

pub mod builtin;

use crate::dofs::{Dofs, DofsError};
use crate::euler::Sequence;
use crate::frame::FrameDefinition;
use serde::{Deserialize, Serialize};

/// The id a joint uses as `proximal` to measure a segment relative to the lab frame.
pub const LAB: &str = "lab";

/// A body model: which segments exist, how their frames are built, which joints join them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyModel {
    /// Short name, e.g. `"thesis"`.
    pub name: String,
    /// One line saying what the model is.
    #[serde(default)]
    pub description: String,
    /// The segments, in digitising order.
    pub segments: Vec<Segment>,
    /// The joints, in the thesis's order (proximal to distal).
    pub joints: Vec<Joint>,
}

/// A rigid segment and how its frame is built.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// Identifier used by joints, e.g. `"thigh"`.
    pub id: String,
    /// Display name, e.g. `"Thigh"`.
    #[serde(default)]
    pub name: String,
    /// How the segment frame is built from markers.
    pub frame: FrameDefinition,
}

/// The sign applied to a reported angle: `Minus` mirrors it (used for the left side, so that
/// the same anatomical motion has the same sign on both sides).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum Sign {
    /// Reported as computed.
    #[default]
    #[serde(rename = "+")]
    Plus,
    /// Reported with the opposite sign.
    #[serde(rename = "-")]
    Minus,
}

impl Sign {
    /// `1.0` or `-1.0`.
    pub const fn factor(self) -> f64 {
        match self {
            Self::Plus => 1.0,
            Self::Minus => -1.0,
        }
    }
}

/// A joint: the rotation of `distal` relative to `proximal`, `B = A_proximal⁻¹ · A_distal`
/// (eq. 3.21), decomposed in `sequence`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    /// Identifier used in files and on the command line, e.g. `"knee"`, `"left_hip"`.
    pub id: String,
    /// Display name, e.g. `"Knee"`.
    #[serde(default)]
    pub name: String,
    /// The thesis's column title in the angle file (Fig. 3.9), e.g. `"LumSac"`.
    #[serde(default)]
    pub short: String,
    /// Proximal segment id, or [`LAB`].
    pub proximal: String,
    /// Distal segment id.
    pub distal: String,
    /// The rotation sequence.
    #[serde(default)]
    pub sequence: Sequence,
    /// The rotations computed by default.
    #[serde(default)]
    pub dofs: Dofs,
    /// Sign of each reported angle (φ, θ, ψ).
    #[serde(default)]
    pub signs: [Sign; 3],
    /// Anatomical meaning of positive φ, θ, ψ, e.g. `"flexion"`.
    #[serde(default)]
    pub motions: [String; 3],
}

/// Why a model is not usable.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// Two segments or two joints share an id.
    #[error("id '{0}' is used twice")]
    DuplicateId(String),
    /// A joint names a segment that does not exist.
    #[error("joint '{joint}' names segment '{segment}', which the model does not have")]
    UnknownSegment {
        /// The joint.
        joint: String,
        /// The missing segment id.
        segment: String,
    },
    /// A joint's default rotations cannot be computed for its sequence.
    #[error("joint '{joint}': {source}")]
    Dofs {
        /// The joint.
        joint: String,
        /// Why.
        source: DofsError,
    },
    /// The TOML text is not a model.
    #[error("marker-set file: {0}")]
    Toml(String),
}

impl BodyModel {
    /// Checks ids and references.
    ///
    /// # Errors
    /// [`ModelError`] for duplicate ids, unknown segments, or impossible default rotations.
    pub fn validate(&self) -> Result<(), ModelError> {
        let mut seen: Vec<&str> = Vec::new();
        for id in self
            .segments
            .iter()
            .map(|s| &s.id)
            .chain(self.joints.iter().map(|j| &j.id))
        {
            if seen.contains(&id.as_str()) {
                return Err(ModelError::DuplicateId(id.clone()));
            }
            seen.push(id);
        }
        for j in &self.joints {
            for seg in [&j.proximal, &j.distal] {
                if !(seg == LAB && seg == &j.proximal) && self.segment(seg).is_none() {
                    return Err(ModelError::UnknownSegment {
                        joint: j.id.clone(),
                        segment: seg.clone(),
                    });
                }
            }
            j.dofs
                .validate(j.sequence)
                .map_err(|source| ModelError::Dofs {
                    joint: j.id.clone(),
                    source,
                })?;
        }
        Ok(())
    }

    /// Parses and validates a model from TOML (see the README's "Marker sets" for the format).
    ///
    /// # Errors
    /// [`ModelError::Toml`] with the parser's line and column, or a validation error.
    pub fn from_toml(text: &str) -> Result<Self, ModelError> {
        let model: Self = toml::from_str(text).map_err(|e| ModelError::Toml(e.to_string()))?;
        model.validate()?;
        Ok(model)
    }

    /// The model as TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_default()
    }

    /// The segment with this id.
    pub fn segment(&self, id: &str) -> Option<&Segment> {
        self.segments.iter().find(|s| s.id == id)
    }

    /// Index of the segment with this id.
    pub fn segment_index(&self, id: &str) -> Option<usize> {
        self.segments.iter().position(|s| s.id == id)
    }

    /// The joint with this id.
    pub fn joint(&self, id: &str) -> Option<&Joint> {
        self.joints.iter().find(|j| j.id == id)
    }

    /// Every marker label the model uses, in digitising order (segment order, then order of use
    /// inside each frame definition).
    pub fn marker_labels(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for s in &self.segments {
            for l in s.frame.labels() {
                if !out.iter().any(|o| o == l) {
                    out.push(l.to_owned());
                }
            }
        }
        out
    }
}
