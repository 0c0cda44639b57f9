//! The `gearphase` binary as a user runs it: every command's output, refusals, interrupts
//! and resuming (the `cli` feature).

#[path = "../support/cli.rs"]
mod cli_support;
#[path = "../support/design.rs"]
mod design_support;
#[path = "../support/edges.rs"]
mod edges_support;

mod bench_cli;
mod branch;
mod cli;
mod closed_stdout;
mod coexisting;
mod coexisting_maps;
mod compare_tvms;
mod design_cli;
mod diverged;
mod docs_figures;
mod edges_input;
mod edges_output;
mod memory_force;
mod orbit;
mod out_dir_inputs;
mod per_stage_cli;
mod phase_map;
mod reproduce;
mod settle;
mod steady;
mod stiffness;
mod sweep_cli;
mod tvms;
mod units;
mod unstable_orbits;
mod verdict;
mod worth;
