//! Writes the seed corpus, `fuzz/corpus/<target>/<name>`, from `um2as_fuzz::seeds::all()`.
//! Run from `fuzz/`: `cargo run --example make_corpus` (the script does).

fn main() -> std::io::Result<()> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus");
    for (target, name, bytes) in um2as_fuzz::seeds::all() {
        let dir = root.join(target);
        std::fs::create_dir_all(&dir)?;
        std::fs::write(dir.join(format!("seed_{name}")), bytes)?;
    }
    Ok(())
}
