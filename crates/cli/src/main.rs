//! `handsim`: the command-line tool.
//!
//! Subcommands:
//! * `handsim inspect MODEL [--json] [--allow-unsupported]` — what a `.osim` model contains
//!   (see [`inspect`] and `crates/cli/README.md` for the JSON schema `handsim.inspect/1`).
//!
//! Errors are printed as `error: <located message>` on stderr with exit code 2.
#![warn(missing_docs)]

mod inspect;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// The handsim command line.
#[derive(Parser, Debug)]
#[command(
    name = "handsim",
    version,
    about = "OpenSim-compatible hand and wrist simulator"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Summarise a model: bodies, joints, coordinates, constraints, forces, muscles, paths, wraps.
    Inspect {
        /// The `.osim` file.
        model: PathBuf,
        /// Print JSON (schema `handsim.inspect/1`) instead of text.
        #[arg(long)]
        json: bool,
        /// Load models with unsupported component types (skipped and listed) instead of failing.
        #[arg(long)]
        allow_unsupported: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Inspect {
            model,
            json,
            allow_unsupported,
        } => inspect::run(&model, json, allow_unsupported),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}
