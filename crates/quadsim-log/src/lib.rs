//! # quadsim-log
//!
//! Where a run's records go. [`Recording`] keeps every step in memory, column by column, for
//! metrics, plots and tests.
#![warn(missing_docs)]

mod recording;

pub use recording::Recording;

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
