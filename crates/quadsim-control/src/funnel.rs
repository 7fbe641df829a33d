//! The appointed-time funnel of Zhang, Shao et al. (2022), eq. (17)–(22).

mod boundary;
mod variable;

pub use boundary::{FunnelBoundary, FunnelError};
pub use variable::{FunnelVariable, funnel_variable};
