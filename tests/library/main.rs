//! The physics library alone, against closed forms, brute force, peer results and its own
//! convergence (runs with `--no-default-features`; `sweep_plots` needs the `plot`
//! feature).

#[path = "../support/design.rs"]
mod design_support;

mod design_enumeration;
mod design_read;
mod dynamics;
mod exact_engine;
mod exact_no_alloc;
mod geometry;
mod long_runs;
mod map_responses;
mod measure;
mod nstage;
mod nstage_dynamics;
mod oracle;
mod per_shaft;
mod phasing;
mod readme;
mod structure;
mod sweep_library;
mod sweep_paper;
mod sweep_plots;
mod torus_sweep;
