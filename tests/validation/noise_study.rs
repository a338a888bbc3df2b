//! The Monte-Carlo noise study: how accurate are the joint angles of the thesis's one-side
//! marker set on a gait-like motion, per joint and rotation, against marker noise (mm, applied
//! to the 3-D markers) and pixel noise (px, on every image coordinate of 2 or 4 virtual
//! cameras, calibration included)? Every (level, seed) run is independent and seeded, so the
//! result is the same on every run and with any number of threads.

use crate::stats::Moments;
use rayon::prelude::*;
use um2as_core::angle_table::Flags;
use um2as_core::model::{BodyModel, builtin};
use um2as_core::trial::Trial;
use um2as_genmark::demo::{CYCLE_S, gait_motion_for};
use um2as_genmark::motion::Motion;
use um2as_genmark::realism::{Realism, apply};
use um2as_tests::{angles, film, markers, nearest_equivalent, rms_error_deg};

/// Seeds per noise level.
pub const SEEDS: u64 = 50;

/// Sample rate of the gait motion, Hz; one gait cycle is simulated.
const RATE_HZ: f64 = 100.0;

/// Where the noise enters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// Gaussian noise on every marker coordinate, σ in mm (`realism::apply`).
    Markers,
    /// Gaussian noise on every image coordinate, σ in px, of this many cameras.
    Pixels(usize),
}

impl Source {
    /// Unit of the noise level.
    pub fn unit(self) -> &'static str {
        match self {
            Self::Markers => "mm",
            Self::Pixels(_) => "px",
        }
    }

    /// How the report names it.
    pub fn label(self) -> String {
        match self {
            Self::Markers => "marker noise (3-D, per coordinate)".to_owned(),
            Self::Pixels(n) => format!("pixel noise, {n} cameras"),
        }
    }

    /// File stem of its plot.
    pub fn stem(self) -> String {
        match self {
            Self::Markers => "noise_markers".to_owned(),
            Self::Pixels(n) => format!("noise_pixels_{n}cam"),
        }
    }

    fn seed_base(self) -> u64 {
        match self {
            Self::Markers => 10_000,
            Self::Pixels(n) => 20_000 + 1_000 * n as u64,
        }
    }
}

/// The study's result for one noise source.
pub struct Study {
    /// Where the noise entered.
    pub source: Source,
    /// Noise levels (σ).
    pub levels: Vec<f64>,
    /// Joint display names, C7-T1 … wrist.
    pub joints: Vec<String>,
    /// Error SD, degrees, per level, joint and (φ, θ, ψ).
    pub sd: Vec<Vec<[f64; 3]>>,
    /// Mean error (bias), degrees, per level, joint and rotation.
    pub mean: Vec<Vec<[f64; 3]>>,
    /// RMS of the angle of the error rotation (representation-free), degrees, per level, joint.
    pub rotation_rms: Vec<Vec<f64>>,
    /// Mean 3-D RMS marker error, mm, per level.
    pub rms_3d_mm: Vec<f64>,
    /// Joint-frames left out near gimbal lock, and joint-frames in all.
    pub left_out: (usize, usize),
}

/// What one seeded run gives.
struct Outcome {
    err: Vec<[Moments; 3]>,
    rot_sq: Vec<f64>,
    rms_3d_mm: f64,
    left_out: usize,
    total: usize,
}

fn one_run(
    model: &BodyModel,
    motion: &Motion,
    exact: &Trial,
    source: Source,
    sigma: f64,
    seed: u64,
) -> Outcome {
    let (trial, rms_3d_mm) = match source {
        Source::Markers => {
            let t = apply(
                exact,
                &Realism {
                    noise_mm: sigma,
                    seed,
                    ..Realism::default()
                },
            );
            let sq: f64 = t
                .positions()
                .iter()
                .zip(exact.positions())
                .map(|(a, b)| (a - b).powi(2))
                .sum();
            let n = (exact.positions().len() / 3) as f64;
            (t, (sq / n).sqrt())
        }
        Source::Pixels(cameras) => {
            let f = film(exact, cameras, sigma, seed);
            (f.trial, f.rms_3d_mm)
        }
    };
    let table = angles(model, &trial, motion);
    let mut err = vec![[Moments::default(); 3]; table.columns.len()];
    let (mut left_out, mut total) = (0, 0);
    for f in 0..table.frames() {
        for (c, col) in table.columns.iter().enumerate() {
            total += 1;
            if table.flags(f, c).contains(Flags::NEAR_GIMBAL_LOCK) {
                left_out += 1;
                continue;
            }
            let want = motion.get(f, motion.column(&col.id).expect("joint in motion"));
            let got = nearest_equivalent(table.angles(f, c).to_array(), want, true);
            for r in 0..3 {
                err[c][r].push((got[r] - want[r]).to_degrees());
            }
        }
    }
    let rot_sq = rms_error_deg(model, &table, motion)
        .iter()
        .map(|(_, rot)| rot * rot)
        .collect();
    Outcome {
        err,
        rot_sq,
        rms_3d_mm,
        left_out,
        total,
    }
}

/// Runs the study for `source` at `levels`, [`SEEDS`] seeds each.
pub fn run(source: Source, levels: &[f64]) -> Study {
    let model = builtin::thesis();
    let motion =
        gait_motion_for(&model, CYCLE_S, RATE_HZ).expect("the thesis joints are in the demo");
    let exact = markers(&model, &motion);
    let jobs: Vec<(usize, u64)> = (0..levels.len())
        .flat_map(|l| (0..SEEDS).map(move |s| (l, s)))
        .collect();
    let outcomes: Vec<(usize, Outcome)> = jobs
        .par_iter()
        .map(|&(l, s)| {
            let seed = source.seed_base() + 100 * l as u64 + s;
            (l, one_run(&model, &motion, &exact, source, levels[l], seed))
        })
        .collect();
    let nj = model.joints.len();
    let mut study = Study {
        source,
        levels: levels.to_vec(),
        joints: model.joints.iter().map(|j| j.name.clone()).collect(),
        sd: Vec::new(),
        mean: Vec::new(),
        rotation_rms: Vec::new(),
        rms_3d_mm: Vec::new(),
        left_out: (0, 0),
    };
    for l in 0..levels.len() {
        let mut acc = vec![[Moments::default(); 3]; nj];
        let (mut rot_sq, mut mm, mut runs) = (vec![0.0; nj], 0.0, 0.0);
        for (_, o) in outcomes.iter().filter(|(k, _)| *k == l) {
            for j in 0..nj {
                (0..3).for_each(|r| acc[j][r].merge(&o.err[j][r]));
                rot_sq[j] += o.rot_sq[j];
            }
            mm += o.rms_3d_mm;
            runs += 1.0;
            study.left_out.0 += o.left_out;
            study.left_out.1 += o.total;
        }
        study
            .sd
            .push(acc.iter().map(|m| m.map(|x| x.sd())).collect());
        study
            .mean
            .push(acc.iter().map(|m| m.map(|x| x.mean())).collect());
        study
            .rotation_rms
            .push(rot_sq.iter().map(|s| (s / runs).sqrt()).collect());
        study.rms_3d_mm.push(mm / runs);
    }
    study
}
