//! The `granbc` command (see the `granbc_cli` crate docs).

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = granbc_cli::cli::Cli::parse();
    let json = cli.wants_json();
    match granbc_cli::cli::execute(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // A failed sweep has already printed its table (each point's reason in it).
            if json && !matches!(e, granbc_cli::CliError::NoPointSolved(_)) {
                print!("{}", e.json());
            }
            eprintln!("error: {e}");
            let mut source = std::error::Error::source(&e);
            while let Some(s) = source {
                eprintln!("  caused by: {s}");
                source = s.source();
            }
            ExitCode::from(e.exit_code())
        }
    }
}
