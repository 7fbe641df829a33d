use nalgebra::{SMatrix, Vector3, Vector4};
use quadsim_core::{MAX_ROTORS, RotorVec};

use crate::Rotor;

/// The map between rotor thrusts and the body wrench `(u_T, u_φ, u_θ, u_ψ)` (collective thrust and
/// torques about the centre of mass), and its inverse with prioritised desaturation.
///
/// The forward map is `w = A T` with column `i` of `A` equal to
/// `[1, (r_i × ẑ) + s_i c_i ẑ]` (`r_i` the rotor position relative to the centre of mass, `s_i` its
/// spin sign, `c_i` its torque per thrust). For the paper's plus layout this is exactly
/// `u_T = ΣT`, `u_φ = l(T1 − T3)`, `u_θ = l(T2 − T4)`, `u_ψ = c(−T1 + T2 − T3 + T4)`, and the
/// inverse is the 4×4 inverse; other layouts use the pseudo-inverse `Aᵀ(AAᵀ)⁻¹`.
///
/// When the rotors are limited and a wrench does not fit, [`Mixer::allocate`] gives up in this
/// order (the desaturation of real flight stacks): the collective thrust is kept (clamped to what
/// the rotors can make), roll/pitch torque is scaled down until it fits, and yaw gets whatever room
/// is left. A plain per-rotor clamp instead lets the weak yaw channel eat the thrust range.
#[derive(Debug, Clone, PartialEq)]
pub struct Mixer {
    rotor_count: usize,
    allocation: SMatrix<f64, 4, MAX_ROTORS>,
    inverse: SMatrix<f64, MAX_ROTORS, 4>,
    min_thrust_n: RotorVec,
    max_thrust_n: RotorVec,
    limited: bool,
    /// Rotor thrusts per newton of collective thrust (no torque).
    per_newton: RotorVec,
    /// The collective thrusts every rotor can make without leaving its limits, `(lo, hi)` N
    /// (`lo > hi` when none can).
    collective_range_n: (f64, f64),
}

/// The rotor thrusts chosen for a wrench, and how much of the wrench had to be given up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocation {
    /// Thrust per rotor, N, within the rotor limits when the mixer is limited.
    pub rotor_thrusts_n: RotorVec,
    /// Fraction of the requested roll/pitch torque kept, in `[0, 1]`.
    pub roll_pitch_scale: f64,
    /// Fraction of the requested yaw torque kept, in `[0, 1]`.
    pub yaw_scale: f64,
    /// True when the collective thrust had to be clamped.
    pub thrust_clamped: bool,
}

impl Allocation {
    /// True when any part of the requested wrench was given up.
    pub fn saturated(&self) -> bool {
        self.thrust_clamped || self.roll_pitch_scale < 1.0 || self.yaw_scale < 1.0
    }
}

/// Why rotors make no mixer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MixerError {
    /// No rotors, or more than a mixer holds.
    #[error("{count} rotors; allowed: 1 to {max}")]
    RotorCount {
        /// Rotors given.
        count: usize,
        /// The most a mixer holds ([`MAX_ROTORS`]).
        max: usize,
    },
    /// The allocation matrix is not of rank 4: the rotors cannot make independent thrust, roll,
    /// pitch and yaw.
    #[error(
        "the rotors cannot produce independent thrust, roll, pitch and yaw torques; allowed: a \
         layout whose allocation matrix has rank 4"
    )]
    Uncontrollable,
}

impl Mixer {
    /// Builds the mixer of `rotors` about the centre of mass `com_body`; `limited` selects whether
    /// thrusts are held to each rotor's `[min, max]`.
    ///
    /// # Errors
    /// [`MixerError::RotorCount`] for no rotors or too many, [`MixerError::Uncontrollable`] when
    /// the allocation matrix is not of rank 4.
    pub fn new(
        rotors: &[Rotor],
        com_body: &Vector3<f64>,
        limited: bool,
    ) -> Result<Self, MixerError> {
        let n = rotors.len();
        if n == 0 || n > MAX_ROTORS {
            return Err(MixerError::RotorCount {
                count: n,
                max: MAX_ROTORS,
            });
        }
        let a = Self::allocation_matrix(rotors, com_body);
        if Self::weakest_direction(&a).0 < 1e-9 {
            return Err(MixerError::Uncontrollable);
        }
        let gram = a * a.transpose();
        let inverse = a.transpose() * gram.try_inverse().ok_or(MixerError::Uncontrollable)?;
        let mut min_thrust_n = RotorVec::zeros(n);
        let mut max_thrust_n = RotorVec::zeros(n);
        for (i, r) in rotors.iter().enumerate() {
            min_thrust_n[i] = r.min_thrust_n;
            max_thrust_n[i] = r.max_thrust_n;
        }
        let mut mixer = Self {
            rotor_count: n,
            allocation: a,
            inverse,
            min_thrust_n,
            max_thrust_n,
            limited,
            per_newton: RotorVec::zeros(n),
            collective_range_n: (f64::NEG_INFINITY, f64::INFINITY),
        };
        // The collective thrust's share of every allocation, once per mixer.
        mixer.per_newton = mixer.solve(Vector4::new(1.0, 0.0, 0.0, 0.0));
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for i in 0..n {
            let a = mixer.per_newton[i];
            if a > 0.0 {
                lo = lo.max(mixer.min_thrust_n[i] / a);
                hi = hi.min(mixer.max_thrust_n[i] / a);
            } else if a < 0.0 {
                lo = lo.max(mixer.max_thrust_n[i] / a);
                hi = hi.min(mixer.min_thrust_n[i] / a);
            }
        }
        mixer.collective_range_n = (lo, hi);
        Ok(mixer)
    }

    fn allocation_matrix(rotors: &[Rotor], com_body: &Vector3<f64>) -> SMatrix<f64, 4, MAX_ROTORS> {
        let mut a = SMatrix::<f64, 4, MAX_ROTORS>::zeros();
        for (i, r) in rotors.iter().enumerate().take(MAX_ROTORS) {
            let arm = r.position_body - com_body;
            let torque = arm.cross(&r.axis_body()) + r.reaction_torque_body(1.0);
            a[(0, i)] = 1.0;
            a[(1, i)] = torque.x;
            a[(2, i)] = torque.y;
            a[(3, i)] = torque.z;
        }
        a
    }

    /// The wrench component the rotors can least produce, in words (`"yaw torque"`, …).
    pub fn weakest_axis(rotors: &[Rotor], com_body: &Vector3<f64>) -> &'static str {
        let (_, direction) = Self::weakest_direction(&Self::allocation_matrix(rotors, com_body));
        let k = direction.iamax();
        [
            "collective thrust",
            "roll torque",
            "pitch torque",
            "yaw torque",
        ][k]
    }

    /// The smallest singular value of the row-normalised allocation matrix and the wrench direction
    /// it belongs to (`[thrust, roll, pitch, yaw]`): what the rotors can hardly produce.
    pub(crate) fn weakest_direction(a: &SMatrix<f64, 4, MAX_ROTORS>) -> (f64, Vector4<f64>) {
        let mut normalised = *a;
        for row in 0..4 {
            let norm = a.row(row).norm();
            if norm > 0.0 {
                normalised.row_mut(row).scale_mut(1.0 / norm);
            }
        }
        let gram = normalised * normalised.transpose();
        let eig = gram.symmetric_eigen();
        let (k, value) = eig
            .eigenvalues
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .map(|(k, v)| (k, *v))
            .unwrap_or((0, 0.0));
        (
            value.max(0.0).sqrt(),
            eig.eigenvectors.column(k).into_owned(),
        )
    }

    /// Number of rotors.
    pub fn rotor_count(&self) -> usize {
        self.rotor_count
    }

    /// True when thrusts are held to the rotor limits.
    pub fn is_limited(&self) -> bool {
        self.limited
    }

    /// The forward map: collective thrust (N) and body torque (N·m) of the given rotor thrusts.
    pub fn wrench(&self, thrusts: &RotorVec) -> (f64, Vector3<f64>) {
        let mut w = Vector4::zeros();
        for i in 0..self.rotor_count {
            w += self.allocation.column(i) * thrusts[i];
        }
        (w[0], Vector3::new(w[1], w[2], w[3]))
    }

    /// Clamps rotor thrusts into the rotor limits (when the mixer is limited).
    pub fn clamp(&self, thrusts: &RotorVec) -> RotorVec {
        let mut out = *thrusts;
        if self.limited {
            for i in 0..self.rotor_count {
                out[i] = out[i].clamp(self.min_thrust_n[i], self.max_thrust_n[i]);
            }
        }
        out
    }

    fn solve(&self, w: Vector4<f64>) -> RotorVec {
        let t = self.inverse * w;
        RotorVec::from_slice(&t.as_slice()[..self.rotor_count])
    }

    /// The largest `s` in `[0, 1]` such that `base + s·delta` stays in the rotor limits.
    fn largest_fitting_scale(&self, base: &RotorVec, delta: &RotorVec) -> f64 {
        let mut s: f64 = 1.0;
        for i in 0..self.rotor_count {
            let d = delta[i];
            if d > 0.0 {
                s = s.min((self.max_thrust_n[i] - base[i]) / d);
            } else if d < 0.0 {
                s = s.min((self.min_thrust_n[i] - base[i]) / d);
            }
        }
        s.clamp(0.0, 1.0)
    }

    /// Rotor thrusts for collective thrust `thrust_n` (N) and body torque `torque_body` (N·m),
    /// desaturated with priorities when limited (see the type's docs).
    pub fn allocate(&self, thrust_n: f64, torque_body: &Vector3<f64>) -> Allocation {
        let n = self.rotor_count;
        if !self.limited {
            return Allocation {
                rotor_thrusts_n: self.solve(Vector4::new(
                    thrust_n,
                    torque_body.x,
                    torque_body.y,
                    torque_body.z,
                )),
                roll_pitch_scale: 1.0,
                yaw_scale: 1.0,
                thrust_clamped: false,
            };
        }
        // 1. Collective thrust: t0 = u_T·a, clamped so that every rotor is within its limits.
        let per_newton = self.per_newton;
        let (lo, hi) = self.collective_range_n;
        let collective = if lo <= hi {
            thrust_n.clamp(lo, hi)
        } else {
            0.5 * (lo + hi)
        };
        let thrust_clamped = collective != thrust_n;
        let mut base = RotorVec::zeros(n);
        for i in 0..n {
            base[i] = per_newton[i] * collective;
        }
        // 2. Roll and pitch, scaled together to fit.
        let roll_pitch = self.solve(Vector4::new(0.0, torque_body.x, torque_body.y, 0.0));
        let roll_pitch_scale = self.largest_fitting_scale(&base, &roll_pitch);
        for i in 0..n {
            base[i] += roll_pitch_scale * roll_pitch[i];
        }
        // 3. Yaw, with whatever room is left.
        let yaw = self.solve(Vector4::new(0.0, 0.0, 0.0, torque_body.z));
        let yaw_scale = self.largest_fitting_scale(&base, &yaw);
        for i in 0..n {
            base[i] += yaw_scale * yaw[i];
        }
        Allocation {
            // The clamp only removes rounding: every step above stays within the limits.
            rotor_thrusts_n: self.clamp(&base),
            roll_pitch_scale,
            yaw_scale,
            thrust_clamped,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Spin;

    fn rotor(x: f64, y: f64, spin: Spin, c: f64, max: f64) -> Rotor {
        Rotor {
            name: String::new(),
            position_body: Vector3::new(x, y, 0.0),
            spin,
            torque_per_thrust_m: c,
            min_thrust_n: 0.0,
            max_thrust_n: max,
            time_constant_s: 0.0,
            motor: None,
        }
    }

    /// The paper's plus layout: rotors 1, 3 on the body y axis, 2, 4 on the x axis.
    fn paper_rotors() -> Vec<Rotor> {
        let (l, c) = (0.4, 0.05);
        vec![
            rotor(0.0, l, Spin::Ccw, c, 12.0),
            rotor(-l, 0.0, Spin::Cw, c, 12.0),
            rotor(0.0, -l, Spin::Ccw, c, 12.0),
            rotor(l, 0.0, Spin::Cw, c, 12.0),
        ]
    }

    /// gym-pybullet-drones' cf2x "X" layout.
    fn cf2x_rotors() -> Vec<Rotor> {
        let (a, c, max) = (0.028, 7.94e-12 / 3.16e-10, 0.149);
        vec![
            rotor(a, -a, Spin::Ccw, c, max),
            rotor(-a, -a, Spin::Cw, c, max),
            rotor(-a, a, Spin::Ccw, c, max),
            rotor(a, a, Spin::Cw, c, max),
        ]
    }

    #[test]
    fn forward_map_is_the_papers_map() {
        let m = Mixer::new(&paper_rotors(), &Vector3::zeros(), false).unwrap();
        let t = RotorVec::from_slice(&[1.0, 2.0, 3.0, 4.5]);
        let (u_t, tau) = m.wrench(&t);
        assert!((u_t - 10.5).abs() < 1e-12);
        assert!((tau.x - 0.4 * (1.0 - 3.0)).abs() < 1e-12);
        assert!((tau.y - 0.4 * (2.0 - 4.5)).abs() < 1e-12);
        assert!((tau.z - 0.05 * (-1.0 + 2.0 - 3.0 + 4.5)).abs() < 1e-12);
    }

    fn round_trip(rotors: &[Rotor], thrusts: &[f64]) {
        for limited in [false, true] {
            let m = Mixer::new(rotors, &Vector3::zeros(), limited).unwrap();
            let t = RotorVec::from_slice(thrusts);
            let (u_t, tau) = m.wrench(&t);
            let back = m.allocate(u_t, &tau);
            assert!(!back.saturated(), "limited={limited}: {back:?}");
            for i in 0..t.len() {
                assert!(
                    (back.rotor_thrusts_n[i] - t[i]).abs() < 1e-9 * t[i].abs().max(1e-3),
                    "limited={limited} rotor {i}: {} vs {}",
                    back.rotor_thrusts_n[i],
                    t[i]
                );
            }
        }
    }

    #[test]
    fn round_trips_for_the_paper_layout() {
        round_trip(&paper_rotors(), &[4.0, 6.5, 5.0, 3.2]);
    }

    #[test]
    fn round_trips_for_the_cf2x_layout() {
        round_trip(&cf2x_rotors(), &[0.061, 0.07, 0.065, 0.059]);
    }

    #[test]
    fn under_saturation_keeps_thrust_and_roll_pitch_and_gives_up_yaw_first() {
        let m = Mixer::new(&paper_rotors(), &Vector3::zeros(), true).unwrap();
        // Hover thrust, a modest roll torque, and a yaw torque far beyond what fits.
        let torque = Vector3::new(1.0, -0.5, 3.0);
        let a = m.allocate(19.62, &torque);
        let (u_t, tau) = m.wrench(&a.rotor_thrusts_n);
        assert!((u_t - 19.62).abs() < 1e-9);
        assert!((tau.x - 1.0).abs() < 1e-9 && (tau.y + 0.5).abs() < 1e-9);
        assert_eq!(a.roll_pitch_scale, 1.0);
        assert!(a.yaw_scale < 1.0 && tau.z > 0.0 && tau.z < 3.0);
        // Roll/pitch too large: scaled down together, yaw gets nothing, thrust kept.
        let a = m.allocate(19.62, &Vector3::new(30.0, 10.0, 0.2));
        let (u_t, tau) = m.wrench(&a.rotor_thrusts_n);
        assert!((u_t - 19.62).abs() < 1e-9);
        assert!(a.roll_pitch_scale < 1.0);
        assert!((tau.x / tau.y - 3.0).abs() < 1e-9, "direction kept");
    }

    #[test]
    fn never_returns_a_thrust_outside_the_limits() {
        for rotors in [paper_rotors(), cf2x_rotors()] {
            let m = Mixer::new(&rotors, &Vector3::zeros(), true).unwrap();
            let max = rotors[0].max_thrust_n;
            let mut seed = 12345u64;
            let mut next = || {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
            };
            for _ in 0..2000 {
                let thrust = (next() + 0.5) * 6.0 * max;
                let torque = Vector3::new(next(), next(), next()) * 2.0 * max;
                let a = m.allocate(thrust, &torque);
                for t in a.rotor_thrusts_n.iter() {
                    assert!(*t >= 0.0 && *t <= max, "{t} outside [0, {max}]");
                }
            }
        }
    }

    #[test]
    fn collinear_rotors_are_not_controllable() {
        let rotors = vec![
            rotor(0.1, 0.0, Spin::Ccw, 0.05, 1.0),
            rotor(-0.1, 0.0, Spin::Cw, 0.05, 1.0),
            rotor(0.2, 0.0, Spin::Ccw, 0.05, 1.0),
            rotor(-0.2, 0.0, Spin::Cw, 0.05, 1.0),
        ];
        assert!(Mixer::new(&rotors, &Vector3::zeros(), true).is_err());
    }

    #[test]
    fn equal_spins_cannot_control_yaw() {
        let mut rotors = paper_rotors();
        for r in &mut rotors {
            r.spin = Spin::Cw;
        }
        assert!(Mixer::new(&rotors, &Vector3::zeros(), true).is_err());
    }
}
