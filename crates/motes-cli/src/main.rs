//! `motes`: thin glue from the command line to the library crates. Parses arguments, runs the
//! command, maps the outcome to an exit code: 0 ok, 2 bad input, 1 failure while running.

/// `println!` that treats a closed pipe (`motes scenes | head`) as the end of the output, not as
/// a crash.
macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}

mod bench;
mod checkpoint;
mod cli;
mod diagnostics_log;
mod error;
mod export;
mod frames;
mod info;
mod profile_report;
mod render;
mod run;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::dispatch(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            e.print();
            ExitCode::from(e.exit_code())
        }
    }
}
