//! One frame of the whole window with a 1 M-frame trial loaded and analysed, run headlessly:
//! egui's `Context::run_ui` with the app's UI function and no renderer, playing (so the
//! figure, the cursor and the plots change every frame). Prints the median time per frame of
//! the UI pass, and of the UI pass plus egui's tessellation (what a renderer would get).
//!
//! `cargo bench -p um2as-app --bench ui_frame`; `UM2AS_BENCH_FRAMES=100000` for a smaller trial.
//! Target: under 16 ms per frame (60 Hz).

#![allow(clippy::print_stdout)] // a benchmark reports on stdout

use std::time::{Duration, Instant};
use um2as_app::gui::{App, Session, Settings, Source};
use um2as_core::trial::Trial;

/// The demo's 600 frames repeated to `frames` frames (the motion is smooth; the seam is one
/// jump every 6 s, which changes nothing about the cost).
fn big_trial(frames: usize) -> (um2as_core::model::BodyModel, Trial) {
    let (model, demo) = um2as_genmark::demo::gait_trial();
    let one = demo.positions();
    let per = 3 * demo.markers();
    let mut xyz = Vec::with_capacity(frames * per);
    while xyz.len() < frames * per {
        let take = (frames * per - xyz.len()).min(one.len());
        xyz.extend_from_slice(&one[..take]);
    }
    let trial = Trial::new(demo.labels().to_vec(), demo.rate_hz(), demo.unit(), xyz)
        .expect("same layout as the demo");
    (model, trial)
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn input(k: usize) -> egui::RawInput {
    egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(1280.0, 800.0),
        )),
        time: Some(k as f64 / 60.0),
        predicted_dt: 1.0 / 60.0,
        ..Default::default()
    }
}

fn main() {
    let frames: usize = std::env::var("UM2AS_BENCH_FRAMES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let t = Instant::now();
    let (model, trial) = big_trial(frames);
    let made = t.elapsed();
    let t = Instant::now();
    let session = Session::new(
        Source::Memory(format!("{frames} frames")),
        trial,
        Some(model),
    );
    let mut app = App::with_session(Settings::default(), session);
    let analysed = app.analysed().expect("the trial fits the whole-body model");
    let (joints, rows) = (analysed.table.columns.len(), analysed.table.frames());
    println!(
        "trial: {frames} frames ({made:.1?}); analysed {joints} joints × {rows} frames in {:.1?}",
        t.elapsed()
    );

    let ctx = egui::Context::default();
    let ppp = 1.0;
    for k in 0..30 {
        let _ = ctx.run_ui(input(k), |ui| app.frame_ui(ui));
    }
    let (mut ui_only, mut with_tess) = (Vec::new(), Vec::new());
    for k in 30..330 {
        let t = Instant::now();
        let out = ctx.run_ui(input(k), |ui| app.frame_ui(ui));
        let ui = t.elapsed();
        let prims = ctx.tessellate(out.shapes, ppp);
        with_tess.push(t.elapsed());
        ui_only.push(ui);
        std::hint::black_box(prims);
    }
    assert!(app.playback().is_playing() && !app.plotted().is_empty());
    let points: usize = app.plotted().iter().map(|s| s.points).sum();
    println!(
        "plotted: {} series, {points} points after decimation",
        app.plotted().len()
    );
    println!(
        "median frame: UI pass {:.2?}, UI pass + tessellation {:.2?} (target < 16 ms)",
        median(ui_only),
        median(with_tess)
    );
}
