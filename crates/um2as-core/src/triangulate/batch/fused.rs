//! A chunk with two or three cameras in one loop: each marker-frame's normal equations,
//! solution and reprojection error stay in registers. The loops over the `N` cameras must be
//! unrolled for the loop over the marker-frames to vectorise: LLVM does so for index loops over
//! two or three cameras (not for four, nor for zipped iterators).

use super::lane::{NormalEq, finish, reprojection};
use super::{LANES, Solution, View};
use crate::dlt::Camera;

/// Solves every lane of a chunk seen through `N` cameras.
#[inline(always)]
pub(super) fn solve<const N: usize>(cameras: &[Camera; N], views: &[View; N], out: &mut Solution) {
    for j in 0..LANES {
        let mut eq = NormalEq::ZERO;
        for k in 0..N {
            let (l, view) = (&cameras[k].l, &views[k]);
            eq.add_view(l, view.u[j], view.v[j], view.seen[j]);
        }
        let (point, mut degenerate) = eq.solve();
        let mut sq = 0.0;
        for k in 0..N {
            let (l, view) = (&cameras[k].l, &views[k]);
            let (s, off) = reprojection(l, point, view.u[j], view.v[j], view.seen[j]);
            sq += s;
            degenerate |= off;
        }
        out.set(j, finish(point, sq, degenerate, eq.used));
    }
}
