use crate::{Disturbance, VehicleParams, VehicleState, Wrench};

/// A wrench switched on at `start_s` and off at `end_s` (a gust, a bump, a payload drop).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepGust {
    /// The wrench while the gust blows.
    pub wrench: Wrench,
    /// When the gust starts, s.
    pub start_s: f64,
    /// When it stops, s (`f64::INFINITY` for a step that stays).
    pub end_s: f64,
}

impl Disturbance for StepGust {
    fn name(&self) -> &str {
        "step_gust"
    }

    fn wrench(&mut self, t_s: f64, _state: &VehicleState, _vehicle: &VehicleParams) -> Wrench {
        if t_s >= self.start_s && t_s < self.end_s {
            self.wrench
        } else {
            Wrench::zero()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn acts_only_inside_its_window() {
        let mut gust = StepGust {
            wrench: Wrench {
                force_world: Vector3::new(1.0, 0.0, 0.0),
                torque_body: Vector3::zeros(),
            },
            start_s: 1.0,
            end_s: 2.0,
        };
        let state = VehicleState::at_rest(Vector3::zeros());
        let params = VehicleParams::rigid_body(1.0, Matrix3::identity());
        assert_eq!(gust.wrench(0.5, &state, &params), Wrench::zero());
        assert_eq!(gust.wrench(1.5, &state, &params).force_world.x, 1.0);
        assert_eq!(gust.wrench(2.0, &state, &params), Wrench::zero());
    }
}
