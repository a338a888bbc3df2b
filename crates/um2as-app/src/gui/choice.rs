//! The joints, rotations and frames chosen for the next Calculate (the thesis's joint dialogs
//! and "Choose Frames", as one table over the model's joints).

use std::ops::Range;
use um2as_core::analysis::Selection;
use um2as_core::dofs::Dofs;
use um2as_core::model::BodyModel;

/// One joint of the model: chosen or not, and which rotations.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct JointPick {
    /// Joint id.
    pub id: String,
    /// Computed at the next Calculate.
    pub on: bool,
    /// Its rotations to compute.
    pub dofs: Dofs,
}

/// The choice for every joint of a model, and the frame range.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct JointChoice {
    /// One per joint of the model, in model order.
    pub joints: Vec<JointPick>,
    /// Frames to analyse (0-based indices); `None` for all.
    pub frames: Option<Range<usize>>,
}

impl JointChoice {
    /// Every joint of `model` with its default rotations, every frame.
    pub fn all(model: &BodyModel) -> Self {
        let joints = model
            .joints
            .iter()
            .map(|j| JointPick {
                id: j.id.clone(),
                on: true,
                dofs: j.dofs,
            })
            .collect();
        Self {
            joints,
            frames: None,
        }
    }

    /// The chosen joints, as the core's [`Selection`].
    pub fn selection(&self) -> Selection {
        let joints = self
            .joints
            .iter()
            .filter(|p| p.on)
            .map(|p| (p.id.clone(), p.dofs))
            .collect();
        Selection {
            joints,
            frames: self.frames.clone(),
        }
    }

    /// The chosen joints.
    pub fn chosen(&self) -> impl Iterator<Item = &JointPick> {
        self.joints.iter().filter(|p| p.on)
    }
}
