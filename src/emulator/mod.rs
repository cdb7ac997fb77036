//! The rig emulator: synthetic recordings of a rig with hidden effects, for testing the diagnosis
//! (`hydrowave synth`). A layer of its own beside `diagnose`: both stand on the recording format
//! ([`crate::recording::format`]), which the emulator writes and the diagnosis reads, and on the
//! effect vocabulary ([`crate::effects`]); neither imports the other.
//!
//! The recordings do not share the workflow's exact forms: friction is generated with a LuGre
//! (bristle) model while the workflow fits the static Stribeck form; the emulator integrates at
//! tolerance 1e-7 (the replay at the default 1e-4) and records at 500 Hz or 1 kHz; sensor noise
//! and 16-bit quantisation are added; the sidecar names the nominal parameters and never the
//! effect's.
//!
//! spec.rs (what a recording is made of) -> truth.rs (the rig's true parameters) and physics.rs
//! (what the model does not share) -> excitation.rs or input.rs (the test signal) -> record.rs
//! (the simulation, the sensors, the faults, the CSV and the sidecar); suites.rs lists the
//! recordings of the tests.

pub mod excitation;
pub mod input;
pub mod physics;
pub mod record;
pub mod spec;
pub mod suites;
mod truth;

pub use input::InputSignal;
pub use physics::Hidden;
pub use record::synthesize;
pub use spec::{Declared, Excitation, Faults, Spec};
pub use suites::{
    foreign_suite, mixed_suite, outside_suite, suite, test_day, test_day_truth, trust_suite,
};
pub use suites::{TEST_DAY_FAULT_RUN, TEST_DAY_RUNS};
