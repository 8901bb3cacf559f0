//! Sinks for results: CSV tables and atomic file writing.

pub mod atomic;
pub mod csv;
