//! [`Tracker`] over a run of frames whose principal solutions were computed in bulk: a
//! vectorised pass finds the frames where the principal solution is plainly the continuous
//! one, and only the others go through [`Tracker::choose_with`]. Same result as calling it
//! frame by frame, to the last bit.

use super::{Tracker, near_lock_within_half_turn};
use nalgebra::Matrix3;
use std::f64::consts::PI;

/// Per-frame result bits of [`Tracker::track_run`]: the angle table's own flag bits, so that
/// they are copied into it as they are.
pub(crate) const GIMBAL_LOCK: u8 = crate::angle_table::Flags::GIMBAL_LOCK.0;
/// See [`GIMBAL_LOCK`].
pub(crate) const NEAR_LOCK: u8 = crate::angle_table::Flags::NEAR_GIMBAL_LOCK.0;

/// One run's inputs, outputs and workspace, each indexed by the frame in the run.
pub(crate) struct Run<'a> {
    /// φ, θ, ψ: the principal solutions on input, the chosen angles on output (left as they
    /// were in gaps).
    pub angles: [&'a mut [f64]; 3],
    /// At gimbal lock.
    pub lock: &'a [bool],
    /// The frame has a rotation (else it is a gap).
    pub valid: &'a [bool],
    /// From [`prepass`]: frame `t` is plainly continuous with frame `t − 1`'s principal
    /// solution.
    pub plain: &'a [bool],
    /// [`GIMBAL_LOCK`] and [`NEAR_LOCK`] bits: from [`prepass`] on input, final on output.
    pub bits: &'a mut [u8],
}

/// The part of tracking that needs no previous result, in loops that vectorise: `plain[t]`,
/// the test of [`Tracker::choose_with`]'s quick exit with `prev` = frame t − 1's principal
/// solution and every angle within `unwrap`'s no-shift range of it; and the near-lock bits of
/// the principal solutions.
#[inline(always)]
pub(crate) fn prepass(
    proper: bool,
    first: [&[f64]; 3],
    lock: &[bool],
    valid: &[bool],
    plain: &mut [bool],
    bits: &mut [u8],
) {
    let n = lock.len();
    let [phi, theta, psi] = first;
    let (phi, theta, psi) = (&phi[..n], &theta[..n], &psi[..n]);
    let (valid, plain, bits) = (&valid[..n], &mut plain[..n], &mut bits[..n]);
    if n > 0 {
        plain[0] = false;
    }
    for t in 1..n {
        let d = [
            (phi[t] - phi[t - 1]).abs(),
            (theta[t] - theta[t - 1]).abs(),
            (psi[t] - psi[t - 1]).abs(),
        ];
        let d1 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        let far = (PI - d[0]).powi(2) + (PI - d[2]).powi(2);
        plain[t] = (d[0] < 3.0)
            & (d[1] < 3.0)
            & (d[2] < 3.0)
            & (far > d1 + 1e-9)
            & valid[t]
            & valid[t - 1]
            & !lock[t];
    }
    // Principal middle angles are within [−π, π], where `near_lock` needs no trigonometry.
    for t in 0..n {
        bits[t] = u8::from(near_lock_within_half_turn(proper, theta[t].abs())) * NEAR_LOCK;
    }
}

impl Tracker {
    /// Tracks a run of frames after its [`prepass`]; `rotation(t)` is frame `t`'s rotation,
    /// made only where needed (at gimbal lock). For a full tracker ([`Tracker::is_full`]).
    pub(crate) fn track_run(&mut self, run: Run<'_>, rotation: impl Fn(usize) -> Matrix3<f64>) {
        let n = run.lock.len();
        let [phi, theta, psi] = run.angles;
        let (phi, theta, psi) = (&mut phi[..n], &mut theta[..n], &mut psi[..n]);
        let (lock, valid, plain) = (&run.lock[..n], &run.valid[..n], &run.plain[..n]);
        let bits = &mut run.bits[..n];
        // Whether the tracker's last frame is frame t − 1's principal solution, unshifted.
        let mut on_first = false;
        let mut t = 0;
        while t < n {
            if !valid[t] {
                self.gap();
                on_first = false;
                t += 1;
                continue;
            }
            if plain[t] && on_first {
                // A run of plain frames keeps its principal solutions, frame after frame, and
                // stays on them; only its last two frames matter to the tracker. (`plain`
                // implies `valid`, so the run has no gap.)
                let end = t + plain[t..].iter().take_while(|&&p| p).count();
                let at = |u: usize| [phi[u], theta[u], psi[u]];
                if end - t >= 2 {
                    self.push(at(end - 2));
                }
                self.push(at(end - 1));
                t = end;
                continue;
            }
            let first = [phi[t], theta[t], psi[t]];
            let tr = self.choose_with(first, lock[t], || rotation(t));
            let a = tr.angles.to_array();
            on_first = a == first;
            bits[t] = if tr.gimbal_lock { GIMBAL_LOCK } else { 0 }
                | if tr.near_lock { NEAR_LOCK } else { 0 };
            [phi[t], theta[t], psi[t]] = a;
            t += 1;
        }
    }
}
