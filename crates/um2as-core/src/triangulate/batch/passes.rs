//! A chunk with any number of cameras, one pass over the chunk per camera: the normal
//! equations of all lanes in structure-of-arrays form, then the solutions, then one more pass
//! per camera for the reprojection errors.

use super::lane::{Mask, NormalEq, finish, reprojection};
use super::{LANES, Lane, Solution, View};
use crate::dlt::Camera;

/// Solves every lane of a chunk seen through `cameras` (one [`View`] each).
#[inline(always)]
pub(super) fn solve(cameras: &[Camera], views: &[View], out: &mut Solution) {
    let mut normal = Normal::default();
    for (cam, view) in cameras.iter().zip(views) {
        for j in 0..LANES {
            let mut eq = normal.get(j);
            eq.add_view(&cam.l, view.u[j], view.v[j], view.seen[j]);
            normal.set(j, eq);
        }
    }
    let mut partial = Partial::default();
    for j in 0..LANES {
        let (point, degenerate) = normal.get(j).solve();
        for (lane, p) in partial.point.iter_mut().zip(point) {
            lane[j] = p;
        }
        partial.degenerate[j] = degenerate;
    }
    for (cam, view) in cameras.iter().zip(views) {
        for j in 0..LANES {
            let point = partial.point.each_ref().map(|e| e[j]);
            let (s, off) = reprojection(&cam.l, point, view.u[j], view.v[j], view.seen[j]);
            partial.sq[j] += s;
            partial.degenerate[j] |= off;
        }
    }
    for j in 0..LANES {
        let point = partial.point.each_ref().map(|e| e[j]);
        let (sq, degenerate) = (partial.sq[j], partial.degenerate[j]);
        out.set(j, finish(point, sq, degenerate, normal.used[j]));
    }
}

/// The [`NormalEq`] of every lane, one array per entry.
struct Normal {
    /// `AᵀA`: xx, xy, xz, yy, yz, zz.
    ata: [Lane; 6],
    /// `Aᵀb`.
    atb: [Lane; 3],
    /// Views used.
    used: Lane,
}

impl Default for Normal {
    fn default() -> Self {
        Self {
            ata: [[0.0; LANES]; 6],
            atb: [[0.0; LANES]; 3],
            used: [0.0; LANES],
        }
    }
}

impl Normal {
    /// Lane `j`.
    #[inline(always)]
    fn get(&self, j: usize) -> NormalEq {
        NormalEq {
            ata: self.ata.each_ref().map(|e| e[j]),
            atb: self.atb.each_ref().map(|e| e[j]),
            used: self.used[j],
        }
    }

    /// Sets lane `j`.
    #[inline(always)]
    fn set(&mut self, j: usize, eq: NormalEq) {
        for (lane, e) in self.ata.iter_mut().zip(eq.ata) {
            lane[j] = e;
        }
        for (lane, e) in self.atb.iter_mut().zip(eq.atb) {
            lane[j] = e;
        }
        self.used[j] = eq.used;
    }
}

/// The solutions of every lane while the reprojection errors are summed.
struct Partial {
    /// x, y, z.
    point: [Lane; 3],
    /// Sum of squared reprojection errors so far, px².
    sq: Lane,
    /// All ones where singular or in a seeing camera's focal plane.
    degenerate: [Mask; LANES],
}

impl Default for Partial {
    fn default() -> Self {
        Self {
            point: [[0.0; LANES]; 3],
            sq: [0.0; LANES],
            degenerate: [0; LANES],
        }
    }
}
