#![allow(missing_docs, clippy::print_stderr)]
mod c3d_common;
use std::time::Instant;
use um2as_core::io::c3d;
use um2as_core::{trial::Trial, units::LengthUnit};

#[test]
fn speed() {
    let (markers, frames) = (50usize, 40_000usize);
    let xyz: Vec<f64> = (0..markers * frames * 3).map(|i| if i % 97 == 0 { f64::NAN } else { (i % 4000) as f64 * 0.5 }).collect();
    let labels = (0..markers).map(|i| format!("M{i}")).collect();
    let trial = Trial::new(labels, 100.0, LengthUnit::Millimetre, xyz).unwrap();
    let mut bytes = Vec::new();
    let t = Instant::now();
    c3d::write(&mut bytes, &trial).unwrap();
    let w = t.elapsed().as_secs_f64();
    let n = 5;
    let t = Instant::now();
    for _ in 0..n { std::hint::black_box(c3d::parse(std::hint::black_box(&bytes)).unwrap()); }
    let s = t.elapsed().as_secs_f64() / n as f64;
    let mf = (markers * frames) as f64;
    eprintln!("float Intel {} MB: parse {:.1} ms = {:.1} M marker-frames/s; write {:.1} M/s", bytes.len() / 1_000_000, s * 1e3, mf / s / 1e6, mf / w / 1e6);
    for code in ["pi", "pr", "vi", "vr", "si", "sr"] {
        let b = c3d_common::sample(code).unwrap();
        let n = 300;
        let t = Instant::now();
        for _ in 0..n { std::hint::black_box(c3d::parse(std::hint::black_box(&b)).unwrap()); }
        let s = t.elapsed().as_secs_f64() / n as f64;
        eprintln!("Sample01 {code}: {:.3} ms = {:.1} M marker-frames/s (incl. 16 analog ch)", s * 1e3, 26.0 * 450.0 / s / 1e6);
    }
}

#[test]
fn fuzz() {
    let mut x: u64 = 12345;
    let mut next = || { x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407); x >> 11 };
    let samples: Vec<Vec<u8>> = ["pi", "pr", "vi", "vr", "si", "sr"].iter().map(|c| c3d_common::sample(c).unwrap()).collect();
    let t = Instant::now();
    let (mut ok, mut errs) = (0, std::collections::BTreeMap::<String, usize>::new());
    for i in 0..100_000u64 {
        let mut b = samples[(i % 6) as usize].clone();
        let edits = 1 + next() % 16;
        for _ in 0..edits {
            let at = if next() % 4 == 0 { next() as usize % b.len() } else { next() as usize % 5120 };
            b[at] = next() as u8;
        }
        if next() % 5 == 0 { let l = next() as usize % (b.len() + 1); b.truncate(l); }
        match c3d::parse(&b) {
            Ok(_) => ok += 1,
            Err(e) => *errs.entry(format!("{e:?}").split([' ', '{', '(']).next().unwrap().to_owned()).or_default() += 1,
        }
    }
    eprintln!("fuzz 100k in {:.1} s: ok {ok}, errors {errs:?}", t.elapsed().as_secs_f64());
}
