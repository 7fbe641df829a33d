//! [`Covariance`]: the 16 × 16 error covariance, its propagation (exploiting the sparsity of the
//! error dynamics) and the measurement update.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// Error-state size: δp, δv, δθ (world frame), δb_g, δb_a (body), δb_baro.
pub(crate) const N: usize = 16;
/// Indices of the blocks.
pub(crate) const P: usize = 0;
pub(crate) const V: usize = 3;
pub(crate) const TH: usize = 6;
pub(crate) const BG: usize = 9;
pub(crate) const BA: usize = 12;
pub(crate) const BB: usize = 15;
/// The error states the dynamics move (δp, δv, δθ); the biases' rows of `A` are zero.
const DYNAMIC: usize = 9;

pub(crate) type Mat = SMatrix<f64, N, N>;

/// The rows of `A X` the dynamics reach (δp, δv, δθ; `A`'s rows of the biases are zero) for the
/// error dynamics `A` (δṗ = δv; δv̇ = −[R f]× δθ − R δb_a; δθ̇ = −R δb_g; biases constant): only
/// the non-zero blocks are multiplied. nalgebra multiplies a static matrix column by column, so
/// each column of the result is the same whatever the number of columns of `x`.
fn apply_dynamics<const C: usize>(
    r: &Matrix3<f64>,
    rf_cross: &Matrix3<f64>,
    x: &SMatrix<f64, N, C>,
) -> SMatrix<f64, DYNAMIC, C> {
    let mut out = SMatrix::<f64, DYNAMIC, C>::zeros();
    out.fixed_rows_mut::<3>(P).copy_from(&x.fixed_rows::<3>(V));
    let v_rows = -rf_cross * x.fixed_rows::<3>(TH) - r * x.fixed_rows::<3>(BA);
    out.fixed_rows_mut::<3>(V).copy_from(&v_rows);
    let th_rows = -r * x.fixed_rows::<3>(BG);
    out.fixed_rows_mut::<3>(TH).copy_from(&th_rows);
    out
}

/// Copies the upper triangle of the column-major `p` (`p[column][row]`) onto the lower, in the
/// first `rows` rows (the rest of the upper triangle is left as it is, and so is its mirror).
// Indices, not iterators: every step reads one column and writes another.
#[allow(clippy::needless_range_loop)]
fn mirror_upper(p: &mut [[f64; N]; N], rows: usize) {
    for j in 1..N {
        for i in 0..j.min(rows) {
            p[i][j] = p[j][i];
        }
    }
}

/// The covariance of the error state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Covariance {
    pub(crate) p: Mat,
}

impl Covariance {
    /// Propagates over `dt_s` with the attitude `r` (body to world) and the mean specific force
    /// `f_body`, adding `q_per_s` (the diagonal of the continuous process noise) × `dt_s`:
    /// `Φ P Φᵀ + Q dt` with `Φ = I + A dt`, i.e. `P + (A P + (A P)ᵀ) dt + A P Aᵀ dt² + Q dt`.
    /// Only the upper triangle is computed and mirrored (the result is symmetric to the bit), and
    /// only the rows the dynamics reach (`A`'s rows of the biases are zero, so are those of `A P`
    /// and the rows and columns of `A P Aᵀ`).
    pub(crate) fn propagate(
        &mut self,
        r: &Matrix3<f64>,
        f_body: &Vector3<f64>,
        q_per_s: &SVector<f64, N>,
        dt_s: f64,
    ) {
        let rf_cross = (r * f_body).cross_matrix();
        // The rows of `A P` the dynamics reach (the others are zero), and the block of `A P Aᵀ`
        // they make: its column `j` is `A` applied to row `j` of `A P`; beyond the dynamic rows,
        // to a zero row (zeros, of the signs `A` gives them).
        let ap = apply_dynamics(r, &rf_cross, &self.p);
        let apat = apply_dynamics(r, &rf_cross, &ap.transpose());
        let apat_beyond = apply_dynamics(r, &rf_cross, &SVector::<f64, N>::zeros());
        let dt2 = dt_s * dt_s;
        // On the column-major arrays (`[column][row]`), as in `correct`.
        let (ap, apat, apat_beyond) = (&ap.data.0, &apat.data.0, &apat_beyond.data.0[0]);
        let p = &mut self.p.data.0;
        for (j, column) in p.iter_mut().enumerate() {
            for (i, p_ij) in column.iter_mut().enumerate().take(j.min(DYNAMIC - 1) + 1) {
                let (ap_ji, apat_ij) = if j < DYNAMIC {
                    (ap[i][j], apat[j][i])
                } else {
                    (0.0, apat_beyond[i])
                };
                *p_ij = *p_ij + (ap[j][i] + ap_ji) * dt_s + apat_ij * dt2;
            }
        }
        mirror_upper(p, DYNAMIC);
        for i in 0..N {
            self.p[(i, i)] += q_per_s[i] * dt_s;
        }
    }

    /// The update by a measurement of innovation `y`, Jacobian `h` and noise covariance `r`:
    /// returns the error-state correction and the normalised innovation squared, or `None` when
    /// the innovation covariance is not positive definite (the update is then skipped).
    pub(crate) fn update<const M: usize>(
        &mut self,
        y: &SVector<f64, M>,
        h: &SMatrix<f64, M, N>,
        r: &SMatrix<f64, M, M>,
    ) -> Option<(SVector<f64, N>, f64)> {
        let pht = self.p * h.transpose();
        let s = h * pht + r;
        self.correct(&pht, s, y)
    }

    /// The gain, the correction and the normalised innovation squared from `P Hᵀ` and the
    /// innovation covariance `S`; `P` becomes `P − K (P Hᵀ)ᵀ` (`= P Hᵀ S⁻¹ H P`, symmetric: the
    /// upper triangle is computed and mirrored).
    fn correct<const M: usize>(
        &mut self,
        pht: &SMatrix<f64, N, M>,
        s: SMatrix<f64, M, M>,
        y: &SVector<f64, M>,
    ) -> Option<(SVector<f64, N>, f64)> {
        let s_inv = s.cholesky()?.inverse();
        let k = pht * s_inv;
        let correction = k * y;
        let nis = (y.transpose() * s_inv * y)[(0, 0)];
        // On the column-major arrays (`[column][row]`): the upper triangle, column by column (the
        // rows of a column contiguous), then mirrored.
        let (k, pht) = (&k.data.0, &pht.data.0);
        let p = &mut self.p.data.0;
        for (j, column) in p.iter_mut().enumerate() {
            for (i, p_ij) in column.iter_mut().enumerate().take(j + 1) {
                let mut d = 0.0;
                for m in 0..M {
                    d += k[m][i] * pht[m][j];
                }
                *p_ij -= d;
            }
        }
        mirror_upper(p, N);
        Some((correction, nis))
    }
}

impl Covariance {
    /// [`Self::update`] for a measurement of three consecutive error states from `offset` on
    /// (`H = [0 I 0]`: position, velocity or attitude), without multiplying by `H`.
    pub(crate) fn update_block(
        &mut self,
        offset: usize,
        y: &Vector3<f64>,
        r: &Matrix3<f64>,
    ) -> Option<(SVector<f64, N>, f64)> {
        let pht: SMatrix<f64, N, 3> = self.p.fixed_columns::<3>(offset).into_owned();
        let s = pht.fixed_rows::<3>(offset).into_owned() + r;
        self.correct(&pht, s, y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    /// The block update is the general one with `H = [0 I 0]`.
    #[test]
    fn the_block_update_equals_the_general_one() {
        let x = Mat::from_fn(|i, j| {
            ((i * 5 + j * 7) % 13) as f64 * 0.05 + if i == j { 1.0 } else { 0.0 }
        });
        let p0 = x * x.transpose();
        let y = Vector3::new(0.1, -0.2, 0.05);
        let r = Matrix3::from_diagonal(&Vector3::new(0.01, 0.02, 0.03));
        let mut h = SMatrix::<f64, 3, N>::zeros();
        h.fixed_view_mut::<3, 3>(0, V)
            .copy_from(&Matrix3::identity());
        let (mut a, mut b) = (Covariance { p: p0 }, Covariance { p: p0 });
        let (da, na) = a.update(&y, &h, &r).unwrap();
        let (db, nb) = b.update_block(V, &y, &r).unwrap();
        assert!((da - db).norm() < 1e-12 && (na - nb).abs() < 1e-12);
        assert!((a.p - b.p).norm() < 1e-12);
    }

    /// The sparse product equals the dense one.
    #[test]
    fn the_sparse_propagation_equals_phi_p_phi_transposed() {
        let r = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1).to_rotation_matrix();
        let r = *r.matrix();
        let f = Vector3::new(0.4, -0.3, 9.9);
        let mut a = Mat::zeros();
        a.fixed_view_mut::<3, 3>(P, V)
            .copy_from(&Matrix3::identity());
        a.fixed_view_mut::<3, 3>(V, TH)
            .copy_from(&-(r * f).cross_matrix());
        a.fixed_view_mut::<3, 3>(V, BA).copy_from(&-r);
        a.fixed_view_mut::<3, 3>(TH, BG).copy_from(&-r);
        let dt = 0.01;
        let phi = Mat::identity() + a * dt;
        let x = Mat::from_fn(|i, j| {
            ((i * 7 + j * 3) % 11) as f64 * 0.1 + if i == j { 2.0 } else { 0.0 }
        });
        let p0 = x * x.transpose();
        let q = SVector::<f64, N>::from_fn(|i, _| 1e-3 * (i + 1) as f64);
        let mut c = Covariance { p: p0 };
        c.propagate(&r, &f, &q, dt);
        let dense = phi * p0 * phi.transpose() + Mat::from_diagonal(&(q * dt));
        assert!(
            (c.p - dense).norm() < 1e-9 * dense.norm(),
            "{}",
            (c.p - dense).norm()
        );
    }
}
