//! `um2as convert FILE -o OUT`: a trial from one format to another.

use super::config::ConvertConfig;
use super::error::CliError;
use super::progress;
use crate::files;

/// Reads the trial and writes it in the output's format.
///
/// # Errors
/// [`CliError`] for an unreadable trial or a failed write (no output file is then left).
pub fn run(config: &ConvertConfig, warn: &mut dyn FnMut(String)) -> Result<(), CliError> {
    let bar = progress::spinner(progress::worth_showing(progress::file_size(&config.input)));
    bar.set_message(format!("reading {}", config.input.display()));
    let loaded = files::load_trial_with_warnings(&config.input)?;
    for w in loaded.warnings {
        warn(format!("{}: warning: {w}", config.input.display()));
    }
    bar.set_message(format!("writing {}", config.output.display()));
    let result = files::save_trial(&loaded.trial, &config.output, &[&config.input]);
    bar.finish_and_clear();
    Ok(result?)
}
