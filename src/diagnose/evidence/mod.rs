//! The evidence: what a structure predicts and how well. A hypothesis (nominal, effects, stated
//! values, correction terms) is replayed through the model and fitted to a recording; two fits
//! are compared by the selection rules. Imports only the recording, the model and the effect
//! vocabulary below it.

pub mod bar;
pub mod compare;
pub mod findings;
pub mod fit;
pub mod hypothesis;
pub mod parts;
pub mod replay;
pub mod terms;
pub mod unseen;
