//! HydroWave: the electro-hydraulic wave simulator of Gomaa, Aly and Mahmoud (Helwan
//! University) as a Rust model, a native simulator and an FMI 2.0 co-simulation FMU.
//!
//! Data flows one way: [`model`] (parameters, components, right-hand side) -> [`solver`] (stiff
//! integrator) -> [`simulator`] (controller grid, breakpoints, outputs) -> [`fmi`] (the C
//! boundary) or the `hydrowave` CLI.

pub mod checks;
pub mod diagnose;
pub mod docs;
pub mod files;
pub mod fmi;
pub mod model;
pub mod package;
pub mod plot;
pub mod scenario;
pub mod sea;
pub mod simulator;
pub mod solver;
pub mod summary;
