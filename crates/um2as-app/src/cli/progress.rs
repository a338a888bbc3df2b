//! Progress on standard error: a spinner or a bar for work that takes about a second or more,
//! nothing when standard error is not a terminal (indicatif draws only to terminals).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::time::Duration;

/// Inputs at least this large take about a second to read, analyse and write: show progress.
pub const SHOW_FROM_BYTES: u64 = 32 << 20;

/// True when work on `bytes` of input deserves a progress display.
pub fn worth_showing(bytes: u64) -> bool {
    bytes >= SHOW_FROM_BYTES
}

/// A spinner naming the current step; hidden unless `show`.
pub fn spinner(show: bool) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    bar.enable_steady_tick(Duration::from_millis(120));
    bar
}

/// A bar over `len` items; hidden unless `show`.
pub fn bar(len: u64, show: bool) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    let style = ProgressStyle::with_template("{bar:30} {pos}/{len} {msg} {elapsed}")
        .unwrap_or_else(|_| ProgressStyle::default_bar());
    bar.set_style(style);
    bar.enable_steady_tick(Duration::from_millis(250));
    bar
}

/// The size of a file, 0 when unknown.
pub fn file_size(path: &std::path::Path) -> u64 {
    std::fs::metadata(path).map(|m| m.len()).unwrap_or(0)
}
