//! Cardan/Euler angles: the twelve intrinsic sequences, both solutions of every decomposition,
//! and the composition back to a rotation matrix.
//!
//! All sequences are *intrinsic* (rotating axes) and *active*, right-handed:
//! `proximal_from_distal = R_a(first) · R_b(second) · R_c(third)` for the sequence `a-b′-c″`.
//! The thesis's default is [`Sequence::ZXY`]: `Rz(φ)·Rx(θ)·Ry(ψ)`, whose transpose is the
//! passive matrix of eq. 2.15 (see the crate's Conventions).
//!
//! Decomposition of one matrix gives two solutions ([`Sequence::solutions`]); choosing between
//! them over a time series is done by [`crate::continuity::Tracker`].

use crate::fastmath::atan2;
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A coordinate axis of a right-handed frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Axis {
    /// The first axis (antero-posterior in a segment frame, anterior positive).
    X,
    /// The second axis (along the segment, towards its proximal end).
    Y,
    /// The third axis, `z = x × y` (to the subject's right in the standing pose).
    Z,
}

impl Axis {
    /// Index of the axis in a vector or matrix: 0, 1 or 2.
    pub const fn index(self) -> usize {
        match self {
            Self::X => 0,
            Self::Y => 1,
            Self::Z => 2,
        }
    }

    /// The axis with index 0, 1 or 2; `None` for any other index.
    pub const fn from_index(i: usize) -> Option<Self> {
        match i {
            0 => Some(Self::X),
            1 => Some(Self::Y),
            2 => Some(Self::Z),
            _ => None,
        }
    }

    /// Lower-case letter of the axis.
    pub const fn letter(self) -> char {
        match self {
            Self::X => 'x',
            Self::Y => 'y',
            Self::Z => 'z',
        }
    }
}

/// The active rotation by `angle` radians about `axis` (right-hand rule).
///
/// ```
/// use um2as_core::euler::{rotation_about, Axis};
/// let r = rotation_about(Axis::Z, std::f64::consts::FRAC_PI_2);
/// let x = nalgebra::Vector3::x();
/// assert!((r * x - nalgebra::Vector3::y()).norm() < 1e-15);
/// ```
pub fn rotation_about(axis: Axis, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    match axis {
        Axis::X => Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
        Axis::Y => Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
        Axis::Z => Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
    }
}

/// One of the twelve intrinsic rotation sequences `a-b′-c″`.
///
/// Six are Cardan (Tait–Bryan: three different axes), six are proper Euler (first axis = third).
/// [`Sequence::ZXY`] is the thesis's z-x′-y″ and the default.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[allow(clippy::upper_case_acronyms)] // the names are the axis letters, as written in the literature
pub enum Sequence {
    /// z-x′-y″, the thesis's sequence (φ about z, θ about x′, ψ about y″).
    #[default]
    ZXY,
    /// x-y′-z″.
    XYZ,
    /// x-z′-y″.
    XZY,
    /// y-x′-z″.
    YXZ,
    /// y-z′-x″.
    YZX,
    /// z-y′-x″.
    ZYX,
    /// x-y′-x″.
    XYX,
    /// x-z′-x″.
    XZX,
    /// y-x′-y″ (ISB shoulder, Wu et al. 2005).
    YXY,
    /// y-z′-y″.
    YZY,
    /// z-x′-z″.
    ZXZ,
    /// z-y′-z″.
    ZYZ,
}

impl Sequence {
    /// All twelve sequences.
    pub const ALL: [Self; 12] = [
        Self::ZXY,
        Self::XYZ,
        Self::XZY,
        Self::YXZ,
        Self::YZX,
        Self::ZYX,
        Self::XYX,
        Self::XZX,
        Self::YXY,
        Self::YZY,
        Self::ZXZ,
        Self::ZYZ,
    ];

    /// The three axes, in order of application (first is the proximal, fixed axis).
    pub const fn axes(self) -> [Axis; 3] {
        use Axis::{X, Y, Z};
        match self {
            Self::ZXY => [Z, X, Y],
            Self::XYZ => [X, Y, Z],
            Self::XZY => [X, Z, Y],
            Self::YXZ => [Y, X, Z],
            Self::YZX => [Y, Z, X],
            Self::ZYX => [Z, Y, X],
            Self::XYX => [X, Y, X],
            Self::XZX => [X, Z, X],
            Self::YXY => [Y, X, Y],
            Self::YZY => [Y, Z, Y],
            Self::ZXZ => [Z, X, Z],
            Self::ZYZ => [Z, Y, Z],
        }
    }

    /// True for proper Euler sequences (first axis equals the third).
    pub const fn is_proper_euler(self) -> bool {
        let [a, _, c] = self.axes();
        a as u8 == c as u8
    }

    /// The name as three upper-case letters, e.g. `"ZXY"`.
    pub fn name(self) -> String {
        self.axes()
            .iter()
            .map(|a| a.letter().to_ascii_uppercase())
            .collect()
    }

    /// Parses three axis letters (case-insensitive: all sequences here are intrinsic).
    pub fn parse(s: &str) -> Option<Self> {
        let up = s.trim().to_ascii_uppercase();
        Self::ALL.into_iter().find(|q| q.name() == up)
    }

    /// The rotation `R_a(first) · R_b(second) · R_c(third)`.
    ///
    /// ```
    /// use um2as_core::euler::{EulerAngles, Sequence};
    /// let r = Sequence::ZXY.matrix(EulerAngles::from_degrees(10.0, 20.0, 30.0));
    /// assert!((r.determinant() - 1.0).abs() < 1e-12);
    /// ```
    pub fn matrix(self, angles: EulerAngles) -> Matrix3<f64> {
        let [a, b, c] = self.axes();
        rotation_about(a, angles.phi)
            * rotation_about(b, angles.theta)
            * rotation_about(c, angles.psi)
    }

    /// Axis indices (i, j, k) and parity sign of the permutation: for Cardan sequences `k` is the
    /// third axis; for proper Euler sequences it is the axis not used.
    fn frame(self) -> (usize, usize, usize, f64) {
        let [a, b, _] = self.axes();
        let (i, j) = (a.index(), b.index());
        let parity = if j == (i + 1) % 3 { 1.0 } else { -1.0 };
        (i, j, 3 - i - j, parity)
    }

    /// Both angle sets that reproduce `r` (a proper rotation matrix), first with the middle angle
    /// in the principal range (`[-π/2, π/2]` for Cardan, `[0, π]` for proper Euler), and whether
    /// `r` is at gimbal lock, where the first and third angles are not separable.
    ///
    /// At gimbal lock the first angle of both solutions is set to 0 and the third carries the
    /// whole rotation; [`crate::continuity::Tracker`] re-splits it for continuity.
    pub fn solutions(self, r: &Matrix3<f64>) -> Decomposition {
        let e = |row: usize, col: usize| r[(row, col)];
        let (first, lock) = self.first_solution(e);
        if lock {
            let b = first[1];
            let a = EulerAngles::new(0.0, b, self.third_given(r, 0.0, b));
            return Decomposition {
                first: a,
                second: a,
                gimbal_lock: true,
            };
        }
        let two = self.second_solution(first);
        Decomposition {
            first: EulerAngles::from_array(first),
            second: EulerAngles::new(wrap(two[0]), two[1], wrap(two[2])),
            gimbal_lock: false,
        }
    }

    /// The principal solution of a rotation given by its elements, and whether it is at gimbal
    /// lock (then the first and third angles are meaningless). One formula for one matrix and
    /// for [`Sequence::first_solutions`].
    #[inline(always)]
    fn first_solution(self, e: impl Fn(usize, usize) -> f64) -> ([f64; 3], bool) {
        let (i, j, k, s) = self.frame();
        if self.is_proper_euler() {
            let cb = e(i, i).clamp(-1.0, 1.0);
            let sb = (e(j, i) * e(j, i) + e(k, i) * e(k, i)).sqrt();
            let angles = [
                atan2(e(j, i), -s * e(k, i)),
                atan2(sb, cb),
                atan2(e(i, j), s * e(i, k)),
            ];
            (angles, sb < LOCK_SIN)
        } else {
            let sb = (s * e(i, k)).clamp(-1.0, 1.0);
            let cb = (e(i, i) * e(i, i) + e(i, j) * e(i, j)).sqrt();
            let angles = [
                atan2(-s * e(j, k), e(k, k)),
                atan2(sb, cb),
                atan2(-s * e(i, j), e(i, i)),
            ];
            (angles, cb < LOCK_SIN)
        }
    }

    /// The other solution of the same rotation (first and third angles not wrapped).
    #[inline(always)]
    pub(crate) fn second_solution(self, a: [f64; 3]) -> [f64; 3] {
        let b = if self.is_proper_euler() {
            -a[1]
        } else if a[1] >= 0.0 {
            PI - a[1]
        } else {
            -PI - a[1]
        };
        [a[0] + PI, b, a[2] + PI]
    }

    /// The principal solutions of many rotations at once, in a loop the compiler vectorises.
    /// `m[3 * row + col][n]` is element (row, col) of rotation `n`; every slice must be at least
    /// `lock.len()` long. `lock[n]` is set where rotation `n` is at gimbal lock (there use
    /// [`Sequence::solutions`]).
    ///
    /// ```
    /// use um2as_core::euler::{EulerAngles, Sequence};
    /// let r = Sequence::ZXY.matrix(EulerAngles::new(0.1, 0.2, 0.3));
    /// let m: [Vec<f64>; 9] = std::array::from_fn(|e| vec![r[(e / 3, e % 3)]]);
    /// let (mut phi, mut theta, mut psi, mut lock) = ([0.0], [0.0], [0.0], [true]);
    /// Sequence::ZXY.first_solutions(
    ///     std::array::from_fn(|e| m[e].as_slice()),
    ///     [&mut phi, &mut theta, &mut psi],
    ///     &mut lock,
    /// );
    /// assert!((theta[0] - 0.2).abs() < 1e-15 && !lock[0]);
    /// ```
    #[inline(always)]
    pub fn first_solutions(self, m: [&[f64]; 9], out: [&mut [f64]; 3], lock: &mut [bool]) {
        let n = lock.len();
        let (i, j, k, _) = self.frame();
        let e = |r: usize, c: usize| Direct(&m[3 * r + c][..n]);
        if self.is_proper_euler() {
            self.solve_lanes([e(i, i), e(j, i), e(k, i), e(i, j), e(i, k)], out, lock);
        } else {
            self.solve_lanes([e(i, k), e(i, i), e(i, j), e(j, k), e(k, k)], out, lock);
        }
    }

    /// [`Sequence::first_solutions`] of the relative rotations `Pᵀ·D` (eq. 3.21), computing only
    /// the five elements of each product that the decomposition needs, in the same loop.
    /// `proximal` and `distal` are laid out as `m` there.
    #[inline(always)]
    pub fn first_solutions_relative(
        self,
        proximal: [&[f64]; 9],
        distal: [&[f64]; 9],
        out: [&mut [f64]; 3],
        lock: &mut [bool],
    ) {
        let n = lock.len();
        let (i, j, k, _) = self.frame();
        // Element (r, c) of Pᵀ·D: column r of P dotted with column c of D.
        let e = |r: usize, c: usize| {
            Product([0, 1, 2].map(|q| (&proximal[3 * q + r][..n], &distal[3 * q + c][..n])))
        };
        if self.is_proper_euler() {
            self.solve_lanes([e(i, i), e(j, i), e(k, i), e(i, j), e(i, k)], out, lock);
        } else {
            self.solve_lanes([e(i, k), e(i, i), e(i, j), e(j, k), e(k, k)], out, lock);
        }
    }

    /// The closed forms of `first_solution` over lanes. The five elements are, for a proper
    /// Euler sequence, (i,i), (j,i), (k,i), (i,j), (i,k); for a Cardan one (i,k), (i,i), (i,j),
    /// (j,k), (k,k).
    #[inline(always)]
    fn solve_lanes<L: Lane>(self, el: [L; 5], out: [&mut [f64]; 3], lock: &mut [bool]) {
        let n = lock.len();
        let (_, _, _, s) = self.frame();
        let [phi, theta, psi] = out;
        let (phi, theta, psi) = (&mut phi[..n], &mut theta[..n], &mut psi[..n]);
        let [e0, e1, e2, e3, e4] = el;
        if self.is_proper_euler() {
            let (ii, ji, ki, ij, ik) = (e0, e1, e2, e3, e4);
            for t in 0..n {
                let (ji_t, ki_t) = (ji.at(t), ki.at(t));
                let sb = (ji_t * ji_t + ki_t * ki_t).sqrt();
                phi[t] = atan2(ji_t, -s * ki_t);
                theta[t] = atan2(sb, clamp1(ii.at(t)));
                psi[t] = atan2(ij.at(t), s * ik.at(t));
                lock[t] = sb < LOCK_SIN;
            }
        } else {
            let (ik, ii, ij, jk, kk) = (e0, e1, e2, e3, e4);
            for t in 0..n {
                let (ii_t, ij_t) = (ii.at(t), ij.at(t));
                let cb = (ii_t * ii_t + ij_t * ij_t).sqrt();
                phi[t] = atan2(-s * jk.at(t), kk.at(t));
                theta[t] = atan2(clamp1(s * ik.at(t)), cb);
                psi[t] = atan2(-s * ij_t, ii_t);
                lock[t] = cb < LOCK_SIN;
            }
        }
    }

    /// The third angle that, with the given first and second, best reproduces `r`: the angle of
    /// `(R_a(first)·R_b(second))ᵀ · r` about the third axis. Exact where `r` is reachable with
    /// those two angles, as at gimbal lock for any first angle.
    pub fn third_given(self, r: &Matrix3<f64>, first: f64, second: f64) -> f64 {
        let [a, b, c] = self.axes();
        let m = (rotation_about(a, first) * rotation_about(b, second)).transpose() * r;
        angle_about(&m, c)
    }
}

/// `|cos θ|` (Cardan) or `|sin θ|` (proper Euler) below which a matrix is treated as exactly at
/// gimbal lock: the first and third angles are then split by continuity. At this size the
/// individual angles are no longer determined by the matrix to better than about 1e-10 rad.
pub const LOCK_SIN: f64 = 1e-10;

/// The least-squares angle of rotation about `axis` that best fits `m` (Frobenius norm):
/// exact when `m` is a rotation about that axis.
pub fn angle_about(m: &Matrix3<f64>, axis: Axis) -> f64 {
    let p = axis.index();
    let (q, r) = ((p + 1) % 3, (p + 2) % 3);
    (m[(r, q)] - m[(q, r)]).atan2(m[(q, q)] + m[(r, r)])
}

/// Wraps an angle into `(-π, π]`.
pub fn wrap(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w <= -PI { w + 2.0 * PI } else { w }
}

/// The two solutions of one decomposition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decomposition {
    /// The solution with the middle angle in the principal range.
    pub first: EulerAngles,
    /// The other solution (middle angle outside the principal range).
    pub second: EulerAngles,
    /// The matrix is at gimbal lock: only the sum or difference of first and third is defined.
    pub gimbal_lock: bool,
}

/// Three angles of a sequence, in radians: `phi` about the first axis, `theta` about the second,
/// `psi` about the third (the thesis's φ, θ, ψ for z-x′-y″).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct EulerAngles {
    /// First rotation, radians.
    pub phi: f64,
    /// Second rotation, radians.
    pub theta: f64,
    /// Third rotation, radians.
    pub psi: f64,
}

impl EulerAngles {
    /// Angles in radians.
    pub const fn new(phi: f64, theta: f64, psi: f64) -> Self {
        Self { phi, theta, psi }
    }

    /// Angles given in degrees.
    pub fn from_degrees(phi: f64, theta: f64, psi: f64) -> Self {
        Self::new(phi.to_radians(), theta.to_radians(), psi.to_radians())
    }

    /// The angles in degrees, `[phi, theta, psi]`.
    pub fn to_degrees(self) -> [f64; 3] {
        [
            self.phi.to_degrees(),
            self.theta.to_degrees(),
            self.psi.to_degrees(),
        ]
    }

    /// The angles as an array, radians.
    pub const fn to_array(self) -> [f64; 3] {
        [self.phi, self.theta, self.psi]
    }

    /// From an array, radians.
    pub const fn from_array(a: [f64; 3]) -> Self {
        Self::new(a[0], a[1], a[2])
    }
}

/// `v` clamped to [−1, 1] (NaN stays NaN), in a form that vectorises (see
/// [`crate::fastmath::select`]).
#[inline(always)]
fn clamp1(v: f64) -> f64 {
    use crate::fastmath::select;
    select(v < -1.0, -1.0, select(v > 1.0, 1.0, v))
}

/// One element of many rotation matrices, lane by lane.
trait Lane {
    fn at(&self, t: usize) -> f64;
}

/// The element as stored.
struct Direct<'a>(&'a [f64]);

impl Lane for Direct<'_> {
    #[inline(always)]
    fn at(&self, t: usize) -> f64 {
        self.0[t]
    }
}

/// The element of a product `Pᵀ·D`: the dot product of a column of `P` and a column of `D`.
struct Product<'a>([(&'a [f64], &'a [f64]); 3]);

/// Element (r, c) of `Pᵀ·D` from column r of P and column c of D: summed in order, by
/// [`f64::mul_add`] (one rounding per term). The bulk and the one-frame paths of the analysis
/// both compute it so, for the same bits.
///
/// ```
/// use um2as_core::euler::{EulerAngles, Sequence, relative_element};
/// let p = Sequence::ZXY.matrix(EulerAngles::new(0.3, -0.2, 0.1));
/// let d = Sequence::ZXY.matrix(EulerAngles::new(-0.5, 0.4, 0.7));
/// let b = p.transpose() * d;
/// let (r, c) = (2, 1);
/// let e = relative_element(p.column(r).into(), d.column(c).into());
/// // nalgebra's product rounds each term, `relative_element` fuses them: equal to an ulp or so.
/// assert!((e - b[(r, c)]).abs() < 1e-15);
/// ```
#[inline(always)]
pub fn relative_element(p: [f64; 3], d: [f64; 3]) -> f64 {
    p[2].mul_add(d[2], p[1].mul_add(d[1], p[0] * d[0]))
}

impl Lane for Product<'_> {
    #[inline(always)]
    fn at(&self, t: usize) -> f64 {
        let [(p0, d0), (p1, d1), (p2, d2)] = &self.0;
        relative_element([p0[t], p1[t], p2[t]], [d0[t], d1[t], d2[t]])
    }
}
