//! `rapier-rail` command-line entry point.

fn main() {
    let cli = match rapier_rail::app::cli::Cli::try_parse_args(std::env::args_os()) {
        Ok(cli) => cli,
        Err(e) => e.exit(),
    };
    std::process::exit(rapier_rail::app::cli::run(cli));
}
