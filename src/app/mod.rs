//! The application (cargo feature `cli`, on by default): what the `rapier-rail` command runs on
//! top of the physics library.
//!
//! * [`scenario`]: scenario files (one run) and study files (many, in parallel, sharded).
//! * [`output`]: results — `wheels.csv`, `summary.json`, statistics — written atomically, and
//!   the PNG plots ([`output::plot`]).
//! * [`stability`]: the nonlinear critical speed by simulation.
//! * [`signal`]: the standards' filters (the 20 Hz force low pass).
//! * [`cli`]: the command line, one function per subcommand.
//! * [`interrupt`]: Ctrl-C and termination signals: a run stops and writes what it has.

pub mod cli;
pub mod interrupt;
pub mod output;
pub mod scenario;
pub mod signal;
pub mod stability;
