//! The output: the report files (`report.json`, `report.md`, plots, the FMU with the final
//! model) and the HTML page, written from a finished [`Diagnosis`](super::Diagnosis). Nothing
//! below imports it; it changes no decision.

pub mod html;
pub mod report;
pub mod validate;
