//! What each CLI subcommand does, free of argument parsing (that is `cli.rs`).

pub mod dynamics;
pub mod evaluate;
pub mod pareto;
pub mod reach;
pub mod simulate;
