//! The source paper's study (Kalkan & co., Section 3) as data in, data out: its grids and run
//! lengths ([`plan`]), the runs one variant of the model needs ([`plan::VariantRuns`]), the
//! paper's claims judged on a variant's run directory ([`mod@claims`]) with their checks
//! ([`robust`]) and the evidence their reasons are drawn from ([`evidence`]), the factorial
//! over the choices the paper leaves open ([`assumptions`]), and the force-jump artefact of one
//! case ([`artefact`]).
//!
//! The runs themselves write files (sweep tables, run directories) and, in the CLI, draw figures
//! as they go: a caller supplies them, e.g. through
//! [`assumptions::run_study`]'s `run_variant`. No printing, no figures, no report text here —
//! the CLI's `reproduce` writes the report from what these functions return.

pub mod artefact;
pub mod assumptions;
pub mod claims;
pub mod evidence;
pub mod modefacts;
pub mod plan;
pub mod robust;

pub use claims::{claims, Claim};
pub use plan::{Plan, VariantRuns};
pub use robust::Status;
