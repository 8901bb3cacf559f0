//! Sinks for results: CSV tables (of couples and of rings), and output files written without damaging what is there
//! (atomically for regular files, directly for devices and pipes, links followed).

pub mod atomic;
pub mod csv;
pub mod output;
