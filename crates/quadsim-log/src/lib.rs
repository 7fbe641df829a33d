//! # quadsim-log
//!
//! Where a run's records go. [`Recording`] keeps every step in memory, column by column, for
//! metrics, plots and tests.
#![warn(missing_docs)]

mod recording;

pub use recording::Recording;
