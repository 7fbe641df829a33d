//! Disturbance observers behind [`quadsim_core::Observer`].

mod unknown_input;

pub use unknown_input::{ObserverLevel, UnknownInputObserver};
