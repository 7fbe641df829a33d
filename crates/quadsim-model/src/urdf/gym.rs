//! gym-pybullet-drones' URDF convention, read unchanged:
//!
//! ```xml
//! <properties arm="0.0397" kf="3.16e-10" km="7.94e-12" thrust2weight="2.25"
//!             drag_coeff_xy="9.1785e-7" drag_coeff_z="10.311e-7" … />
//! <link name="prop0_link"><inertial><origin xyz="0.028 -0.028 0"/>…</inertial></link>
//! ```
//! How quadsim maps it (following gym-pybullet-drones' `BaseAviary`):
//! - rotor `i` sits at the frame of `prop{i}_link` plus its inertial origin (where pybullet applies
//!   the thrust);
//! - thrust is `kf·rpm²` and the reaction torque `km·rpm²`, so `torque_per_thrust = km/kf`; rotors
//!   0 and 2 push the body about −z, 1 and 3 about +z — reversed for the model named `racer`, as
//!   gym-pybullet-drones does in code;
//! - each rotor's largest thrust is `thrust2weight·m·g/n`, its smallest 0, no motor lag;
//! - the drag `−drag_coeff·Σ(2π·rpm/60)·v_body` is linearised at hover rpm into
//!   `k_p = drag_coeff·n·ω_hover/m` (1/s) for x, y (`drag_coeff_xy`) and z (`drag_coeff_z`);
//!   no angular drag.
//! - ground effect from `gnd_eff_coeff` and `prop_radius` (both, or neither): gym-pybullet-drones'
//!   empirical form, [`crate::GroundEffect::Empirical`];
//! - downwash from `dw_coeff_1`, `dw_coeff_2`, `dw_coeff_3` and `prop_radius` (all, or no
//!   `dw_coeff_*`): [`crate::Downwash`], felt by the vehicles below it in a swarm that asks for it.

use nalgebra::{Point3, Vector3};
use roxmltree::Node;

use super::links::WeldedBody;
use super::xml::Context;
use crate::{Drag, ModelError, Rotor, Spin};

/// What the `<properties>` convention declares.
#[derive(Debug, Clone)]
pub struct GymProperties {
    /// Rotors `prop0_link`, `prop1_link`, … in order.
    pub rotors: Vec<Rotor>,
    /// Linearised drag.
    pub drag: Drag,
    /// Ground effect (`gnd_eff_coeff` with `prop_radius`).
    pub ground_effect: Option<crate::GroundEffect>,
    /// Downwash (`dw_coeff_1..3` with `prop_radius`).
    pub downwash: Option<crate::Downwash>,
}

/// The rotors' hubs: the inertial origins of `prop0_link`, `prop1_link`, … in the body frame,
/// in order, up to the first missing one.
fn prop_positions(robot: &urdf_rs::Robot, body: &WeldedBody) -> Vec<(String, Vector3<f64>)> {
    let mut positions = Vec::new();
    for i in 0.. {
        let name = format!("prop{i}_link");
        let Some(link) = robot.links.iter().find(|l| l.name == name) else {
            break;
        };
        let Some(pose) = body.link_poses.get(&name) else {
            break;
        };
        let o = &link.inertial.origin.xyz;
        positions.push((name, (pose * Point3::new(o[0], o[1], o[2])).coords));
    }
    positions
}

/// Ground effect from `gnd_eff_coeff` with `prop_radius`, when declared.
fn ground_effect(ctx: &Context, props: Node) -> Result<Option<crate::GroundEffect>, ModelError> {
    let inf = f64::INFINITY;
    Ok(if props.has_attribute("gnd_eff_coeff") {
        Some(crate::GroundEffect::Empirical {
            coefficient: ctx.number_in(props, "gnd_eff_coeff", 0.0, inf, ">= 0", None)?,
            rotor_radius_m: ctx.number_in(
                props,
                "prop_radius",
                f64::MIN_POSITIVE,
                inf,
                "> 0 m",
                None,
            )?,
        })
    } else {
        None
    })
}

/// Downwash from `dw_coeff_1`, `dw_coeff_2`, `dw_coeff_3` with `prop_radius`, when any
/// `dw_coeff_*` is declared (then all four are needed).
fn downwash(ctx: &Context, props: Node) -> Result<Option<crate::Downwash>, ModelError> {
    let declared = ["dw_coeff_1", "dw_coeff_2", "dw_coeff_3"]
        .iter()
        .any(|a| props.has_attribute(*a));
    if !declared {
        return Ok(None);
    }
    let inf = f64::INFINITY;
    Ok(Some(crate::Downwash {
        coeff_1_n: ctx.number_in(props, "dw_coeff_1", 0.0, inf, ">= 0 N", None)?,
        coeff_2: ctx.number_in(props, "dw_coeff_2", -inf, inf, "a number", None)?,
        coeff_3_m: ctx.number_in(props, "dw_coeff_3", -inf, inf, "a number (m)", None)?,
        rotor_radius_m: ctx.number_in(
            props,
            "prop_radius",
            f64::MIN_POSITIVE,
            inf,
            "> 0 m",
            None,
        )?,
    }))
}

pub(crate) fn parse(
    ctx: &Context,
    props: Node,
    robot: &urdf_rs::Robot,
    body: &WeldedBody,
) -> Result<GymProperties, ModelError> {
    let inf = f64::INFINITY;
    let kf = ctx.number_in(props, "kf", f64::MIN_POSITIVE, inf, "> 0 N/rpm²", None)?;
    let km = ctx.number_in(props, "km", 0.0, inf, ">= 0 N·m/rpm²", None)?;
    let thrust2weight = ctx.number_in(props, "thrust2weight", 1.0, inf, ">= 1 (to hover)", None)?;
    let drag_xy = ctx.number_in(props, "drag_coeff_xy", 0.0, inf, ">= 0", Some(0.0))?;
    let drag_z = ctx.number_in(props, "drag_coeff_z", 0.0, inf, ">= 0", Some(0.0))?;
    let _arm = ctx.number_in(props, "arm", f64::MIN_POSITIVE, inf, "> 0 m", Some(1.0))?;

    let positions = prop_positions(robot, body);
    let n = positions.len();
    if n == 0 {
        return Ok(GymProperties {
            rotors: Vec::new(),
            drag: Drag::none(),
            ground_effect: None,
            downwash: None,
        });
    }
    let mass = body.mass.mass_kg;
    let g = quadsim_core::STANDARD_GRAVITY_M_S2;
    let max_thrust_n = thrust2weight * mass * g / n as f64;
    let reversed = robot.name == "racer";
    let rotors = positions
        .into_iter()
        .enumerate()
        .map(|(i, (name, position_body))| {
            let even = i % 2 == 0;
            Rotor {
                name,
                position_body,
                spin: if even != reversed {
                    Spin::Ccw
                } else {
                    Spin::Cw
                },
                torque_per_thrust_m: km / kf,
                min_thrust_n: 0.0,
                max_thrust_n,
                time_constant_s: 0.0,
                motor: None,
            }
        })
        .collect();
    let hover_rpm = (mass * g / (n as f64 * kf)).sqrt();
    let hover_rad_s = hover_rpm * 2.0 * std::f64::consts::PI / 60.0;
    let per_coeff = n as f64 * hover_rad_s / mass;
    let drag = Drag {
        linear_per_s: Vector3::new(drag_xy * per_coeff, drag_xy * per_coeff, drag_z * per_coeff),
        angular_per_s: Vector3::zeros(),
    };
    let ground_effect = ground_effect(ctx, props)?;
    let downwash = downwash(ctx, props)?;
    Ok(GymProperties {
        rotors,
        drag,
        ground_effect,
        downwash,
    })
}
