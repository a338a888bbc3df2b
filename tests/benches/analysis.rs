//! Markers → joint angles in memory on generated gait-like trials: joint-frames per second,
//! on one thread and on all cores. Two models: the thesis's (22 markers, 8 joints: the
//! configuration issue #6 sets its target on) and the whole-body one (36 markers, 14 joints).
//!
//! ```text
//! cargo bench -p um2as-tests --bench analysis             # 100 000 frames
//! UM2AS_BENCH_SECONDS=10000 cargo bench -p um2as-tests --bench analysis   # 1 M frames
//! UM2AS_BENCH_MODEL=thesis cargo bench -p um2as-tests --bench analysis    # one model
//! UM2AS_BENCH_RUNS=50 UM2AS_BENCH_ONE_THREAD=1 …        # for a profiler: many runs, 1 thread
//! ```

use std::time::Instant;
use um2as_core::analysis::{
    Selection, analyse, analyse_into, analyse_parallel, analyse_parallel_into,
};
use um2as_core::model::builtin;
use um2as_genmark::demo::gait_motion_for;

#[allow(clippy::print_stdout)] // a benchmark reports on stdout
fn main() {
    let seconds = std::env::var("UM2AS_BENCH_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000.0);
    let only = std::env::var("UM2AS_BENCH_MODEL").ok();
    let runs: usize = std::env::var("UM2AS_BENCH_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let one_thread = std::env::var_os("UM2AS_BENCH_ONE_THREAD").is_some();
    for name in ["thesis", "whole-body"] {
        if only.as_deref().is_some_and(|o| o != name) {
            continue;
        }
        let model = builtin::by_name(name).expect("a built-in model");
        let motion = gait_motion_for(&model, seconds, 100.0).expect("a model of the demo's joints");
        let trial = um2as_tests::markers(&model, &motion);
        let sel = Selection::all(&model);
        let jf = (trial.frames() * model.joints.len()) as f64;
        // Each way, with a fresh table per run (as `analyse` returns it) and into one table
        // reused from run to run (`analyse_into`: no allocation, no first touch of its pages).
        let ways = [
            (
                "1 thread",
                analyse as fn(&_, &_, &_) -> _,
                analyse_into as fn(&_, &_, &_, &mut _) -> _,
            ),
            ("all cores", analyse_parallel, analyse_parallel_into),
        ];
        for (what, fresh, into) in &ways[..if one_thread { 1 } else { 2 }] {
            let mut reused = fresh(&trial, &model, &sel).unwrap();
            for table in ["fresh table", "reused table"] {
                let mut times = Vec::new();
                for _ in 0..runs.max(1) {
                    let t = Instant::now();
                    if table == "fresh table" {
                        let made = fresh(&trial, &model, &sel).unwrap();
                        times.push(t.elapsed().as_secs_f64());
                        std::hint::black_box(made);
                    } else {
                        into(&trial, &model, &sel, &mut reused).unwrap();
                        times.push(t.elapsed().as_secs_f64());
                        std::hint::black_box(&reused);
                    }
                }
                times.sort_by(f64::total_cmp);
                let median = times[times.len() / 2];
                println!(
                    "{name}, {what}, {table}: {} frames × {} joints, median {median:.3} s, {:.2} M joint-frames/s",
                    trial.frames(),
                    model.joints.len(),
                    jf / median / 1e6
                );
            }
        }
    }
}
