/// Standard gravity used throughout quadsim, m/s² (the paper's `g = 9.81`).
pub const STANDARD_GRAVITY_M_S2: f64 = 9.81;
