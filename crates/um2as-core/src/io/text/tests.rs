//! Tests of the shared text-format helpers.

use super::*;

#[test]
fn numbers_round_trip_through_text() {
    for v in [
        0.0,
        -0.0,
        1.0,
        -2.5,
        0.1,
        1.0 / 3.0,
        1e-300,
        123_456_789.123_456_79,
        1e20,
    ] {
        let mut out = Vec::new();
        push_number(&mut out, v);
        let back = parse_number(&out).unwrap();
        assert!(
            back.to_bits() == v.to_bits() || (v == 0.0 && back == 0.0),
            "{v}"
        );
    }
}

#[test]
fn empty_and_nan_fields_are_missing() {
    assert!(parse_number(b"").unwrap().is_nan());
    assert!(parse_number(b" NaN ").unwrap().is_nan());
    assert_eq!(parse_number(b"inf"), None);
    assert_eq!(parse_number(b"1.5x"), None);
}

#[test]
fn lines_are_numbered_from_one_and_lose_crlf() {
    let v: Vec<_> = lines(b"a\r\nb\nc").collect();
    assert_eq!(v, vec![(1, &b"a"[..]), (2, &b"b"[..]), (3, &b"c"[..])]);
    assert_eq!(lines(b"").count(), 0);
}

#[test]
fn negative_zero_keeps_its_sign_and_whole_numbers_need_no_exponent() {
    let mut out = Vec::new();
    for v in [-0.0, 0.0, 7.0, -12.0, 4294967296.0, 1e15, 0.5] {
        push_number(&mut out, v);
        out.push(b' ');
    }
    assert_eq!(
        String::from_utf8(out).unwrap(),
        "-0 0 7 -12 4294967296 1000000000000000.0 0.5 "
    );
    assert!(parse_number(b"-0").unwrap().is_sign_negative());
    let mut out = Vec::new();
    push_uint(&mut out, u64::MAX);
    assert_eq!(out, u64::MAX.to_string().as_bytes());
}

#[test]
fn fields_split_like_split_and_parse_like_parse_number() {
    for line in [&b""[..], b"\t", b"1\t", b" 2 \t\t-3e-2\r", b"nan\tNaN\tNAN"] {
        let mut f = Fields::new(line, b'\t', 3);
        let mut got = Vec::new();
        while let Some(v) = f.next_number() {
            got.push(v.unwrap());
        }
        let want: Vec<f64> = line
            .split(|b| *b == b'\t')
            .map(|x| parse_number(x).unwrap())
            .collect();
        assert_eq!(got.len(), want.len(), "{line:?}");
        assert_eq!(f.field(), want.len());
        for (g, w) in got.iter().zip(&want) {
            assert!(g == w || (g.is_nan() && w.is_nan()), "{line:?}");
        }
    }
}

#[test]
fn fields_refuse_junk_infinity_and_give_the_field() {
    for (line, field) in [
        (&b"1,2x,3"[..], 2),
        (b"inf", 1),
        (b"-nan", 1),
        (b"nanx", 1),
        (b"1,-infinity", 2),
        (b"1,1e400", 2),
        (b"0x10", 1),
        (b"1,2 3", 2),
    ] {
        let mut f = Fields::new(line, b',', 9);
        let err = std::iter::from_fn(|| f.next_number())
            .find_map(Result::err)
            .unwrap();
        assert_eq!((err.line, err.field), (9, Some(field)), "{line:?}");
        assert!(matches!(err.kind, TextErrorKind::NotANumber { .. }));
    }
    let mut f = Fields::new(b"1,,  ,", b',', 1);
    assert_eq!(f.next_field(), Some(&b"1"[..]));
    assert_eq!(f.last_filled(), None);
    assert_eq!(f.field(), 4);
}

#[test]
fn rates_come_back_exactly_from_written_times() {
    for rate in [
        1.0, 50.0, 100.0, 120.0, 59.94, 29.97, 250.0, 1000.0, 2000.0, 0.5, 333.25,
    ] {
        for start in [0usize, 1, 17, 90_000] {
            let times: Vec<f64> = (0..300).map(|k| (start + k) as f64 / rate).collect();
            assert_eq!(rate_from_times(&times), Ok(rate), "{rate} {start}");
            assert_eq!(rate_from_times(&times[..2]), Ok(rate), "{rate} {start}");
        }
    }
}

#[test]
fn irregular_or_short_time_columns_give_no_rate() {
    assert_eq!(rate_from_times(&[]), Err(RateError::TooFewRows));
    assert_eq!(rate_from_times(&[0.0]), Err(RateError::TooFewRows));
    assert_eq!(
        rate_from_times(&[0.0, f64::NAN, 0.2]),
        Err(RateError::Missing { row: 1 })
    );
    assert_eq!(
        rate_from_times(&[0.0, 0.0]),
        Err(RateError::Irregular { row: 1 })
    );
    assert_eq!(
        rate_from_times(&[0.2, 0.1]),
        Err(RateError::Irregular { row: 1 })
    );
    // A dropped frame: row 3 is 0.04 s where 0.03 s was due at 100 Hz (ends span 4 rows).
    let err = rate_from_times(&[0.0, 0.01, 0.02, 0.04, 0.05]);
    assert!(matches!(err, Err(RateError::Irregular { .. })), "{err:?}");
}

#[test]
fn exact_degrees_read_back_within_one_ulp_and_exactly_for_decimal_degrees() {
    for k in -3600..=3600 {
        let r = (f64::from(k) * 0.1).to_radians();
        assert_eq!(exact_degrees(r).to_radians(), r, "{k}");
    }
    let mut x = 0.001_f64;
    while x < 40.0 {
        for r in [x, -x] {
            let back = exact_degrees(r).to_radians();
            assert!(
                back == r || back == r.next_up() || back == r.next_down(),
                "{r}"
            );
        }
        x *= 1.000_123_4;
    }
    assert!(exact_degrees(f64::NAN).is_nan());
    // Random bit patterns over the whole range, subnormals included.
    let mut bits = 0x2545_F491_4F6C_DD1D_u64;
    for _ in 0..200_000 {
        bits ^= bits << 13;
        bits ^= bits >> 7;
        bits ^= bits << 17;
        let r = f64::from_bits(bits);
        let d = exact_degrees(r);
        if !r.is_finite() || !d.is_finite() {
            continue;
        }
        let back = d.to_radians();
        assert!(
            back == r || back == r.next_up() || back == r.next_down(),
            "{r:e}"
        );
    }
}
