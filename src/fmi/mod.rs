//! The FMI 2.0 and 3.0 boundaries, co-simulation and model exchange: C types, the exported functions, the
//! instance and its state machines, and the FMU state format.
#![allow(non_snake_case)]

pub mod calls;
pub mod exchange;
pub mod ffi;
pub mod ffi3;
pub mod ffi3_me;
pub mod ffi_me;
pub mod instance;
pub mod resources;
pub mod state;
pub mod types;
pub mod types3;
