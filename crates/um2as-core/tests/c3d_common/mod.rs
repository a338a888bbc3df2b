//! Shared by the `c3d_*` tests: where the Sample01 files are, and a builder of hand-made
//! C3D files that is independent of the crate's writer (Intel byte order).
#![allow(dead_code, clippy::print_stderr)] // each test file uses a part; skips print why

use std::path::PathBuf;

/// The folder of the c3d.org Sample01 files, or `None` (with a message) if it is absent.
pub fn sample_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/c3d-sample01"
    ));
    if dir.join("Eb015pi.c3d").is_file() {
        Some(dir)
    } else {
        eprintln!("skipping: {} not found", dir.display());
        None
    }
}

/// The bytes of one Sample01 file (`code` is `pi`, `pr`, `vi`, `vr`, `si` or `sr`).
pub fn sample(code: &str) -> Option<Vec<u8>> {
    let dir = sample_dir()?;
    Some(std::fs::read(dir.join(format!("Eb015{code}.c3d"))).expect("readable sample file"))
}

/// A parameter value for [`Builder`].
#[derive(Clone, Debug)]
pub enum Value {
    /// Type 2, with dimensions.
    Int(Vec<u8>, Vec<i16>),
    /// Type 4, with dimensions.
    Float(Vec<u8>, Vec<f32>),
    /// Type −1 as `[width, n]`, each string padded with `pad` to `width` bytes.
    Texts(u8, u8, Vec<Vec<u8>>),
    /// Type −1 as `[len]`.
    Text(Vec<u8>),
    /// Any type byte and raw data, with dimensions.
    Raw(i8, Vec<u8>, Vec<u8>),
}

/// A scalar 16-bit integer.
pub fn int(v: i16) -> Value {
    Value::Int(vec![], vec![v])
}

/// A scalar real.
pub fn float(v: f32) -> Value {
    Value::Float(vec![], vec![v])
}

/// A single string.
pub fn text(s: &str) -> Value {
    Value::Text(s.as_bytes().to_vec())
}

/// Strings of `width` bytes padded with spaces.
pub fn texts(width: u8, strings: &[&str]) -> Value {
    Value::Texts(
        width,
        b' ',
        strings.iter().map(|s| s.as_bytes().to_vec()).collect(),
    )
}

/// A hand-made Intel C3D file: header fields, parameters (groups made as first named) and raw
/// data bytes.
#[derive(Clone, Debug)]
pub struct Builder {
    pub processor: u8,
    pub points: u16,
    pub analog_total: u16,
    pub analog_samples: u16,
    pub first: u16,
    pub last: u16,
    pub scale: f32,
    pub rate: f32,
    pub params: Vec<(String, String, Value)>,
    pub data: Vec<u8>,
    /// Override of the parameter section's declared block count.
    pub blocks: Option<u8>,
    /// Override of header word 9.
    pub data_block: Option<u16>,
    /// Header events (label, seconds).
    pub header_events: Vec<(&'static str, f32)>,
}

impl Builder {
    /// `points` points, `frames` frames at 100 Hz, float storage, mm, with the standard
    /// parameters set consistently; labels `M1`, `M2`, …; no data yet.
    pub fn float(points: u16, frames: u16) -> Self {
        let labels: Vec<String> = (1..=points).map(|i| format!("M{i}")).collect();
        let labels: Vec<&str> = labels.iter().map(|s| &s[..]).collect();
        let mut b = Self {
            processor: 84,
            points,
            analog_total: 0,
            analog_samples: 0,
            first: 1,
            last: frames,
            scale: -0.1,
            rate: 100.0,
            params: Vec::new(),
            data: Vec::new(),
            blocks: None,
            data_block: None,
            header_events: Vec::new(),
        };
        b.set("POINT", "USED", int(points as i16));
        b.set("POINT", "FRAMES", int(frames as i16));
        b.set("POINT", "SCALE", float(-0.1));
        b.set("POINT", "RATE", float(100.0));
        b.set("POINT", "UNITS", text("mm"));
        b.set("POINT", "LABELS", texts(4, &labels));
        b.set("ANALOG", "USED", int(0));
        b
    }

    /// Sets (or adds) a parameter.
    pub fn set(&mut self, group: &str, name: &str, value: Value) -> &mut Self {
        match self
            .params
            .iter_mut()
            .find(|(g, n, _)| g == group && n == name)
        {
            Some(p) => p.2 = value,
            None => self.params.push((group.into(), name.into(), value)),
        }
        self
    }

    /// Removes a parameter.
    pub fn remove(&mut self, group: &str, name: &str) -> &mut Self {
        self.params.retain(|(g, n, _)| !(g == group && n == name));
        self
    }

    /// Appends one float frame of points `(x, y, z, residual word)`.
    pub fn float_frame(&mut self, points: &[[f32; 4]]) -> &mut Self {
        for p in points {
            p.iter()
                .for_each(|v| self.data.extend_from_slice(&v.to_le_bytes()));
        }
        self
    }

    /// Appends `n` frames of `points` present points at (1, 2, 3), residual word 0.
    pub fn simple_frames(&mut self, n: usize) -> &mut Self {
        let frame = vec![[1.0, 2.0, 3.0, 0.0]; self.points as usize];
        (0..n).for_each(|_| {
            self.float_frame(&frame);
        });
        self
    }

    /// The file's bytes.
    pub fn build(&self) -> Vec<u8> {
        let section = self.section();
        let blocks = section.len() / 512;
        let mut h = vec![0u8; 512];
        h[0] = 2;
        h[1] = 0x50;
        let mut word = |at: usize, v: u16| h[at..at + 2].copy_from_slice(&v.to_le_bytes());
        word(2, self.points);
        word(4, self.analog_total);
        word(6, self.first);
        word(8, self.last);
        word(16, self.data_block.unwrap_or(2 + blocks as u16));
        word(18, self.analog_samples);
        if !self.header_events.is_empty() {
            word(298, 12345);
            word(300, self.header_events.len() as u16);
        }
        h[12..16].copy_from_slice(&self.scale.to_le_bytes());
        h[20..24].copy_from_slice(&self.rate.to_le_bytes());
        for (i, (label, t)) in self.header_events.iter().enumerate() {
            h[304 + 4 * i..308 + 4 * i].copy_from_slice(&t.to_le_bytes());
            let mut l = label.as_bytes().to_vec();
            l.resize(4, b' ');
            h[396 + 4 * i..400 + 4 * i].copy_from_slice(&l);
        }
        let mut out = h;
        out.extend(section);
        out.extend_from_slice(&self.data);
        out.resize(out.len().div_ceil(512) * 512, 0);
        out
    }

    fn section(&self) -> Vec<u8> {
        let mut groups: Vec<String> = Vec::new();
        for (g, _, _) in &self.params {
            if !groups.contains(g) {
                groups.push(g.clone());
            }
        }
        let mut records: Vec<Vec<u8>> = Vec::new();
        for (i, g) in groups.iter().enumerate() {
            records.push(record(-(i as i8 + 1), g, &[0]));
        }
        for (g, n, v) in &self.params {
            let id = groups.iter().position(|x| x == g).unwrap() as i8 + 1;
            let (kind, dims, data) = encode(v);
            let mut body = vec![kind as u8, dims.len() as u8];
            body.extend(&dims);
            body.extend(data);
            body.push(0);
            records.push(record(id, n, &body));
        }
        let mut s = vec![1, 0x50, 0, self.processor];
        for r in records {
            s.extend(r);
        }
        s.extend([0, 0]);
        let blocks = s.len().div_ceil(512);
        s[2] = self.blocks.unwrap_or(blocks as u8);
        s.resize(blocks * 512, 0);
        s
    }
}

fn record(id: i8, name: &str, body: &[u8]) -> Vec<u8> {
    let mut r = vec![name.len() as u8, id as u8];
    r.extend(name.as_bytes());
    r.extend(((2 + body.len()) as i16).to_le_bytes());
    r.extend(body);
    r
}

fn encode(v: &Value) -> (i8, Vec<u8>, Vec<u8>) {
    match v {
        Value::Int(d, x) => (
            2,
            d.clone(),
            x.iter().flat_map(|v| v.to_le_bytes()).collect(),
        ),
        Value::Float(d, x) => (
            4,
            d.clone(),
            x.iter().flat_map(|v| v.to_le_bytes()).collect(),
        ),
        Value::Text(s) => (-1, vec![s.len() as u8], s.clone()),
        Value::Texts(w, pad, strings) => {
            let mut data = Vec::new();
            for s in strings {
                let mut s = s.clone();
                s.resize(*w as usize, *pad);
                data.extend(s);
            }
            (-1, vec![*w, strings.len() as u8], data)
        }
        Value::Raw(kind, d, data) => (*kind, d.clone(), data.clone()),
    }
}
