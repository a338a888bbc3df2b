//! `um2as`: the app with no subcommand, the command line with one.
fn main() {}
