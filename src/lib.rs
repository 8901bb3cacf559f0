//! blade-couple: dry-friction damping of a turbine blade couple under phase-delayed excitation.
//!
//! The engine is UI-free. [`model`] says *what* is simulated: parameters, and the one general
//! [`model::System`] (bodies, couplings, contacts, forcing) that [`model::topology`] builds from
//! them. [`sim`] says *how*: studies (sweep, stepped-sine steady state, time history) behind
//! one [`sim::Study`] interface, over an RK4 integrator with true stick. [`preset`] loads the
//! paper's figures as families of runs and [`export`] writes them. Front ends (the CLI and the
//! TUI) are thin views onto it.

// Index loops over the three bodies read like the equations they implement.
#![allow(clippy::needless_range_loop)]

pub mod export;
pub mod figure;
pub mod model;
pub mod preset;
pub mod report;
pub mod sim;
pub mod tui;
