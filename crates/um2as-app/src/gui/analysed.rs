//! An angle table with what drawing it needs, built once per analysis (on the worker thread
//! for big trials): an [`Envelope`] per joint and rotation, and the [`FlagRuns`] per joint.

use super::envelope::Envelope;
use super::flag_runs::FlagRuns;
use um2as_core::angle_table::AngleTable;

/// The result of a Calculate, ready to plot.
#[derive(Clone, Debug, PartialEq)]
pub struct Analysed {
    /// The angles, radians.
    pub table: AngleTable,
    /// Per joint column, per rotation (φ, θ, ψ): the envelope of the angle in degrees.
    pub envelopes: Vec<[Envelope; 3]>,
    /// Per joint column: its flagged runs.
    pub flags: Vec<FlagRuns>,
}

impl Analysed {
    /// Builds the envelopes and runs of `table`.
    pub fn new(table: AngleTable) -> Self {
        let n = table.frames();
        let envelopes = (0..table.columns.len())
            .map(|j| [0, 1, 2].map(|r| Envelope::new(n, |f| degrees(&table, f, j, r))))
            .collect();
        let flags = (0..table.columns.len())
            .map(|j| FlagRuns::new(&table, j))
            .collect();
        Self {
            table,
            envelopes,
            flags,
        }
    }
}

/// Rotation `rotation` (0 = φ, 1 = θ, 2 = ψ) of column `joint` at row `row`, degrees.
pub fn degrees(table: &AngleTable, row: usize, joint: usize, rotation: usize) -> f64 {
    table.angles(row, joint).to_degrees()[rotation]
}
