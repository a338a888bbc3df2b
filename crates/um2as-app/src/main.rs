//! `um2as`: the app with no subcommand, the command line with one (see `um2as --help`).

use std::process::ExitCode;
use um2as_app::cli::{self, Invocation};

fn main() -> ExitCode {
    match cli::parse(std::env::args_os()) {
        Ok(Invocation::Run(config)) => cli::run(&config),
        Ok(Invocation::App(path)) => match um2as_app::gui::run(path) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                cli::say(&format!("the app could not start: {e}"));
                ExitCode::from(cli::EXIT_BAD_INPUT)
            }
        },
        Err(code) => code,
    }
}
