//! The search: which structures are tried and in what order. Effects added one at a time with
//! drop-one (`select`), stated values alone and corrected, the friction's form (`form`), and
//! correction terms of the library found by forward selection (`discover`). Imports only the
//! evidence and what is below it.

pub mod discover;
pub mod form;
pub mod select;
