//! quadsim's URDF extension: rotors and aerodynamics in a `<quadsim>` element under `<robot>`.
//!
//! ```xml
//! <quadsim version="1">
//!   <!-- acceleration-level damping per body axis, 1/s: f_p = -k_p v_air, f_a = -k_a ω -->
//!   <drag linear="0.01 0.01 0.01" angular="0.012 0.012 0.012"/>
//!   <!-- defaults for every rotor; each <rotor> may override any of them -->
//!   <rotors torque_per_thrust="0.05" min_thrust="0" max_thrust="12" time_constant="0">
//!     <rotor name="rotor1" xyz="0 0.4 0" spin="ccw"/>
//!     …
//!   </rotors>
//! </quadsim>
//! ```
//! See `models/README.md` for every attribute with its unit and allowed range.

use nalgebra::Vector3;
use roxmltree::Node;

use super::xml::Context;
use crate::{Drag, ModelError, MotorSpeed, Rotor, Spin};

/// What the extension declares.
#[derive(Debug, Clone)]
pub struct Extension {
    /// Rotors in document order.
    pub rotors: Vec<Rotor>,
    /// Drag coefficients (zero when `<drag>` is absent).
    pub drag: Drag,
    /// `<ground_effect rotor_radius="…"/>`: Cheeseman–Bennett's.
    pub ground_effect: Option<crate::GroundEffect>,
    /// `<downwash coeff_1="…" coeff_2="…" coeff_3="…" rotor_radius="…"/>`: the empirical model's
    /// coefficients ([`crate::Downwash`]).
    pub downwash: Option<crate::Downwash>,
}

/// The value of `attribute` on `rotor`, or else on its `<rotors>` parent, or `default`.
fn inherited(
    ctx: &Context,
    rotor: Node,
    attribute: &str,
    lo: f64,
    hi: f64,
    allowed: &str,
    default: Option<f64>,
) -> Result<f64, ModelError> {
    let parent_value = match rotor.parent_element().filter(|p| p.has_tag_name("rotors")) {
        Some(p) if p.has_attribute(attribute) => {
            Some(ctx.number_in(p, attribute, lo, hi, allowed, None)?)
        }
        _ => default,
    };
    ctx.number_in(rotor, attribute, lo, hi, allowed, parent_value)
}

pub(crate) fn parse(ctx: &Context, ext: Node) -> Result<Extension, ModelError> {
    if let Some(version) = ext.attribute("version")
        && version.trim() != "1"
    {
        return Err(ctx.out_of_range(ext, "version", version, "1"));
    }
    let drag = match ext.children().find(|n| n.has_tag_name("drag")) {
        Some(d) => parse_drag(ctx, d)?,
        None => Drag::none(),
    };
    let mut rotors = Vec::new();
    for node in ext.descendants().filter(|n| n.has_tag_name("rotor")) {
        let default_name = format!("rotor{}", rotors.len());
        rotors.push(parse_rotor(ctx, node, default_name)?);
    }
    let ground_effect = match ext.children().find(|n| n.has_tag_name("ground_effect")) {
        Some(g) => Some(crate::GroundEffect::CheesemanBennett {
            rotor_radius_m: ctx.number_in(
                g,
                "rotor_radius",
                f64::MIN_POSITIVE,
                10.0,
                "> 0 m, at most 10",
                None,
            )?,
        }),
        None => None,
    };
    let downwash = match ext.children().find(|n| n.has_tag_name("downwash")) {
        Some(d) => Some(parse_downwash(ctx, d)?),
        None => None,
    };
    Ok(Extension {
        rotors,
        drag,
        ground_effect,
        downwash,
    })
}

/// `<downwash coeff_1="…" coeff_2="…" coeff_3="…" rotor_radius="…"/>`, every attribute needed.
fn parse_downwash(ctx: &Context, d: Node) -> Result<crate::Downwash, ModelError> {
    let inf = f64::INFINITY;
    Ok(crate::Downwash {
        coeff_1_n: ctx.number_in(d, "coeff_1", 0.0, inf, ">= 0 N", None)?,
        coeff_2: ctx.number_in(d, "coeff_2", -inf, inf, "a number", None)?,
        coeff_3_m: ctx.number_in(d, "coeff_3", -inf, inf, "a number (m)", None)?,
        rotor_radius_m: ctx.number_in(
            d,
            "rotor_radius",
            f64::MIN_POSITIVE,
            10.0,
            "> 0 m, at most 10",
            None,
        )?,
    })
}

/// `<drag linear="…" angular="…"/>`: each coefficient ≥ 0 (1/s).
fn parse_drag(ctx: &Context, d: Node) -> Result<Drag, ModelError> {
    let linear = ctx.vector3(d, "linear")?.unwrap_or_else(Vector3::zeros);
    let angular = ctx.vector3(d, "angular")?.unwrap_or_else(Vector3::zeros);
    if linear.iter().any(|x| *x < 0.0) {
        let text = d.attribute("linear").unwrap_or_default();
        return Err(ctx.out_of_range(d, "linear", text, "three numbers >= 0 (1/s)"));
    }
    if angular.iter().any(|x| *x < 0.0) {
        let text = d.attribute("angular").unwrap_or_default();
        return Err(ctx.out_of_range(d, "angular", text, "three numbers >= 0 (1/s)"));
    }
    Ok(Drag {
        linear_per_s: linear,
        angular_per_s: angular,
    })
}

/// One `<rotor>`: its hub, spin and limits (inherited from `<rotors>` where it leaves them out).
fn parse_rotor(ctx: &Context, node: Node, default_name: String) -> Result<Rotor, ModelError> {
    let name = node
        .attribute("name")
        .map(str::to_string)
        .unwrap_or(default_name);
    let position_body = ctx
        .vector3(node, "xyz")?
        .ok_or_else(|| ctx.missing(node, "xyz=\"x y z\" (rotor hub in the base link frame, m)"))?;
    let spin = match node.attribute("spin") {
        Some("ccw") => Spin::Ccw,
        Some("cw") => Spin::Cw,
        Some(other) => {
            return Err(ctx.out_of_range(
                node,
                "spin",
                other,
                "\"ccw\" or \"cw\" (seen from above)",
            ));
        }
        None => return Err(ctx.missing(node, "spin=\"ccw\" or spin=\"cw\" (seen from above)")),
    };
    let inf = f64::INFINITY;
    let torque_per_thrust_m = inherited(ctx, node, "torque_per_thrust", 0.0, inf, ">= 0 m", None)?;
    let motor = parse_motor(ctx, node)?;
    let max_thrust_n = match motor {
        // A speed-modelled motor's largest thrust is its largest speed's.
        Some(m) if !has_inherited(node, "max_thrust") => m.thrust_n(m.max_speed_rad_s),
        _ => inherited(
            ctx,
            node,
            "max_thrust",
            f64::MIN_POSITIVE,
            inf,
            "> 0 N",
            None,
        )?,
    };
    let min_thrust_n = inherited(
        ctx,
        node,
        "min_thrust",
        -inf,
        inf,
        "< max_thrust N",
        Some(0.0),
    )?;
    if min_thrust_n >= max_thrust_n {
        let text = format!("{min_thrust_n}");
        return Err(ctx.out_of_range(
            node,
            "min_thrust",
            &text,
            &format!("< max_thrust = {max_thrust_n} N"),
        ));
    }
    let time_constant_s = inherited(ctx, node, "time_constant", 0.0, inf, ">= 0 s", Some(0.0))?;
    Ok(Rotor {
        name,
        position_body,
        spin,
        torque_per_thrust_m,
        min_thrust_n,
        max_thrust_n,
        time_constant_s,
        motor,
    })
}

/// Whether `attribute` is on `rotor` or on its `<rotors>` parent.
fn has_inherited(rotor: Node, attribute: &str) -> bool {
    rotor.has_attribute(attribute)
        || rotor
            .parent_element()
            .is_some_and(|p| p.has_tag_name("rotors") && p.has_attribute(attribute))
}

/// The rotor-speed motor of `rotor`: present when `motor_constant` is (on it or on `<rotors>`),
/// then with `max_rot_velocity` required and `time_constant_up` / `time_constant_down`
/// defaulting to 0.
fn parse_motor(ctx: &Context, node: Node) -> Result<Option<MotorSpeed>, ModelError> {
    if !has_inherited(node, "motor_constant") {
        for attribute in ["time_constant_up", "time_constant_down", "max_rot_velocity"] {
            if has_inherited(node, attribute) {
                return Err(ctx.missing(
                    node,
                    "motor_constant=\"k_f\" (N/(rad/s)^2, > 0): the speed-model attributes need it",
                ));
            }
        }
        return Ok(None);
    }
    let inf = f64::INFINITY;
    let positive = f64::MIN_POSITIVE;
    let thrust_constant = inherited(
        ctx,
        node,
        "motor_constant",
        positive,
        inf,
        "> 0 N/(rad/s)^2",
        None,
    )?;
    if !has_inherited(node, "max_rot_velocity") {
        return Err(ctx.missing(node, "max_rot_velocity=\"ω_max\" (rad/s, > 0)"));
    }
    let max_speed_rad_s = inherited(
        ctx,
        node,
        "max_rot_velocity",
        positive,
        inf,
        "> 0 rad/s",
        None,
    )?;
    let up = inherited(ctx, node, "time_constant_up", 0.0, inf, ">= 0 s", Some(0.0))?;
    let down = inherited(
        ctx,
        node,
        "time_constant_down",
        0.0,
        inf,
        ">= 0 s",
        Some(0.0),
    )?;
    Ok(Some(MotorSpeed {
        thrust_constant,
        time_constant_up_s: up,
        time_constant_down_s: down,
        max_speed_rad_s,
    }))
}
