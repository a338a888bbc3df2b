//! The thesis's Chapter 4 experiment: TEST8 → Gen_Mark → analysis, directly and through two
//! virtual DLT cameras (exact, and with 0.5 px noise), with the relative error of eq. 4.10 per
//! frame, joint and rotation. Seeds and paths are those of `tests/thesis_validation.rs`.

use um2as_core::angle_table::Flags;
use um2as_core::model::builtin;
use um2as_core::trial::Trial;
use um2as_genmark::test8;
use um2as_tests::{angles, film, markers, max_error_deg, nearest_equivalent, through_tdc};

/// The thesis's result (Abstract and §4.4): relative error range, mean and SD, percent; the
/// conclusion (Ch. 5) prints the lower end as −2.4 %.
pub const THESIS: (f64, f64, f64, f64) = (-2.5, 1.1, -0.001, 0.105);

/// Pixel noise of the noisy path, px (as in `test8_through_two_noisy_cameras`).
pub const NOISY_PX: f64 = 0.5;

/// One way from TEST8's angles to computed angles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Path {
    /// TEST8 → Gen_Mark → TDC file → analysis.
    Direct,
    /// Markers filmed by 2 exact cameras, calibrated on the 27-point object, triangulated.
    ExactCameras,
    /// As [`Path::ExactCameras`] with Gaussian noise on every image coordinate.
    NoisyCameras,
    /// Direct, with every marker coordinate rounded to single precision (`f32`).
    SingleMarkers,
    /// Direct, with every marker coordinate rounded to 0.01 mm (a file with 2 decimals).
    TwoDecimalMarkers,
    /// Direct, with the computed angles rounded to 0.001° (the thesis's angle file, Fig. 3.9).
    ThreeDecimalAngles,
}

impl Path {
    /// Every path, in the report's order.
    pub const ALL: [Self; 3] = [Self::Direct, Self::ExactCameras, Self::NoisyCameras];

    /// The precision experiments, in the report's order.
    pub const PRECISION: [Self; 3] = [
        Self::SingleMarkers,
        Self::TwoDecimalMarkers,
        Self::ThreeDecimalAngles,
    ];

    /// How the report names the path.
    pub fn label(self) -> String {
        match self {
            Self::Direct => "direct (TEST8 → Gen_Mark → TDC → analysis)".to_owned(),
            Self::ExactCameras => "2 exact cameras (calibrate, triangulate, analyse)".to_owned(),
            Self::NoisyCameras => format!("2 cameras, {NOISY_PX} px noise"),
            Self::SingleMarkers => "direct, markers rounded to single precision (`f32`)".to_owned(),
            Self::TwoDecimalMarkers => "direct, markers rounded to 0.01 mm".to_owned(),
            Self::ThreeDecimalAngles => "direct, angles rounded to 0.001° (Fig. 3.9)".to_owned(),
        }
    }

    /// A plot title (ASCII and Greek only: the plot font has no arrows).
    pub fn plot_title(self) -> String {
        match self {
            Self::Direct => "direct: TEST8, Gen_Mark, TDC file, analysis".to_owned(),
            Self::ExactCameras => {
                "through 2 exact cameras: calibrate, triangulate, analyse".to_owned()
            }
            Self::NoisyCameras => {
                format!(
                    "through 2 cameras with {NOISY_PX} px noise (frames near gimbal lock left out)"
                )
            }
            other => other.label(),
        }
    }
}

/// The result of one path.
pub struct Run {
    /// Which path.
    pub path: Path,
    /// Display names of the joints, C7-T1 … wrist.
    pub joints: Vec<String>,
    /// Relative error (eq. 4.10), percent, per frame, joint and (φ, θ, ψ); NaN where left out.
    pub rel: Vec<[[f64; 3]; 8]>,
    /// Largest |computed − truth| over the values kept, degrees.
    pub max_abs_deg: f64,
    /// Joint-frames left out of the statistics (the near-lock ones on the noisy path only).
    pub left_out: usize,
    /// 3-D RMS error of the reconstructed markers, mm (camera paths).
    pub rms_3d_mm: Option<f64>,
}

/// Runs TEST8 along `path`.
pub fn run(path: Path) -> Run {
    let model = builtin::thesis();
    let truth = test8::motion(50.0);
    let exact = markers(&model, &truth);
    let (trial, rms_3d_mm) = match path {
        Path::Direct | Path::ThreeDecimalAngles => (through_tdc(&exact), None),
        Path::ExactCameras => {
            let f = film(&exact, 2, 0.0, 1);
            (f.trial, Some(f.rms_3d_mm))
        }
        Path::NoisyCameras => {
            let f = film(&exact, 2, NOISY_PX, 11);
            (f.trial, Some(f.rms_3d_mm))
        }
        Path::SingleMarkers => (rounded(&exact, |x| f64::from(x as f32)), None),
        Path::TwoDecimalMarkers => (rounded(&exact, |x| (x * 100.0).round() / 100.0), None),
    };
    let table = angles(&model, &trial, &truth);
    let leave_out_near_lock = path == Path::NoisyCameras;
    let (mut rel, mut max_abs_deg, mut left_out) = (Vec::new(), 0f64, 0);
    for f in 0..table.frames() {
        let mut row = [[f64::NAN; 3]; 8];
        for (c, col) in table.columns.iter().enumerate() {
            let want = truth.get(f, truth.column(&col.id).expect("TEST8 joint"));
            let flagged = table.flags(f, c).contains(Flags::NEAR_GIMBAL_LOCK);
            if flagged && leave_out_near_lock {
                left_out += 1;
                continue;
            }
            let mut got = nearest_equivalent(table.angles(f, c).to_array(), want, true);
            if path == Path::ThreeDecimalAngles {
                got = got.map(|a| (a.to_degrees() * 1000.0).round().to_radians() / 1000.0);
            }
            for r in 0..3 {
                row[c][r] = (got[r] - want[r]) / want[r] * 100.0;
                max_abs_deg = max_abs_deg.max((got[r] - want[r]).to_degrees().abs());
            }
        }
        rel.push(row);
    }
    if matches!(path, Path::Direct | Path::ExactCameras) {
        // Every value kept: the lead's helper must agree (no equivalent-set shift needed).
        max_abs_deg = max_abs_deg.max(max_error_deg(&table, &truth));
    }
    let joints = table.columns.iter().map(|c| c.name.clone()).collect();
    Run {
        path,
        joints,
        rel,
        max_abs_deg,
        left_out,
        rms_3d_mm,
    }
}

/// The trial with `round` applied to every coordinate.
fn rounded(trial: &Trial, round: impl Fn(f64) -> f64) -> Trial {
    let xyz = trial.positions().iter().map(|x| round(*x)).collect();
    Trial::new(trial.labels().to_vec(), trial.rate_hz(), trial.unit(), xyz).expect("same shape")
}

impl Run {
    /// Every kept relative error, percent.
    pub fn all_rel(&self) -> impl Iterator<Item = f64> + '_ {
        self.rel
            .iter()
            .flat_map(|row| row.iter().flatten().copied())
    }

    /// The largest |relative error|: (frame from 1, joint, rotation, relative error %).
    pub fn worst(&self) -> (usize, usize, usize, f64) {
        let mut w = (0, 0, 0, 0.0f64);
        for (f, row) in self.rel.iter().enumerate() {
            for (j, rots) in row.iter().enumerate() {
                for (r, v) in rots.iter().enumerate() {
                    if v.abs() > w.3.abs() {
                        w = (f + 1, j, r, *v);
                    }
                }
            }
        }
        w
    }

    /// The relative error of joint `j`, rotation `r`, per frame (frame numbers from 1).
    pub fn series(&self, j: usize, r: usize) -> Vec<(f64, f64)> {
        self.rel
            .iter()
            .enumerate()
            .map(|(f, row)| ((f + 1) as f64, row[j][r]))
            .collect()
    }
}
