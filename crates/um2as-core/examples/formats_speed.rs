//! Throwaway speed measurement (deleted after use).
#![allow(missing_docs, clippy::print_stdout)]
use um2as_core::angle_table::{AngleColumn, AngleTable, Flags};
use um2as_core::io::{angles_csv, csv_markers, mot, tdc, trc};
use um2as_core::trial::Trial;
use um2as_core::units::LengthUnit;

fn rng(s: &mut u64) -> f64 {
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    (*s >> 11) as f64 / (1u64 << 53) as f64
}

/// CPU time of this thread (ns), robust to other processes' load.
fn cpu_ns() -> u64 {
    std::fs::read_to_string("/proc/thread-self/schedstat").unwrap().split_whitespace().next().unwrap().parse().unwrap()
}

fn time<T>(name: &str, bytes: usize, f: impl Fn() -> T) -> T {
    let mut best = f64::MAX;
    let mut out = None;
    for _ in 0..9 {
        let t = cpu_ns();
        let r = f();
        best = best.min((cpu_ns() - t) as f64 * 1e-9);
        out = Some(r);
    }
    println!("{name:40} {:8.1} MB/s ({:.1} MB in {:.3} s)", bytes as f64 / best / 1e6, bytes as f64 / 1e6, best);
    out.unwrap()
}

#[inline]
fn variant_b(s: &[u8], sep: u8, n: &mut f64) -> bool {
    let mut rest = s;
    loop {
        let end = rest.iter().position(|&b| b == sep).unwrap_or(rest.len());
        let field = &rest[..end];
        let f = match (field.first(), field.last()) {
            (Some(a), Some(b)) if a.is_ascii_whitespace() || b.is_ascii_whitespace() => um2as_core::io::text::trim(field),
            _ => field,
        };
        if !f.is_empty() {
            match fast_float2::parse::<f64, _>(f) {
                Ok(v) if v.is_finite() || (v.is_nan() && f.len() == 3) => *n += v,
                _ => return false,
            }
        }
        if end == rest.len() { return true; }
        rest = &rest[end + 1..];
    }
}

fn main() {
    let mut s = 0x9E3779B97F4A7C15u64;
    let (markers, frames) = (40, 60_000);
    for decimals in [None, Some(3)] {
        let xyz: Vec<f64> = (0..markers * frames * 3)
            .map(|k| {
                if (k / 3) % 37 == 5 { return f64::NAN; }
                let v = (rng(&mut s) - 0.5) * 4000.0;
                match decimals { Some(d) => (v * 10f64.powi(d)).round() / 10f64.powi(d), None => v }
            })
            .collect();
        let labels = (0..markers).map(|k| format!("M{k:02}")).collect();
        let trial = Trial::new(labels, 100.0, LengthUnit::Millimetre, xyz).unwrap();
        println!("-- markers, {} decimals", decimals.map_or("full".into(), |d| d.to_string()));
        let mut trc_b = Vec::new();
        trc::write(&trial, "x.trc", &mut trc_b).unwrap();
        let mut csv_b = Vec::new();
        csv_markers::write(&trial, &mut csv_b).unwrap();
        let mut tdc_b = Vec::new();
        tdc::write(&trial, &mut tdc_b).unwrap();
        time("trc write", trc_b.len(), || { let mut o = Vec::with_capacity(trc_b.len()); trc::write(&trial, "x.trc", &mut o).unwrap(); o.len() });
        time("csv write", csv_b.len(), || { let mut o = Vec::with_capacity(csv_b.len()); csv_markers::write(&trial, &mut o).unwrap(); o.len() });
        time("tdc write (baseline)", tdc_b.len(), || { let mut o = Vec::with_capacity(tdc_b.len()); tdc::write(&trial, &mut o).unwrap(); o.len() });
        time("raw ryu only (ceiling)", trc_b.len(), || { let mut o: Vec<u8> = Vec::with_capacity(trc_b.len()); let mut b = ryu::Buffer::new(); for v in trial.positions() { o.extend_from_slice(b.format(*v).as_bytes()); o.push(b'\t'); } o.len() });
        time("raw fast_float split only (ceiling)", trc_b.len(), || { let mut n = 0.0; for f in trc_b.split(|b| *b == b'\t' || *b == b'\n') { if let Ok(v) = fast_float2::parse::<f64, _>(f) { n += v; } } n });
        time("raw fields loop via Fields (ceiling)", trc_b.len(), || { let mut n = 0.0; for l in trc_b.split(|b| *b == b'\n').skip(6) { let mut f = um2as_core::io::text::Fields::new(l, b'\t', 1); while let Some(Ok(v)) = f.next_number() { n += v; } } n });
        time("variant B fields loop", trc_b.len(), || { let mut n = 0.0; for l in trc_b.split(|b| *b == b'\n').skip(6) { variant_b(l, b'\t', &mut n); } n });
        time("trc parse", trc_b.len(), || trc::parse(&trc_b).unwrap().trial.frames());
        time("csv parse", csv_b.len(), || csv_markers::parse(&csv_b, &Default::default()).unwrap().frames());
        time("tdc parse (baseline)", tdc_b.len(), || tdc::parse(&tdc_b).unwrap().frames());
    }
    let joints = 16;
    let frames = 200_000;
    let columns: Vec<AngleColumn> = (0..joints).map(|j| AngleColumn { id: format!("joint_{j}"), name: String::new(), short: String::new(), sequence: Default::default(), dofs: Default::default(), motions: Default::default() }).collect();
    let mut flags = Vec::new();
    let mut angles = Vec::new();
    for k in 0..frames * joints {
        if k % 53 == 0 { flags.push(Flags::MISSING_MARKER); angles.extend([f64::NAN; 3]); }
        else { flags.push(if k % 7 == 0 { Flags::NEAR_GIMBAL_LOCK } else { Flags::NONE }); for _ in 0..3 { angles.push((rng(&mut s) - 0.5) * 3.0); } }
    }
    let table = AngleTable::from_parts(columns, 10, 100.0, angles, flags);
    println!("-- angles");
    let mut a_b = Vec::new();
    angles_csv::write(&table, 1, &mut a_b).unwrap();
    let mut m_b = Vec::new();
    mot::write(&table, "x", &mut m_b).unwrap();
    time("angles csv write", a_b.len(), || { let mut o = Vec::with_capacity(a_b.len()); angles_csv::write(&table, 1, &mut o).unwrap(); o.len() });
    time("mot write", m_b.len(), || { let mut o = Vec::with_capacity(m_b.len()); mot::write(&table, "x", &mut o).unwrap(); o.len() });
    time("angles csv parse", a_b.len(), || angles_csv::parse(&a_b, &Default::default()).unwrap().table.frames());
    time("mot parse", m_b.len(), || mot::parse(&m_b).unwrap().rows());
}
