//! Shared helpers of the `cli_*` tests: run the built `um2as` binary, make trials with
//! genmark, write them with the core's writers.
#![allow(dead_code, missing_docs)] // each test binary uses a different part of this module

use std::path::{Path, PathBuf};
use std::process::Command;
use um2as_core::io::{c3d, csv_markers, tdc, trc};
use um2as_core::model::BodyModel;
use um2as_core::trial::Trial;
use um2as_genmark::motion::Motion;
use um2as_genmark::{demo, kinematics, skeleton};

/// What a run of the binary gave.
#[derive(Debug)]
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

impl Run {
    /// The one line on standard error, asserting there is exactly one.
    pub fn one_line_error(&self) -> &str {
        let lines: Vec<&str> = self.stderr.lines().collect();
        assert_eq!(
            lines.len(),
            1,
            "expected one line on stderr, got: {}",
            self.stderr
        );
        lines[0]
    }
}

/// Runs `um2as` with `args` in `dir` (with standard error not a terminal, so no progress).
pub fn um2as_in(dir: &Path, args: &[&str]) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_um2as"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the um2as binary runs");
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// Runs `um2as` with `args` in the current folder.
pub fn um2as(args: &[&str]) -> Run {
    um2as_in(Path::new("."), args)
}

/// A path as an argument.
pub fn arg(p: &Path) -> &str {
    p.to_str().expect("test paths are UTF-8")
}

/// `seconds` of the demo's gait motion of the whole-body model at 100 Hz: model, truth,
/// markers (mm).
pub fn gait(seconds: f64) -> (BodyModel, Motion, Trial) {
    let model = um2as_core::model::builtin::whole_body();
    let sk = skeleton::whole_body(&skeleton::Anthropometry::from_height(1.75));
    let motion = demo::gait_motion(seconds, 100.0);
    let trial = kinematics::generate(&model, &sk, &motion).expect("the demo fits its model");
    (model, motion, trial)
}

/// Writes a trial with the core writer of the path's extension.
pub fn write_trial(trial: &Trial, path: &Path) {
    let mut bytes = Vec::new();
    match path.extension().and_then(|e| e.to_str()) {
        Some("tdc") => tdc::write(trial, &mut bytes).unwrap(),
        Some("trc") => trc::write(trial, "t.trc", &mut bytes).unwrap(),
        Some("csv") => csv_markers::write(trial, &mut bytes).unwrap(),
        Some("c3d") => c3d::write(&mut bytes, trial).unwrap(),
        other => panic!("no writer for {other:?}"),
    }
    std::fs::write(path, bytes).unwrap();
}

/// Replaces field `field` (from 1, tab- or comma-separated) of line `line` (from 1).
pub fn break_field(path: &Path, line: usize, field: usize, with: &str) {
    let text = std::fs::read_to_string(path).unwrap();
    let sep = if text.lines().next().unwrap_or("").contains('\t') {
        '\t'
    } else {
        ','
    };
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let mut fields: Vec<String> = lines[line - 1].split(sep).map(str::to_owned).collect();
    fields[field - 1] = with.to_owned();
    lines[line - 1] = fields.join(&sep.to_string());
    std::fs::write(path, lines.join("\n") + "\n").unwrap();
}

/// The names of the files in a folder, sorted.
pub fn names_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Asserts that an angle table equals the truth for the given joint ids, within `tol_deg`.
pub fn assert_angles_match(
    table: &um2as_core::angle_table::AngleTable,
    motion: &Motion,
    ids: &[&str],
    tol_deg: f64,
) {
    assert_eq!(table.frames(), motion.frames());
    for (k, id) in ids.iter().enumerate() {
        assert_eq!(table.columns[k].id, *id);
        let j = motion.column(id).expect("the truth has the joint");
        for f in 0..motion.frames() {
            let got = table.angles(f, k).to_degrees();
            let want = motion.get(f, j).map(f64::to_degrees);
            for r in 0..3 {
                assert!(
                    (got[r] - want[r]).abs() <= tol_deg,
                    "{id} frame {f} rotation {r}: {} vs {}",
                    got[r],
                    want[r]
                );
            }
        }
    }
}

/// A temporary folder for one test.
pub fn temp() -> tempfile::TempDir {
    tempfile::TempDir::new().unwrap()
}

/// `dir/name`.
pub fn at(dir: &tempfile::TempDir, name: &str) -> PathBuf {
    dir.path().join(name)
}
