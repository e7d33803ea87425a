//! The FMI 2.0 Co-Simulation unit. [`abi`] is the thin unsafe edge: each
//! exported `fmi2…` function turns pointers into slices and strings and calls
//! a method of [`instance::Instance`], the safe instance type, inside
//! `catch_unwind`. [`state_machine`] holds the one table of which call is legal
//! in which state. [`variables`] is the FMI side of the variable table whose
//! scene side is [`crate::scene::variables`]. Nothing outside this module
//! knows FMI exists.

pub mod abi;
pub mod instance;
pub mod logging;
pub mod model_description;
pub mod package;
pub mod snapshot;
pub mod state_machine;
pub mod variables;

pub use instance::{Instance, Status};
