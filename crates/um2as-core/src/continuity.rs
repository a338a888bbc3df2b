//! Choosing, frame by frame, the angle set that keeps each series continuous (thesis §3.4),
//! exact at gimbal lock.
//!
//! Every rotation has two angle sets (and each angle is defined modulo 2π). The [`Tracker`]
//! keeps the set nearest the previous frame, and shifts each angle by whole turns to the value
//! nearest the previous one, so θ may run past ±90° and φ, ψ past ±180° without jumps.
//!
//! At gimbal lock only the sum (or difference) of the first and third angles is defined. The
//! thesis extrapolated both linearly (eq. 3.23), which need not reproduce the measured
//! rotation. Here the first and third angles are split so that they are as close as possible to
//! their linear extrapolation *and* reproduce the rotation exactly, and the frame is flagged.

use crate::dofs::Dofs;
use crate::euler::{EulerAngles, Sequence, wrap};
use nalgebra::Matrix3;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

mod run;
pub(crate) use run::{GIMBAL_LOCK, NEAR_LOCK, Run, prepass};

/// Frames closer than this to gimbal lock are flagged as [`Tracked::near_lock`]: there, an
/// error of δ in the rotation becomes an error of about δ / sin(5°) ≈ 11·δ in φ and ψ.
pub const NEAR_LOCK_RAD: f64 = 5.0 * PI / 180.0;

/// One frame's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tracked {
    /// The chosen angles (radians); unselected rotations are NaN.
    pub angles: EulerAngles,
    /// The rotation was at gimbal lock; φ and ψ were split for continuity.
    pub gimbal_lock: bool,
    /// The middle angle is within [`NEAR_LOCK_RAD`] of gimbal lock.
    pub near_lock: bool,
}

/// Follows one joint's angles through a series of rotations.
#[derive(Clone, Debug)]
pub struct Tracker {
    sequence: Sequence,
    dofs: Dofs,
    middle_negative: bool,
    prev: Option<[f64; 3]>,
    prev2: Option<[f64; 3]>,
}

impl Tracker {
    /// A tracker for `sequence` computing the rotations in `dofs`.
    ///
    /// # Errors
    /// When `dofs` cannot be computed for `sequence` (see [`Dofs::validate`]).
    pub fn new(sequence: Sequence, dofs: Dofs) -> Result<Self, crate::dofs::DofsError> {
        dofs.validate(sequence)?;
        Ok(Self {
            sequence,
            dofs,
            middle_negative: false,
            prev: None,
            prev2: None,
        })
    }

    /// Makes the *reported* middle angle, rather than the computed one, start in the principal
    /// range: for a joint whose middle angle is reported with a minus sign (the ISB shoulder's
    /// elevation, a negative rotation about x), a proper Euler sequence then starts from the
    /// solution with θ ≤ 0, so that the reported θ ≥ 0.
    pub fn with_negative_middle(mut self, negative: bool) -> Self {
        self.middle_negative = negative;
        self
    }

    /// Marks a gap (a frame without a rotation): continuity is kept with the last valid frame,
    /// but no extrapolation is made across the gap.
    pub fn gap(&mut self) {
        self.prev2 = None;
    }

    /// The angles of the next frame's rotation.
    ///
    /// ```
    /// use um2as_core::continuity::Tracker;
    /// use um2as_core::dofs::Dofs;
    /// use um2as_core::euler::{EulerAngles, Sequence};
    /// let mut t = Tracker::new(Sequence::ZXY, Dofs::ALL).unwrap();
    /// let mut last = 0.0;
    /// for k in 0..40 {
    ///     let theta = (-2.0 - 5.0 * k as f64).to_radians(); // runs past -90° and -180°
    ///     let r = Sequence::ZXY.matrix(EulerAngles::new(0.3, theta, -0.2));
    ///     last = t.next(&r).angles.theta;
    /// }
    /// assert!((last.to_degrees() + 197.0).abs() < 1e-9);
    /// ```
    pub fn next(&mut self, r: &Matrix3<f64>) -> Tracked {
        if self.dofs.count() < 3 {
            return self.next_reduced(r);
        }
        let d = self.sequence.solutions(r);
        self.choose(d.first.to_array(), d.gimbal_lock, r)
    }

    /// True when the tracker computes all three rotations, so that [`Tracker::choose`] applies.
    pub fn is_full(&self) -> bool {
        self.dofs.count() == 3
    }

    /// The next frame, given its principal solution (from [`Sequence::first_solutions`]) and
    /// whether it is at gimbal lock; `r` is used only at gimbal lock. For a full (3-rotation)
    /// tracker; same result as [`Tracker::next`].
    pub fn choose(&mut self, first: [f64; 3], gimbal_lock: bool, r: &Matrix3<f64>) -> Tracked {
        self.choose_with(first, gimbal_lock, || *r)
    }

    /// [`Tracker::choose`] with the rotation made only when it is needed (at gimbal lock).
    pub(crate) fn choose_with(
        &mut self,
        first: [f64; 3],
        gimbal_lock: bool,
        r: impl FnOnce() -> Matrix3<f64>,
    ) -> Tracked {
        let seq = self.sequence;
        let (angles, lock) = match (self.prev, gimbal_lock) {
            (None, false) if self.middle_negative && seq.is_proper_euler() && first[1] > 0.0 => {
                let two = seq.second_solution(first);
                ([wrap(two[0]), two[1], wrap(two[2])], false)
            }
            (None, false) => (first, false),
            (Some(prev), false) => {
                let one = unwrap_all(first, prev);
                let d1 = distance(one, prev);
                // The other solution is half a turn away in the first and third angles, so
                // at least (π − |Δφ|)² + (π − |Δψ|)² away from `prev`: when that clearly
                // exceeds `d1`, `one` is the pick without computing the other.
                let (dphi, dpsi) = ((one[0] - prev[0]).abs(), (one[2] - prev[2]).abs());
                let far = (PI - dphi).powi(2) + (PI - dpsi).powi(2);
                if dphi <= PI && dpsi <= PI && far > d1 + 1e-9 {
                    (one, false)
                } else {
                    let two = unwrap_all(seq.second_solution(first), prev);
                    let pick = if d1 <= distance(two, prev) { one } else { two };
                    (pick, false)
                }
            }
            (_, true) => {
                let r = r();
                let theta = seq.solutions(&r).first.theta;
                (self.split_at_lock(&r, theta, self.prediction()), true)
            }
        };
        let near_lock = near_lock(seq.is_proper_euler(), angles[1]);
        self.push(angles);
        Tracked {
            angles: EulerAngles::from_array(angles),
            gimbal_lock: lock,
            near_lock,
        }
    }

    fn next_reduced(&mut self, r: &Matrix3<f64>) -> Tracked {
        let mut a = self.dofs.reduced_angles(self.sequence, r);
        if let Some(prev) = self.prev {
            for n in 0..3 {
                if a[n].is_finite() {
                    a[n] = unwrap(a[n], prev[n]);
                }
            }
        }
        self.push(a);
        Tracked {
            angles: EulerAngles::from_array(a),
            gimbal_lock: false,
            near_lock: false,
        }
    }

    fn push(&mut self, a: [f64; 3]) {
        self.prev2 = self.prev;
        self.prev = Some(a);
    }

    /// Linear extrapolation from the last two frames (eq. 3.23), else the last frame.
    fn prediction(&self) -> Option<[f64; 3]> {
        match (self.prev, self.prev2) {
            (Some(p1), Some(p2)) => Some([0, 1, 2].map(|n| 2.0 * p1[n] - p2[n])),
            (Some(p1), None) => Some(p1),
            _ => None,
        }
    }

    /// At lock: the first angle nearest its prediction such that, with the third angle solved
    /// exactly, both stay as close as possible to their predictions.
    fn split_at_lock(&self, r: &Matrix3<f64>, theta: f64, pred: Option<[f64; 3]>) -> [f64; 3] {
        let seq = self.sequence;
        let theta = match self.prev {
            Some(p) => unwrap(theta, p[1]),
            None => theta,
        };
        let Some(pred) = pred else {
            return [0.0, theta, seq.third_given(r, 0.0, theta)];
        };
        let a0 = pred[0];
        let c0 = unwrap(seq.third_given(r, a0, theta), pred[2]);
        // At lock, c(a + Δ) = c(a) + k·Δ with k = ±1, depending on the sequence and the sign
        // of the lock: measure it.
        let k =
            (wrap(seq.third_given(r, a0 + 0.5, theta) - seq.third_given(r, a0, theta))).signum();
        let delta = -k * (c0 - pred[2]) / 2.0;
        let a = a0 + delta;
        let c = unwrap(seq.third_given(r, a, theta), pred[2]);
        [a, theta, c]
    }
}

/// `a` shifted by whole turns to the value nearest `reference`.
#[inline]
pub fn unwrap(a: f64, reference: f64) -> f64 {
    let d = reference - a;
    // The common cases without a division or a rounding (a libm call on baseline x86-64).
    if d.abs() < 3.0 {
        return a;
    }
    let turns = d / TAU;
    let k = if turns.abs() >= 1.5 {
        turns.round()
    } else if turns >= 0.5 {
        1.0
    } else if turns <= -0.5 {
        -1.0
    } else {
        0.0
    };
    a + TAU * k
}

/// Whether the middle angle `theta` is within [`NEAR_LOCK_RAD`] of gimbal lock: of 0 or ±π
/// for a proper Euler sequence, of ±π/2 for a Cardan one (modulo whole turns).
#[inline]
fn near_lock(proper: bool, theta: f64) -> bool {
    let a = theta.abs();
    if a <= PI {
        near_lock_within_half_turn(proper, a)
    } else if proper {
        theta.sin().abs() < NEAR_LOCK_RAD.sin()
    } else {
        theta.cos().abs() < NEAR_LOCK_RAD.sin()
    }
}

/// [`near_lock`] for `a` = |θ| ≤ π, without trigonometry or branches (so that a loop of it
/// vectorises).
#[inline(always)]
fn near_lock_within_half_turn(proper: bool, a: f64) -> bool {
    if proper {
        (a < NEAR_LOCK_RAD) | (PI - a < NEAR_LOCK_RAD)
    } else {
        (a - FRAC_PI_2).abs() < NEAR_LOCK_RAD
    }
}

#[inline]
fn unwrap_all(a: [f64; 3], reference: [f64; 3]) -> [f64; 3] {
    [
        unwrap(a[0], reference[0]),
        unwrap(a[1], reference[1]),
        unwrap(a[2], reference[2]),
    ]
}

#[inline]
fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
}
