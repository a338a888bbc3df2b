//! Which of a joint's three rotations are computed (Appendix A of the thesis: 1, 2 or 3 DOF).
//!
//! With fewer than three rotations the joint is modelled by the *reduced* product of the
//! selected rotations, in sequence order, with the same right-handed sign convention as the
//! full product (eq. 2.12–2.14; the thesis prints eq. A.2, A.5 and A.6 with the y-rotation's
//! sign flipped, which would give ψ of a reduced joint the opposite sign — not done here).

use crate::euler::{Axis, Sequence, angle_about};
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

/// A selection of the first, second and third rotation of a sequence.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Dofs {
    /// Compute the first rotation (φ).
    pub phi: bool,
    /// Compute the second rotation (θ).
    pub theta: bool,
    /// Compute the third rotation (ψ).
    pub psi: bool,
}

impl Default for Dofs {
    fn default() -> Self {
        Self::ALL
    }
}

/// Why a [`Dofs`] selection cannot be computed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DofsError {
    /// No rotation is selected.
    #[error("no rotation selected")]
    Empty,
    /// The first and third rotations of a proper Euler sequence share an axis: alone, they are
    /// one rotation and cannot be told apart.
    #[error("the first and third rotations of {0} share one axis and cannot be told apart")]
    SameAxis(String),
}

impl Dofs {
    /// All three rotations.
    pub const ALL: Self = Self {
        phi: true,
        theta: true,
        psi: true,
    };

    /// The selection as an array `[phi, theta, psi]`.
    pub const fn to_array(self) -> [bool; 3] {
        [self.phi, self.theta, self.psi]
    }

    /// From an array `[phi, theta, psi]`.
    pub const fn from_array(a: [bool; 3]) -> Self {
        Self {
            phi: a[0],
            theta: a[1],
            psi: a[2],
        }
    }

    /// Number of selected rotations.
    pub fn count(self) -> usize {
        self.to_array().iter().filter(|b| **b).count()
    }

    /// Checks that the selection can be computed for `sequence`.
    ///
    /// # Errors
    /// [`DofsError::Empty`] for no rotation; [`DofsError::SameAxis`] for the first and third
    /// rotations alone of a proper Euler sequence.
    pub fn validate(self, sequence: Sequence) -> Result<(), DofsError> {
        match self.to_array() {
            [false, false, false] => Err(DofsError::Empty),
            [true, false, true] if sequence.is_proper_euler() => {
                Err(DofsError::SameAxis(sequence.name()))
            }
            _ => Ok(()),
        }
    }

    /// The rotation of the reduced model: the product of the selected rotations, in sequence
    /// order; unselected angles are ignored (taken as zero).
    pub fn matrix(self, sequence: Sequence, angles: [f64; 3]) -> Matrix3<f64> {
        let axes = sequence.axes();
        let mut m = Matrix3::identity();
        for (n, on) in self.to_array().into_iter().enumerate() {
            if on {
                m *= crate::euler::rotation_about(axes[n], angles[n]);
            }
        }
        m
    }

    /// Angles of a reduced (1- or 2-rotation) selection from a measured rotation, in
    /// `(-π, π]`; unselected angles are NaN. Exact when `r` is a product of the selected
    /// rotations. The selection must be valid and have fewer than three rotations.
    pub(crate) fn reduced_angles(self, sequence: Sequence, r: &Matrix3<f64>) -> [f64; 3] {
        let axes = sequence.axes();
        let on = self.to_array();
        let mut out = [f64::NAN; 3];
        match on {
            [true, false, false] | [false, true, false] | [false, false, true] => {
                let n = on.iter().position(|b| *b).unwrap_or(0);
                out[n] = angle_about(r, axes[n]);
            }
            [false, true, true] | [true, false, true] | [true, true, false] => {
                let n1 = on.iter().position(|b| *b).unwrap_or(0);
                let n2 = on.iter().rposition(|b| *b).unwrap_or(2);
                let (first, second) = two_axis_angles(axes[n1], axes[n2], r);
                out[n1] = first;
                out[n2] = second;
            }
            _ => {}
        }
        out
    }
}

/// Angles `(α, β)` of `r = R_p(α)·R_q(β)` for two different axes, each read from the column or
/// row that the other rotation leaves alone.
fn two_axis_angles(p: Axis, q: Axis, r: &Matrix3<f64>) -> (f64, f64) {
    let (pi, qi) = (p.index(), q.index());
    let ri = 3 - pi - qi;
    let s = if qi == (pi + 1) % 3 { 1.0 } else { -1.0 };
    let alpha = (s * r[(ri, qi)]).atan2(r[(qi, qi)]);
    let beta = (s * r[(pi, ri)]).atan2(r[(pi, pi)]);
    (alpha, beta)
}
