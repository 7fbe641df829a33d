use nalgebra::{Matrix3, Vector3};
use quadsim_core::{VehicleState, euler};
use quadsim_model::VehicleModel;

use crate::ExternalForces;

/// The paper's design model (1) integrated with classic fourth-order Runge–Kutta:
///
/// ```text
/// ṗ = v
/// v̇ = Φ(Θ) u_T/m − g ẑ + (F_drag(v) + F_dist)/m
/// Θ̇ = Ψ(Θ) ω
/// ω̇ = J⁻¹ (u_ω + τ_drag(ω) + τ_dist)        [− J⁻¹ ω × Jω with `gyroscopic`]
/// ```
/// `u_T` and `u_ω` come from the rotor thrusts through the vehicle's mixer (thrust moments about the
/// centre of mass and reaction torques); rotor thrusts and disturbances are held over the step,
/// drag is evaluated at every stage. The state is Euler angles, so pitch must stay inside ±90°.
#[derive(Debug, Clone)]
pub struct ModelBackend {
    p: Vector3<f64>,
    v: Vector3<f64>,
    rpy: Vector3<f64>,
    omega: Vector3<f64>,
    dt_s: f64,
    mass_kg: f64,
    inertia: Matrix3<f64>,
    inertia_inv: Matrix3<f64>,
    gravity: f64,
    drag: quadsim_model::Drag,
    gyroscopic: bool,
    mixer: quadsim_model::Mixer,
}

#[derive(Clone, Copy)]
struct Derivative {
    p: Vector3<f64>,
    v: Vector3<f64>,
    rpy: Vector3<f64>,
    omega: Vector3<f64>,
}

impl ModelBackend {
    /// The model of `vehicle` at `initial`, stepped every `dt_s`.
    pub fn new(
        vehicle: &VehicleModel,
        initial: &VehicleState,
        dt_s: f64,
        gyroscopic: bool,
    ) -> Self {
        let inertia = vehicle.mass().inertia_body;
        Self {
            p: initial.position_world,
            v: initial.velocity_world,
            rpy: initial.euler_rpy(),
            omega: initial.rates_body,
            dt_s,
            mass_kg: vehicle.mass().mass_kg,
            inertia,
            inertia_inv: inertia.try_inverse().unwrap_or_else(Matrix3::zeros),
            gravity: vehicle.gravity_m_s2,
            drag: vehicle.drag,
            gyroscopic,
            mixer: vehicle.mixer().clone(),
        }
    }

    /// The vehicle's state.
    pub fn state(&self) -> VehicleState {
        VehicleState {
            position_world: self.p,
            velocity_world: self.v,
            attitude: euler::quaternion_from_rpy(&self.rpy),
            rates_body: self.omega,
        }
    }

    /// Euler angles `Θ` (rad) as integrated.
    pub fn euler_rpy(&self) -> Vector3<f64> {
        self.rpy
    }

    fn derivative(
        &self,
        v: &Vector3<f64>,
        rpy: &Vector3<f64>,
        omega: &Vector3<f64>,
        thrust_n: f64,
        torque_body: &Vector3<f64>,
        forces: &ExternalForces,
    ) -> Derivative {
        // One sin/cos of each angle for the rotation, Φ and Ψ of this evaluation.
        let trig = euler::EulerTrig::new(rpy);
        let rotation = trig.rotation_world_from_body();
        let airspeed = v - forces.wind_world;
        let drag_force = self
            .drag
            .force_world_rotated(self.mass_kg, &rotation, &airspeed);
        let thrust_direction = rotation.column(2).into_owned();
        let acceleration = thrust_direction * (thrust_n / self.mass_kg)
            - Vector3::new(0.0, 0.0, self.gravity)
            + (drag_force + forces.disturbance.force_world) / self.mass_kg;
        let mut torque = torque_body
            + self.drag.torque_body(&self.inertia, omega)
            + forces.disturbance.torque_body;
        if self.gyroscopic {
            torque -= omega.cross(&(self.inertia * omega));
        }
        Derivative {
            p: *v,
            v: acceleration,
            rpy: trig.body_rates_to_euler_rates() * omega,
            omega: self.inertia_inv * torque,
        }
    }

    /// Advances the model by one step under `forces`.
    pub fn step(&mut self, forces: &ExternalForces) {
        let (thrust_n, torque_body) = self.mixer.wrench(&forces.rotor_thrusts_n);
        let h = self.dt_s;
        let f = |s: &Self, d: Option<(&Derivative, f64)>| {
            let (v, rpy, omega) = match d {
                None => (s.v, s.rpy, s.omega),
                Some((d, k)) => (s.v + d.v * k, s.rpy + d.rpy * k, s.omega + d.omega * k),
            };
            s.derivative(&v, &rpy, &omega, thrust_n, &torque_body, forces)
        };
        let k1 = f(self, None);
        let k2 = f(self, Some((&k1, h / 2.0)));
        let k3 = f(self, Some((&k2, h / 2.0)));
        let k4 = f(self, Some((&k3, h)));
        let combine = |a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>, d: Vector3<f64>| {
            (a + 2.0 * b + 2.0 * c + d) * (h / 6.0)
        };
        self.p += combine(k1.p, k2.p, k3.p, k4.p);
        self.v += combine(k1.v, k2.v, k3.v, k4.v);
        self.rpy += combine(k1.rpy, k2.rpy, k3.rpy, k4.rpy);
        self.omega += combine(k1.omega, k2.omega, k3.omega, k4.omega);
    }
}
