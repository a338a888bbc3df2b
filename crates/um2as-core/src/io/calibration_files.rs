//! Files of the calibration and reconstruction steps: cameras, control points and 2-D views.
//!
//! All are comma-separated text with one header row, numbers as the shortest decimal that reads
//! back exactly, missing values as empty fields:
//!
//! * **Camera** (`.camera.csv`): header `parameter,value`, then rows `L1,<value>` … `L11,<value>`.
//! * **3-D control points**: header `label,x,y,z`, one row per point.
//! * **2-D control points** (one file per camera): header `label,u,v`, one row per point; a
//!   point the camera does not see is left out or has empty u, v.
//! * **2-D views** (one file per camera): header `frame,time,<label>_u,<label>_v,…`, one row
//!   per frame.

use super::text::{TextError, TextErrorKind, lines, parse_number, push_number, shorten, trim};
use crate::dlt::Camera;
use crate::reconstruct::Views;
use std::io::Write;

fn split(l: &[u8]) -> Vec<&[u8]> {
    l.split(|b| *b == b',').map(trim).collect()
}

fn number(f: &[u8], line: usize, field: usize) -> Result<f64, TextError> {
    parse_number(f).ok_or_else(|| {
        TextError::at_field(
            line,
            field,
            TextErrorKind::NotANumber {
                found: shorten(&String::from_utf8_lossy(f)),
            },
        )
    })
}

fn expect_header(bytes: &[u8], want: &str) -> Result<(), TextError> {
    let (n, h) = lines(bytes).next().ok_or_else(|| {
        TextError::at(
            1,
            TextErrorKind::UnexpectedEnd {
                expected: format!("header '{want}'"),
            },
        )
    })?;
    let h = String::from_utf8_lossy(h);
    if h.trim() != want {
        return Err(TextError::at(
            n,
            TextErrorKind::Header {
                expected: format!("'{want}'"),
                found: shorten(&h),
            },
        ));
    }
    Ok(())
}

fn rows(
    bytes: &[u8],
    fields: usize,
) -> impl Iterator<Item = Result<(usize, Vec<&[u8]>), TextError>> {
    lines(bytes)
        .skip(1)
        .filter(|(_, l)| !trim(l).is_empty())
        .map(move |(n, l)| {
            let r = split(l);
            if r.len() == fields {
                Ok((n, r))
            } else {
                Err(TextError::at(
                    n,
                    TextErrorKind::FieldCount {
                        expected: fields,
                        found: r.len(),
                    },
                ))
            }
        })
}

/// Parses a camera file.
///
/// # Errors
/// [`TextError`] for a wrong header, a missing or repeated parameter, or a bad number.
pub fn parse_camera(bytes: &[u8]) -> Result<Camera, TextError> {
    expect_header(bytes, "parameter,value")?;
    let mut l = [f64::NAN; 11];
    let mut last = 1;
    for r in rows(bytes, 2) {
        let (n, r) = r?;
        last = n;
        let name = String::from_utf8_lossy(r[0]);
        let k = name
            .strip_prefix('L')
            .and_then(|d| d.parse::<usize>().ok())
            .filter(|k| (1..=11).contains(k) && l[k - 1].is_nan())
            .ok_or_else(|| {
                TextError::at_field(
                    n,
                    1,
                    TextErrorKind::Header {
                        expected: "a parameter L1 … L11, each once".into(),
                        found: shorten(&name),
                    },
                )
            })?;
        let v = number(r[1], n, 2)?;
        if v.is_nan() {
            return Err(TextError::at_field(
                n,
                2,
                TextErrorKind::Invalid("a camera parameter cannot be empty".into()),
            ));
        }
        l[k - 1] = v;
    }
    if let Some(k) = l.iter().position(|v| v.is_nan()) {
        return Err(TextError::at(
            last + 1,
            TextErrorKind::UnexpectedEnd {
                expected: format!("parameter L{}", k + 1),
            },
        ));
    }
    Ok(Camera { l })
}

/// Writes a camera file.
///
/// # Errors
/// Only the writer's I/O errors.
pub fn write_camera(camera: &Camera, mut out: impl Write) -> std::io::Result<()> {
    let mut buf = b"parameter,value\n".to_vec();
    for (k, v) in camera.l.iter().enumerate() {
        buf.extend_from_slice(format!("L{},", k + 1).as_bytes());
        push_number(&mut buf, *v);
        buf.push(b'\n');
    }
    out.write_all(&buf)
}

/// Parses 3-D control points: `(label, [x, y, z])`.
///
/// # Errors
/// [`TextError`] for a wrong header, field count or number, or an empty coordinate.
pub fn parse_points3d(bytes: &[u8]) -> Result<Vec<(String, [f64; 3])>, TextError> {
    expect_header(bytes, "label,x,y,z")?;
    rows(bytes, 4)
        .map(|r| {
            let (n, r) = r?;
            let mut p = [0.0; 3];
            for k in 0..3 {
                p[k] = number(r[k + 1], n, k + 2)?;
                if p[k].is_nan() {
                    return Err(TextError::at_field(
                        n,
                        k + 2,
                        TextErrorKind::Invalid(
                            "a control point needs all three coordinates".into(),
                        ),
                    ));
                }
            }
            Ok((String::from_utf8_lossy(r[0]).into_owned(), p))
        })
        .collect()
}

/// Parses 2-D control points: `(label, [u, v])`; empty u, v read as NaN (not seen).
///
/// # Errors
/// [`TextError`] for a wrong header, field count or number.
pub fn parse_points2d(bytes: &[u8]) -> Result<Vec<(String, [f64; 2])>, TextError> {
    expect_header(bytes, "label,u,v")?;
    rows(bytes, 3)
        .map(|r| {
            let (n, r) = r?;
            Ok((
                String::from_utf8_lossy(r[0]).into_owned(),
                [number(r[1], n, 2)?, number(r[2], n, 3)?],
            ))
        })
        .collect()
}

/// Writes 3-D control points.
///
/// # Errors
/// Only the writer's I/O errors.
pub fn write_points3d(points: &[(String, [f64; 3])], mut out: impl Write) -> std::io::Result<()> {
    let mut buf = b"label,x,y,z\n".to_vec();
    for (l, p) in points {
        buf.extend_from_slice(l.as_bytes());
        for v in p {
            buf.push(b',');
            push_number(&mut buf, *v);
        }
        buf.push(b'\n');
    }
    out.write_all(&buf)
}

/// Writes 2-D control points (NaN as empty fields).
///
/// # Errors
/// Only the writer's I/O errors.
pub fn write_points2d(points: &[(String, [f64; 2])], mut out: impl Write) -> std::io::Result<()> {
    let mut buf = b"label,u,v\n".to_vec();
    for (l, p) in points {
        buf.extend_from_slice(l.as_bytes());
        for v in p {
            buf.push(b',');
            if !v.is_nan() {
                push_number(&mut buf, *v);
            }
        }
        buf.push(b'\n');
    }
    out.write_all(&buf)
}

/// Parses one camera's 2-D views.
///
/// # Errors
/// [`TextError`] for a wrong header, field count or number.
pub fn parse_views(bytes: &[u8]) -> Result<Views, TextError> {
    let (n, h) = lines(bytes).next().ok_or_else(|| {
        TextError::at(
            1,
            TextErrorKind::UnexpectedEnd {
                expected: "the views header".into(),
            },
        )
    })?;
    let cols = split(h);
    let bad = || {
        TextError::at(
            n,
            TextErrorKind::Header {
                expected: "'frame,time,<label>_u,<label>_v,…'".into(),
                found: shorten(&String::from_utf8_lossy(h)),
            },
        )
    };
    if cols.len() < 4 || cols[0] != b"frame" || cols[1] != b"time" || !cols.len().is_multiple_of(2)
    {
        return Err(bad());
    }
    let mut labels = Vec::new();
    for pair in cols[2..].chunks(2) {
        let u = String::from_utf8_lossy(pair[0]);
        let v = String::from_utf8_lossy(pair[1]);
        match (u.strip_suffix("_u"), v.strip_suffix("_v")) {
            (Some(a), Some(b)) if a == b && !a.is_empty() => labels.push(a.to_owned()),
            _ => return Err(bad()),
        }
    }
    let mut uv = Vec::new();
    let mut times = Vec::new();
    for r in rows(bytes, cols.len()) {
        let (n, r) = r?;
        times.push(number(r[1], n, 2)?);
        for (k, f) in r.iter().enumerate().skip(2) {
            uv.push(number(f, n, k + 1)?);
        }
    }
    let rate_hz = if times.len() >= 2 && times[1] > times[0] {
        1.0 / (times[1] - times[0])
    } else {
        1.0
    };
    if !(rate_hz.is_normal() && rate_hz > 0.0) {
        let step = times[1] - times[0];
        let kind = TextErrorKind::Invalid(format!("the time step {step} s gives no usable rate"));
        return Err(TextError::at_field(3, 2, kind));
    }
    Ok(Views {
        labels,
        rate_hz,
        uv,
    })
}

/// Writes one camera's 2-D views (NaN as empty fields).
///
/// # Errors
/// Only the writer's I/O errors.
pub fn write_views(views: &Views, mut out: impl Write) -> std::io::Result<()> {
    let mut buf = b"frame,time".to_vec();
    for l in &views.labels {
        buf.extend_from_slice(format!(",{l}_u,{l}_v").as_bytes());
    }
    buf.push(b'\n');
    let per = 2 * views.labels.len().max(1);
    for (f, row) in views.uv.chunks(per).enumerate() {
        push_number(&mut buf, (f + 1) as f64);
        buf.push(b',');
        push_number(&mut buf, f as f64 / views.rate_hz);
        for v in row {
            buf.push(b',');
            if !v.is_nan() {
                push_number(&mut buf, *v);
            }
        }
        buf.push(b'\n');
    }
    out.write_all(&buf)
}
