//! `rapier-rail` command-line entry point.

fn main() {
    let cli = match rapier_rail::app::cli::Cli::try_parse_args(std::env::args_os()) {
        Ok(cli) => cli,
        Err(e) => e.exit(),
    };
    rapier_rail::app::interrupt::install();
    // run on a thread of rayon's pool: work the runs hand to the pool (a study's cases, the
    // contact of a run's wheelsets) is then shared with the caller instead of waited for
    let code = match rayon::ThreadPoolBuilder::new().build() {
        Ok(pool) => pool.install(|| rapier_rail::app::cli::run(cli)),
        Err(_) => rapier_rail::app::cli::run(cli),
    };
    std::process::exit(code);
}
