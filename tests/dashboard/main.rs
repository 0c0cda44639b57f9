//! The dashboard's state, keys, workers and screens on ratatui's `TestBackend`, without a
//! terminal (the `tui` feature).

#[path = "../support/design.rs"]
mod design_support;
#[path = "../support/tui.rs"]
mod tui_support;

mod tui;
mod tui_design;
mod tui_latency;
mod tui_nstage;
mod tui_snapshot;
mod tui_status;
mod tui_stiffness;
mod tui_teach;
