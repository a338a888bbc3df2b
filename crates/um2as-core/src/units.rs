//! Length units of marker positions.

use serde::{Deserialize, Serialize};

/// The unit of a trial's marker positions. Positions are stored in the unit they were read in
/// and converted only on request ([`crate::trial::Trial::converted_to`]), never silently.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum LengthUnit {
    /// Millimetres (C3D's usual `POINT:UNITS = "mm"`).
    #[default]
    #[serde(rename = "mm")]
    Millimetre,
    /// Metres (OpenSim's usual TRC unit).
    #[serde(rename = "m")]
    Metre,
}

impl LengthUnit {
    /// Metres per one of this unit.
    pub const fn metres(self) -> f64 {
        match self {
            Self::Millimetre => 1e-3,
            Self::Metre => 1.0,
        }
    }

    /// The factor that converts a length in `self` to `to`.
    ///
    /// ```
    /// use um2as_core::units::LengthUnit;
    /// assert_eq!(LengthUnit::Metre.factor_to(LengthUnit::Millimetre), 1000.0);
    /// ```
    pub fn factor_to(self, to: Self) -> f64 {
        match (self, to) {
            (Self::Metre, Self::Millimetre) => 1000.0,
            (Self::Millimetre, Self::Metre) => 1e-3,
            _ => 1.0,
        }
    }

    /// The unit's symbol: `"mm"` or `"m"`.
    pub const fn symbol(self) -> &'static str {
        match self {
            Self::Millimetre => "mm",
            Self::Metre => "m",
        }
    }

    /// Parses a unit symbol as files write it (`mm`, `m`, `millimeters`, `meters`, any case).
    pub fn parse(s: &str) -> Option<Self> {
        match s.trim().trim_matches('\0').to_ascii_lowercase().as_str() {
            "mm" | "millimeter" | "millimeters" | "millimetre" | "millimetres" => {
                Some(Self::Millimetre)
            }
            "m" | "meter" | "meters" | "metre" | "metres" => Some(Self::Metre),
            _ => None,
        }
    }
}
