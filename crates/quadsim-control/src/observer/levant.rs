use nalgebra::Vector3;

/// `|x|^a sign(x)` (0 at 0).
pub(crate) fn signed_power(x: f64, a: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        x.abs().powf(a) * x.signum()
    }
}

/// The per-axis sliding-mode observer core shared by the position and attitude levels: Levant's
/// second-order differentiator on a measured signal `x` with known second derivative part `u`,
/// estimating the unknown part `d` of `ẍ = u + d` (forward Euler at the control period):
///
/// ```text
/// x̂̇ = ẋ̂ + k₁ |x̃|^{2/3} sign(x̃)
/// ẋ̂̇ = u + d̂ + k₂ |x̃|^{1/3} sign(x̃)
/// d̂̇ = k₃ sign(x̃),        x̃ = x − x̂
/// k₁ = 3 λ^{1/3}, k₂ = 1.5 λ^{1/2}, k₃ = 1.1 λ
/// ```
#[derive(Debug, Clone)]
pub(crate) struct Levant3 {
    k1: Vector3<f64>,
    k2: Vector3<f64>,
    k3: Vector3<f64>,
    pub(crate) x_hat: Vector3<f64>,
    pub(crate) x_dot_hat: Vector3<f64>,
    pub(crate) d_hat: Vector3<f64>,
}

impl Levant3 {
    pub(crate) fn new(lambda: [f64; 3]) -> Self {
        let l = Vector3::from(lambda);
        Self {
            k1: l.map(|x| 3.0 * x.cbrt()),
            k2: l.map(|x| 1.5 * x.sqrt()),
            k3: l.map(|x| 1.1 * x),
            x_hat: Vector3::zeros(),
            x_dot_hat: Vector3::zeros(),
            d_hat: Vector3::zeros(),
        }
    }

    pub(crate) fn reset(&mut self, x: Vector3<f64>, x_dot: Vector3<f64>) {
        self.x_hat = x;
        self.x_dot_hat = x_dot;
        self.d_hat = Vector3::zeros();
    }

    /// One step; `error` is `x − x̂` (the caller may wrap angles).
    pub(crate) fn update(
        &mut self,
        dt_s: f64,
        error: Vector3<f64>,
        u: Vector3<f64>,
    ) -> Vector3<f64> {
        for i in 0..3 {
            let e = error[i];
            let x_dot = self.x_dot_hat[i] + self.k1[i] * signed_power(e, 2.0 / 3.0);
            let x_ddot = u[i] + self.d_hat[i] + self.k2[i] * signed_power(e, 1.0 / 3.0);
            let d_dot = self.k3[i] * signed_power(e, 0.0);
            self.x_hat[i] += dt_s * x_dot;
            self.x_dot_hat[i] += dt_s * x_ddot;
            self.d_hat[i] += dt_s * d_dot;
        }
        self.d_hat
    }
}
