//! The command line's pipeline, step by step, on a generated 1 M-frame whole-body trial (and,
//! for the analysis, a thesis-model trial of as many frames: the issue's 22 markers, 8 joints):
//! markers → joint angles in memory, trial parsing (TDC, CSV, TRC, C3D), angle CSV writing,
//! 2-camera triangulation, 8-camera calibration. Plain `Instant` loops, median of a few runs.
//!
//! ```text
//! cargo bench -p um2as-app --bench cli_pipeline                  # 1 M frames
//! cargo bench -p um2as-app --bench cli_pipeline -- --frames 100000
//! cargo bench -p um2as-app --bench cli_pipeline -- --write-trial trial.csv   # for scripts/perf.sh
//! cargo bench -p um2as-app --bench cli_pipeline -- --only triangulation   # one step
//! ```
//!
//! `--only <step>` runs one step: `analysis`, `parsing`, `triangulation` or `calibration`.
//!
//! Each result is printed as a line `RESULT <key> <value> <unit> <what>` (parsed by
//! `scripts/perf.sh`), after a human-readable line.
#![allow(clippy::print_stdout, clippy::print_stderr)] // a benchmark's job is to print its figures

use std::hint::black_box;
use std::time::{Duration, Instant};
use um2as_core::analysis::{
    AnalysisError, Selection, analyse, analyse_into, analyse_parallel, analyse_parallel_into,
};
use um2as_core::angle_table::AngleTable;
use um2as_core::dlt::{self, ControlPoint};
use um2as_core::io::{angles_csv, c3d, csv_markers, tdc, trc};
use um2as_core::model::{BodyModel, builtin};
use um2as_core::reconstruct::{reconstruct, reconstruct_into};
use um2as_core::trial::Trial;
use um2as_genmark::cameras::{self, Imaging, Rig};
use um2as_genmark::rng::Rng;
use um2as_genmark::{demo, kinematics, skeleton};

struct Options {
    frames: usize,
    runs: usize,
    write_trial: Option<std::path::PathBuf>,
    /// Run only this step (`None`: all of them).
    only: Option<String>,
}

impl Options {
    /// Whether the step named `step` is to run.
    fn runs_step(&self, step: &str) -> bool {
        self.only.as_deref().is_none_or(|only| only == step)
    }
}

fn options() -> Options {
    let mut o = Options {
        frames: 1_000_000,
        runs: 3,
        write_trial: None,
        only: None,
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--frames" => o.frames = args.next().and_then(|v| v.parse().ok()).unwrap_or(o.frames),
            "--runs" => {
                o.runs = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .unwrap_or(o.runs)
                    .max(1)
            }
            "--write-trial" => o.write_trial = args.next().map(Into::into),
            "--only" => o.only = args.next(),
            _ => {} // `cargo bench` passes `--bench`
        }
    }
    o
}

/// The median time of `runs` calls, after one untimed warm-up call (as criterion warms up).
/// Each result is dropped after its time is taken (as criterion's `iter_with_large_drop`
/// does): freeing a big result is the caller's cost, not the call's.
///
/// The warm-up matters on a VM whose host takes back the memory a guest frees: the first
/// call after another step freed gigabytes had its output pages backed again by the host
/// (on 1 M frames, the first format parsed measured 180–210 MB/s where the next ones, the
/// same parser, measured 290–390).
fn median<T>(runs: usize, mut f: impl FnMut() -> T) -> Duration {
    drop(black_box(f()));
    let mut times: Vec<Duration> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            let result = black_box(f());
            let took = t.elapsed();
            drop(result);
            took
        })
        .collect();
    times.sort();
    times[times.len() / 2]
}

fn report(key: &str, value: f64, unit: &str, what: &str) {
    println!("{what:<52} {value:>12.3} {unit}");
    println!("RESULT {key} {value} {unit} {what}");
}

/// `frames` of the demo's gait at 100 Hz on a built-in model whose joints the demo has.
fn gait_trial(model: &BodyModel, frames: usize) -> Trial {
    let sk = skeleton::for_model(model, &skeleton::Anthropometry::from_height(1.75))
        .expect("a built-in model");
    let motion = demo::gait_motion_for(model, frames as f64 / 100.0, 100.0)
        .expect("a model of the demo's joints");
    kinematics::generate(model, &sk, &motion).expect("the demo fits its model")
}

fn main() {
    let o = options();
    let t = Instant::now();
    let trial = gait_trial(&builtin::whole_body(), o.frames);
    eprintln!(
        "generated {} frames × {} markers in {:.1} s",
        trial.frames(),
        trial.markers(),
        t.elapsed().as_secs_f64()
    );
    if let Some(path) = &o.write_trial {
        let mut bytes = Vec::new();
        csv_markers::write(&trial, &mut bytes).expect("writing to memory");
        std::fs::write(path, &bytes).expect("writing the trial");
        report(
            "trial_bytes",
            bytes.len() as f64,
            "B",
            "trial CSV file size",
        );
        report(
            "trial_memory",
            (trial.positions().len() * 8) as f64,
            "B",
            "trial in memory (positions)",
        );
        return;
    }
    let frames = trial.frames() as f64;
    let marker_frames = frames * trial.markers() as f64;
    report("frames", frames, "frames", "trial frames");
    report(
        "markers",
        trial.markers() as f64,
        "markers",
        "trial markers",
    );
    if o.runs_step("analysis") {
        analysis(&trial, o.runs);
    }
    if o.runs_step("parsing") {
        parsing(&trial, o.runs, marker_frames);
    }
    if o.runs_step("triangulation") {
        triangulation(&trial, o.runs, marker_frames);
    }
    if o.runs_step("calibration") {
        calibration();
    }
}

fn analysis(trial: &Trial, runs: usize) {
    // The thesis model: 22 markers, 8 joints, the configuration of issue #6's target.
    let thesis = builtin::thesis();
    let thesis_trial = gait_trial(&thesis, trial.frames());
    analysis_speed(&thesis_trial, &thesis, runs, ("", "thesis model"));
    drop(thesis_trial);
    let model = builtin::whole_body();
    analysis_speed(trial, &model, runs, ("_whole_body", "whole-body model"));
    let selection = Selection::all(&model);
    let table = analyse(trial, &model, &selection).expect("the trial fits");
    let mut out = Vec::new();
    angles_csv::write(&table, 1, &mut out).expect("writing to memory");
    let capacity = out.len();
    // One thread: the writer formats and writes on the calling thread, in turn.
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool");
    let d = one.install(|| {
        median(runs, || {
            out.clear();
            angles_csv::write(&table, 1, &mut out).expect("writing to memory");
        })
    });
    report(
        "angles_csv_write",
        capacity as f64 / d.as_secs_f64() / 1e6,
        "MB/s",
        "angle CSV write, 1 thread (angles_csv::write)",
    );
    // All cores, as the command line writes: blocks formatted on the pool while the previous
    // ones are written.
    let d = median(runs, || {
        out.clear();
        angles_csv::write(&table, 1, &mut out).expect("writing to memory");
    });
    report(
        "angles_csv_write_parallel",
        capacity as f64 / d.as_secs_f64() / 1e6,
        "MB/s",
        "angle CSV write, all cores (angles_csv::write)",
    );
    report(
        "angles_csv_bytes",
        capacity as f64 / 1e6,
        "MB",
        "angle CSV size",
    );
}

fn parsing(trial: &Trial, runs: usize, marker_frames: f64) {
    let mut text = Vec::new();
    tdc::write(trial, &mut text).expect("writing to memory");
    let d = median(runs, || tdc::parse(&text).expect("reads back"));
    report(
        "tdc_parse",
        text.len() as f64 / d.as_secs_f64() / 1e6,
        "MB/s",
        "TDC parse (tdc::parse)",
    );
    text.clear();
    csv_markers::write(trial, &mut text).expect("writing to memory");
    let options = csv_markers::ReadOptions::default();
    let d = median(runs, || {
        csv_markers::parse(&text, &options).expect("reads back")
    });
    report(
        "csv_parse",
        text.len() as f64 / d.as_secs_f64() / 1e6,
        "MB/s",
        "CSV markers parse (csv_markers::parse)",
    );
    report(
        "csv_parse_s",
        d.as_secs_f64(),
        "s",
        "CSV markers parse, whole trial",
    );
    // What `um2as angles trial.csv` does: the streaming reader, in blocks, its rows parsed on
    // the rayon pool.
    let d = median(runs, || {
        csv_markers::read(&text[..], &options).expect("reads back")
    });
    report(
        "csv_read",
        text.len() as f64 / d.as_secs_f64() / 1e6,
        "MB/s",
        "CSV markers streaming read, all cores (csv_markers::read)",
    );
    text.clear();
    trc::write(trial, "bench.trc", &mut text).expect("writing to memory");
    let d = median(runs, || trc::parse(&text).expect("reads back"));
    report(
        "trc_parse",
        text.len() as f64 / d.as_secs_f64() / 1e6,
        "MB/s",
        "TRC parse (trc::parse)",
    );
    text.clear();
    c3d::write(&mut text, trial).expect("writing to memory");
    let d = median(runs, || c3d::parse(&text).expect("reads back"));
    report(
        "c3d_read",
        marker_frames / d.as_secs_f64() / 1e6,
        "M marker-frames/s",
        "C3D read (c3d::parse)",
    );
    report(
        "c3d_read_mb",
        text.len() as f64 / d.as_secs_f64() / 1e6,
        "MB/s",
        "C3D read (c3d::parse)",
    );
}

/// Markers → joint angles of every joint of `model`, on one thread and on all cores; keys
/// `analysis{suffix}` and `analysis_parallel{suffix}` for a fresh table per run (as `analyse`
/// returns it), `…_reused{suffix}` for one table reused from run to run (`analyse_into`: no
/// allocation and no first touch of the table's pages).
fn analysis_speed(trial: &Trial, model: &BodyModel, runs: usize, (suffix, name): (&str, &str)) {
    let selection = Selection::all(model);
    let joint_frames = trial.frames() as f64 * model.joints.len() as f64;
    type Analyse = fn(&Trial, &BodyModel, &Selection) -> Result<AngleTable, AnalysisError>;
    type Into = fn(&Trial, &BodyModel, &Selection, &mut AngleTable) -> Result<(), AnalysisError>;
    let ways: [(&str, Analyse, Into, &str); 2] = [
        ("analysis", analyse, analyse_into, "1 thread"),
        (
            "analysis_parallel",
            analyse_parallel,
            analyse_parallel_into,
            "all cores",
        ),
    ];
    let rate = |d: Duration| joint_frames / d.as_secs_f64() / 1e6;
    for (key, fresh, into, what) in ways {
        let d = median(runs, || {
            fresh(trial, model, &selection).expect("the trial fits")
        });
        report(
            &format!("{key}{suffix}"),
            rate(d),
            "M joint-frames/s",
            &format!("markers -> joint angles, {name} ({what}, fresh table)"),
        );
        let mut table = fresh(trial, model, &selection).expect("the trial fits");
        let d = median(runs, || {
            into(trial, model, &selection, &mut table).expect("the trial fits");
        });
        black_box(&table);
        report(
            &format!("{key}_reused{suffix}"),
            rate(d),
            "M joint-frames/s",
            &format!("markers -> joint angles, {name} ({what}, reused table)"),
        );
    }
}

fn triangulation(trial: &Trial, runs: usize, marker_frames: f64) {
    let cams = cameras::place(&Rig::default());
    let views: Vec<_> = cams
        .iter()
        .enumerate()
        .map(|(k, c)| cameras::views(&c.camera, trial, &Imaging::default(), k as u64))
        .collect();
    let cameras: Vec<_> = cams.iter().map(|c| c.camera).collect();
    let d = median(runs, || {
        reconstruct(&cameras, &views, trial.unit()).expect("two consistent views")
    });
    report(
        "triangulation",
        marker_frames / d.as_secs_f64() / 1e6,
        "M marker-frames/s",
        "2-camera triangulation (reconstruct, 1 thread)",
    );
    let mut rec = reconstruct(&cameras, &views, trial.unit()).expect("two consistent views");
    let d = median(runs, || {
        reconstruct_into(&cameras, &views, trial.unit(), &mut rec).expect("two consistent views");
    });
    black_box(&rec);
    report(
        "triangulation_reused",
        marker_frames / d.as_secs_f64() / 1e6,
        "M marker-frames/s",
        "2-camera triangulation (reconstruct_into, reused output)",
    );
}

fn calibration() {
    let rig = Rig {
        cameras: 8,
        ..Rig::default()
    };
    let object = cameras::calibration_object(rig.target);
    let mut rng = Rng::new(7);
    let noise = Imaging {
        pixel_noise: 0.3,
        ..Imaging::default()
    };
    let sets: Vec<Vec<ControlPoint>> = cameras::place(&rig)
        .iter()
        .map(|c| {
            let image = cameras::image_points(&c.camera, &object, &noise, &mut rng);
            object
                .iter()
                .zip(image)
                .map(|((_, w), (_, i))| ControlPoint {
                    world: *w,
                    image: i,
                })
                .collect()
        })
        .collect();
    let d = median(101, || {
        sets.iter()
            .map(|s| dlt::calibrate(s).expect("a 3-D object").rms_px)
            .sum::<f64>()
    });
    report(
        "calibration_8",
        d.as_secs_f64() * 1e3,
        "ms",
        "8-camera calibration, 27 points each (dlt::calibrate)",
    );
}
