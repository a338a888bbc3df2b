//! The three C3D processor types and the byte order and float format each implies.

/// The processor type that wrote a file: byte 4 of the parameter section header
/// (84 = Intel, 85 = DEC, 86 = SGI/MIPS). It sets the byte order of every integer and the
/// float format of every real number in the file, header included.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Processor {
    /// Intel: little-endian integers, IEEE 754 little-endian floats (byte 84).
    Intel,
    /// DEC (VAX/PDP-11): little-endian integers, VAX F-floats (byte 85).
    Dec,
    /// SGI/MIPS: big-endian integers, IEEE 754 big-endian floats (byte 86).
    Mips,
}

impl Processor {
    /// The processor for a parameter-section processor byte, if it is one of 84, 85, 86.
    pub const fn from_byte(byte: u8) -> Option<Self> {
        match byte {
            84 => Some(Self::Intel),
            85 => Some(Self::Dec),
            86 => Some(Self::Mips),
            _ => None,
        }
    }

    /// The processor byte this type is written as.
    pub const fn byte(self) -> u8 {
        match self {
            Self::Intel => 84,
            Self::Dec => 85,
            Self::Mips => 86,
        }
    }

    /// Decodes a 16-bit signed integer.
    #[inline]
    pub(crate) fn i16(self, b: [u8; 2]) -> i16 {
        match self {
            Self::Mips => Be::i16(b),
            Self::Intel | Self::Dec => Le::i16(b),
        }
    }

    /// Decodes a 16-bit unsigned integer.
    #[inline]
    pub(crate) fn u16(self, b: [u8; 2]) -> u16 {
        self.i16(b) as u16
    }

    /// Decodes a 32-bit real.
    #[inline]
    pub(crate) fn f32(self, b: [u8; 4]) -> f32 {
        match self {
            Self::Intel => Le::f32(b),
            Self::Dec => Vax::f32(b),
            Self::Mips => Be::f32(b),
        }
    }
}

/// Number decoding as a type, so that the data loops are compiled once per processor.
pub(crate) trait Decode {
    /// Decodes a 16-bit signed integer.
    fn i16(b: [u8; 2]) -> i16;
    /// Decodes a 32-bit real.
    fn f32(b: [u8; 4]) -> f32;
}

/// Intel: little-endian, IEEE.
pub(crate) struct Le;
/// SGI/MIPS: big-endian, IEEE.
pub(crate) struct Be;
/// DEC: little-endian integers, VAX F-floats.
pub(crate) struct Vax;

impl Decode for Le {
    #[inline]
    fn i16(b: [u8; 2]) -> i16 {
        i16::from_le_bytes(b)
    }
    #[inline]
    fn f32(b: [u8; 4]) -> f32 {
        f32::from_le_bytes(b)
    }
}

impl Decode for Be {
    #[inline]
    fn i16(b: [u8; 2]) -> i16 {
        i16::from_be_bytes(b)
    }
    #[inline]
    fn f32(b: [u8; 4]) -> f32 {
        f32::from_be_bytes(b)
    }
}

impl Decode for Vax {
    #[inline]
    fn i16(b: [u8; 2]) -> i16 {
        i16::from_le_bytes(b)
    }
    #[inline]
    fn f32(b: [u8; 4]) -> f32 {
        super::float::dec_to_f32(b)
    }
}

/// Two bytes at `at`, if the slice holds them.
#[inline]
pub(crate) fn bytes2(bytes: &[u8], at: usize) -> Option<[u8; 2]> {
    bytes.get(at..at.checked_add(2)?)?.try_into().ok()
}

/// Four bytes at `at`, if the slice holds them.
#[inline]
pub(crate) fn bytes4(bytes: &[u8], at: usize) -> Option<[u8; 4]> {
    bytes.get(at..at.checked_add(4)?)?.try_into().ok()
}
