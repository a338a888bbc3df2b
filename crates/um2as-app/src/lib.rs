//! # um2as-app
//!
//! The `um2as` binary: a native egui app (stick-figure playback, joint plots, the thesis's
//! File / Joints / Calculate / Plot workflow) and, with a subcommand, the command line for batch
//! runs. No mathematics lives here: every number comes from `um2as-core`.
//!
//! * [`files`]: opening trials and writing outputs by extension, atomically.
//! * [`cli`]: the subcommands (`info`, `angles`, `convert`, `calibrate`, `reconstruct`, `batch`).
//! * [`gui`]: the app.

pub mod cli;
pub mod files;
pub mod gui;
