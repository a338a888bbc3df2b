//! Markers → joint angles in memory, the thesis model's 8 joints on a generated gait-like
//! trial: joint-frames per second, single thread. Run with `cargo bench -p um2as-tests`.

use std::time::Instant;
use um2as_core::analysis::{Selection, analyse, analyse_parallel};
use um2as_core::model::builtin;
use um2as_genmark::demo::gait_motion;

#[allow(clippy::print_stdout)] // a benchmark reports on stdout
fn main() {
    let frames_s = std::env::var("UM2AS_BENCH_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000.0);
    let model = builtin::whole_body();
    let motion = gait_motion(frames_s, 100.0);
    let trial = um2as_tests::markers(&model, &motion);
    let sel = Selection::all(&model);
    let jf = (trial.frames() * model.joints.len()) as f64;
    for (what, run) in [
        ("analyse, 1 thread", analyse as fn(&_, &_, &_) -> _),
        ("analyse_parallel, all cores", analyse_parallel),
    ] {
        let mut times = Vec::new();
        for _ in 0..5 {
            let t = Instant::now();
            let table = run(&trial, &model, &sel).unwrap();
            times.push(t.elapsed().as_secs_f64());
            std::hint::black_box(table);
        }
        times.sort_by(f64::total_cmp);
        println!(
            "{what}: {} frames × {} joints, median {:.3} s, {:.2} M joint-frames/s",
            trial.frames(),
            model.joints.len(),
            times[2],
            jf / times[2] / 1e6
        );
    }
}
