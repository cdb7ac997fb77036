//! The FMI 2.0 co-simulation boundary: C types, the exported functions, the instance state
//! machine and the FMU state format.
#![allow(non_snake_case)]

pub mod calls;
pub mod ffi;
pub mod instance;
pub mod resources;
pub mod state;
pub mod types;
