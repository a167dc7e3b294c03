//! `rapier-rail` command-line entry point.

use clap::Parser;

fn main() {
    let cli = rapier_rail::app::cli::Cli::parse();
    std::process::exit(rapier_rail::app::cli::run(cli));
}
