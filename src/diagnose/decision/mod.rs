//! The decision: one probability space over every structure the search fitted (`rules`), the
//! verdict read from it with its alternatives (`verdict`), and the test that decides when the
//! data cannot (`next_test`). Imports the search, the evidence and what is below them.

pub mod next_test;
pub mod rules;
pub mod verdict;
