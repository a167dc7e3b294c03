//! Ctrl-C and the termination signals (SIGINT, SIGTERM, SIGHUP, through the `ctrlc` crate):
//! a run that gets one stops at the end of its step and writes what it recorded, flagged as
//! interrupted (`summary.json` `stopped`), its temporary files renamed into place or removed;
//! a second signal ends the process at once (its temporaries are then removed by the next run
//! into the directory). Only the command line installs the handler: a program that embeds the
//! library keeps its own.

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// The exit code of a process ended by an interrupt (128 + SIGINT, as shells report it).
pub const EXIT_CODE: i32 = 130;

/// Installs the handler (once; later calls and a handler already set elsewhere are ignored).
pub fn install() {
    let _ = ctrlc::set_handler(|| {
        if REQUESTED.swap(true, Ordering::SeqCst) {
            eprintln!("rapier-rail: interrupted again: stopping now");
            std::process::exit(EXIT_CODE);
        }
        eprintln!("rapier-rail: interrupted: stopping at the end of the step (again to stop now)");
    });
}

/// Whether a signal asked the process to stop.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}
