//! HydroWave: the electro-hydraulic wave simulator of Gomaa, Aly and Mahmoud (Helwan
//! University) as a Rust model, a native simulator and an FMI 2.0 co-simulation FMU.
//!
//! Data flows one way: [`model`] (parameters from the model description, components, right-hand
//! side; it knows nothing of FMI or files) -> [`solver`] (the stiff integrator, which knows
//! nothing of hydraulics) -> [`simulator`] (the controller grid, breakpoints, outputs: the one
//! driver) -> [`fmi`] (the C boundary of the FMU) or the native front ends: [`scenario`] and
//! [`summary`] (`hydrowave simulate`), [`sea`], [`checks`], [`diagnose`] (fits, searches,
//! verdicts, reports) and [`emulator`] (synthetic recordings) over [`recording`] (the recording
//! format, read and checked) and [`effects`] (the effect vocabulary), [`package`] (the FMU
//! archive), [`plot`] and [`docs`]. Files are read and
//! written only by the front ends; their errors are [`files::FileError`].

pub mod checks;
pub mod diagnose;
pub mod docs;
pub mod effects;
pub mod emulator;
pub mod envelope;
pub mod files;
pub mod fmi;
pub mod model;
pub mod package;
pub mod package3;
pub mod parquet_columns;
pub mod plot;
pub mod recording;
pub mod scenario;
pub mod sea;
pub mod simulator;
pub mod solver;
pub mod summary;
pub mod testday;
pub mod units;
