//! Gear geometry (docs/model.md section 1).

mod geometry;

pub use geometry::{Gear, MeshGeometry, undercut_limit};
