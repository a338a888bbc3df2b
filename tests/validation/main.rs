//! Generates `docs/VALIDATION.md` and `docs/validation/*.png` (issue 3): the thesis's TEST8
//! experiment beside ours, per-joint error plots like its Appendix D, and a Monte-Carlo noise
//! study of the one-side marker set. Deterministic: every random number comes from a fixed seed.
//!
//! ```sh
//! cargo run --release -p um2as-tests --bin validation
//! ```

mod atomic;
mod figures;
mod machine;
mod noise_reading;
mod noise_report;
mod noise_study;
mod plot;
mod report;
mod stats;
mod test8_paths;

use noise_study::Source;
use std::error::Error;
use std::path::PathBuf;
use std::time::Instant;

/// Marker noise levels, mm.
const MARKER_MM: [f64; 5] = [0.25, 0.5, 1.0, 2.0, 4.0];
/// Pixel noise levels, px.
const PIXEL_PX: [f64; 5] = [0.1, 0.25, 0.5, 1.0, 2.0];

/// The workspace's `docs/` folder.
fn docs() -> PathBuf {
    let tests = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    tests.parent().unwrap_or(tests).join("docs")
}

#[allow(clippy::print_stdout)] // a report generator: it tells the user what it wrote
fn main() -> Result<(), Box<dyn Error>> {
    let start = Instant::now();
    let dir = docs().join("validation");
    std::fs::create_dir_all(&dir)?;
    plot::register_font()?;
    let runs: Vec<_> = test8_paths::Path::ALL
        .into_iter()
        .map(test8_paths::run)
        .collect();
    let precision: Vec<_> = test8_paths::Path::PRECISION
        .into_iter()
        .map(test8_paths::run)
        .collect();
    for (j, id) in um2as_core::model::builtin::THESIS_JOINTS
        .iter()
        .map(|j| j.0)
        .enumerate()
    {
        let path = dir.join(format!("test8_{id}.png"));
        plot::save(&figures::test8_joint(&runs, j), &path)?;
        println!("wrote {}", path.display());
    }
    let mut studies = Vec::new();
    for (source, levels) in [
        (Source::Markers, MARKER_MM),
        (Source::Pixels(2), PIXEL_PX),
        (Source::Pixels(4), PIXEL_PX),
    ] {
        let t = Instant::now();
        let study = noise_study::run(source, &levels);
        let path = dir.join(format!("{}.png", source.stem()));
        plot::save(&figures::noise(&study), &path)?;
        println!(
            "wrote {} ({:.1} s)",
            path.display(),
            t.elapsed().as_secs_f64()
        );
        studies.push(study);
    }
    let machine = machine::describe();
    let text = report::markdown(
        &machine,
        &runs,
        &precision,
        &studies,
        start.elapsed().as_secs_f64(),
    );
    let out = docs().join("VALIDATION.md");
    atomic::write(&out, text.as_bytes())?;
    println!(
        "wrote {} in {:.1} s",
        out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
