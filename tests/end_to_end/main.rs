//! Whole runs of the real binary: the dashboard in tmux, kill and resume, fuzzed inputs and a
//! real Slurm cluster.

#[path = "../support/cli.rs"]
mod cli_support;
#[path = "../support/design.rs"]
mod design_support;
#[path = "../support/edges.rs"]
mod edges_support;

mod design_slurm;
mod e2e_tmux;
mod fuzz_inputs;
mod kill_resume;
