//! DEC (VAX F-float) ↔ IEEE 754 single precision.
//!
//! A VAX F-float is stored as two little-endian 16-bit words, the first holding the sign, the
//! 8-bit exponent (bias 128) and the top 7 mantissa bits, the second the low 16 mantissa bits.
//! Its value is `0.1m × 2^(e − 128)` (hidden bit before the binary point's first place), which
//! is the IEEE value of the same sign, exponent and mantissa bits divided by 4. Exponent 0 is
//! zero (sign 0) or the "reserved operand" (sign 1, read here as NaN). VAX has no infinities.

/// Decodes the four bytes of a DEC F-float, in file order, to an `f32`.
///
/// Exact for every VAX value except the two smallest binades (exponent 1 and 2), which are
/// IEEE subnormals and may lose their lowest mantissa bits.
#[inline]
pub(crate) fn dec_to_f32(b: [u8; 4]) -> f32 {
    vax_bits_to_f32(u32::from_le_bytes([b[2], b[3], b[0], b[1]]))
}

/// Converts VAX F-float bits (sign, exponent, mantissa in IEEE positions) to an `f32`.
#[inline]
fn vax_bits_to_f32(bits: u32) -> f32 {
    let exponent = (bits >> 23) & 0xff;
    if exponent > 2 {
        // Same mantissa, IEEE exponent two lower: the value divided by 4, exactly.
        return f32::from_bits(bits - (2 << 23));
    }
    let negative = bits >> 31 == 1;
    if exponent == 0 {
        return if negative { f32::NAN } else { 0.0 };
    }
    let mantissa = (bits & 0x7f_ffff) | 0x80_0000;
    let magnitude = f64::from(mantissa) * 2f64.powi(exponent as i32 - 152);
    (if negative { -magnitude } else { magnitude }) as f32
}

/// Encodes an `f32` as the four bytes of a DEC F-float (test helper; the writer writes Intel).
///
/// Values too small for VAX become 0; infinities and NaN become the reserved operand; values
/// too large for VAX (≥ 2^127) saturate to the largest VAX value.
#[cfg(test)]
pub(crate) fn f32_to_dec(x: f32) -> [u8; 4] {
    let bits = x.to_bits();
    let sign = bits & 0x8000_0000;
    let exponent = (bits >> 23) & 0xff;
    let vax = if !x.is_finite() {
        0x8000_0000
    } else if x == 0.0 || exponent == 0 {
        0
    } else if exponent > 252 {
        sign | 0x7fff_ffff
    } else {
        bits + (2 << 23)
    };
    let b = vax.to_le_bytes();
    [b[2], b[3], b[0], b[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_is_0x4080() {
        // VAX 1.0: first word 0x4080 (exponent 129, mantissa 0), second word 0.
        assert_eq!(dec_to_f32([0x80, 0x40, 0x00, 0x00]), 1.0);
        assert_eq!(dec_to_f32([0x80, 0xc0, 0x00, 0x00]), -1.0);
    }

    #[test]
    fn known_values() {
        // 50.0 = 0.78125 × 2^6: exponent 134 = 0x86, mantissa 0x480000.
        assert_eq!(dec_to_f32([0x48, 0x43, 0x00, 0x00]), 50.0);
        assert_eq!(dec_to_f32([0, 0, 0, 0]), 0.0);
        assert!(dec_to_f32([0, 0x80, 0, 0]).is_nan(), "reserved operand");
    }

    #[test]
    fn smallest_binades_are_subnormal() {
        // Exponent 1, mantissa 0: 0.5 × 2^-127 = 2^-128.
        assert_eq!(dec_to_f32([0x80, 0x00, 0, 0]), 2f32.powi(-128));
        assert_eq!(dec_to_f32([0x00, 0x01, 0, 0]), 2f32.powi(-127));
    }

    #[test]
    fn round_trips_normal_floats() {
        for x in [
            1.5f32,
            -2.75,
            1e-30,
            3.0e37,
            123_456.79,
            -0.083_333_336,
            f32::MAX / 8.0,
        ] {
            assert_eq!(dec_to_f32(f32_to_dec(x)), x, "{x}");
        }
    }
}
