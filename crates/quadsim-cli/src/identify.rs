//! `quadsim identify <vehicle> <log.csv>…`: the vehicle's parameters fitted to logged flights,
//! written as a vehicle file with each value's uncertainty.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use quadsim_experiments::identify::{Fitted, IdentifyOptions, identify_with};
use quadsim_experiments::replay::{FlightLog, load_vehicle};

use crate::Failure;
use crate::text_table::TextTable;

/// `quadsim identify <vehicle> <log>…`.
#[derive(Debug, Args)]
pub struct IdentifyArgs {
    /// The vehicle to identify (a URDF file, or a world file's vehicle): its mass, its rotors'
    /// places and spins are kept, its motor model's speeds read.
    vehicle: PathBuf,
    /// The training flights: flight-log CSV files (docs/validation.md).
    #[arg(required = true)]
    logs: Vec<PathBuf>,
    /// Write the identified vehicle (URDF with quadsim's extension) here.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Keep these at the vehicle file's values instead of fitting them (comma-separated: ixx,
    /// iyy, izz, com_x, com_y, torque_per_thrust), or at a value given as NAME=VALUE (izz=1.5e-4)
    /// — what the flights cannot tell apart.
    #[arg(long, value_name = "NAMES", value_delimiter = ',')]
    hold: Vec<String>,
    /// Fit one thrust constant for all rotors (the same propellers), even where the flights
    /// would tell them apart.
    #[arg(long)]
    one_thrust_constant: bool,
    /// Pair each logged state with the rotor speeds logged this many samples before it (a log
    /// whose speed telemetry leads its state estimate).
    #[arg(long, value_name = "SAMPLES", default_value_t = 0)]
    speeds_delay: usize,
    /// Print JSON instead of the table.
    #[arg(long)]
    json: bool,
}

/// Each parameter: its name and unit, its fitted value, the vehicle file's.
fn rows(
    model: &quadsim_model::VehicleModel,
    fitted: &quadsim_experiments::identify::Identified,
) -> Vec<(String, Fitted, Option<f64>)> {
    let inertia = model.mass().inertia_body;
    let com = model.mass().com_body;
    let mut rows: Vec<(String, Fitted, Option<f64>)> = model
        .rotors()
        .iter()
        .zip(&fitted.thrust_constants)
        .map(|(r, k)| {
            let file = r.motor.map(|m| m.thrust_constant);
            (format!("{} k_f (N/(rad/s)²)", r.name), *k, file)
        })
        .collect();
    for (i, axis) in ["ixx", "iyy", "izz"].iter().enumerate() {
        rows.push((
            format!("{axis} (kg·m²)"),
            fitted.inertia_kg_m2[i],
            Some(inertia[(i, i)]),
        ));
    }
    for (i, axis) in ["x", "y"].iter().enumerate() {
        rows.push((
            format!("com {axis} (m)"),
            fitted.com_body_m[i],
            Some(com[i]),
        ));
    }
    let c_m = model.rotors().first().map(|r| r.torque_per_thrust_m);
    rows.push((
        "torque per thrust (m)".into(),
        fitted.torque_per_thrust_m,
        c_m,
    ));
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        let file = Some(model.drag.linear_per_s[i]);
        rows.push((
            format!("drag {axis} (1/s)"),
            fitted.drag_linear_per_s[i],
            file,
        ));
    }
    rows
}

pub(crate) fn identify_command(args: &IdentifyArgs) -> Result<(), Failure> {
    let model = load_vehicle(&args.vehicle)?;
    let logs = args
        .logs
        .iter()
        .map(|p| FlightLog::read_csv(p).map(|l| l.with_speeds_delayed(args.speeds_delay)))
        .collect::<Result<Vec<_>, _>>()?;
    let held: Vec<&str> = args.hold.iter().map(String::as_str).collect();
    let options = IdentifyOptions {
        held: &held,
        one_thrust_constant: args.one_thrust_constant,
    };
    let fitted = identify_with(&model, &logs, &options).map_err(|e| {
        Failure::bad_input(anyhow::Error::new(e).context(format!(
            "identifying {} from {}",
            args.vehicle.display(),
            args.logs
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )))
    })?;
    if let Some(out) = &args.out {
        let text = fitted.vehicle_urdf(&model)?;
        std::fs::write(out, text).with_context(|| format!("writing {}", out.display()))?;
    }
    if args.json {
        let json = serde_json::to_string_pretty(&fitted).context("encoding the result")?;
        println!("{json}");
        return Ok(());
    }
    println!(
        "{} identified from {} sample intervals of {} flight(s)",
        model.name,
        fitted.intervals,
        logs.len()
    );
    let rows = rows(&model, &fitted);
    let table = TextTable {
        header: ["parameter", "identified", "± std error", "vehicle file"]
            .map(String::from)
            .to_vec(),
        rows: rows
            .into_iter()
            .map(|(name, f, file)| {
                vec![
                    name,
                    format!("{:.5e}", f.value),
                    format!("{:.1e}", f.std_error),
                    file.map_or("—".into(), |v| format!("{v:.5e}")),
                ]
            })
            .collect(),
        label_columns: 1,
    };
    print!("{}", table.aligned());
    if fitted.spins_reversed {
        println!(
            "the flights yaw the vehicle against the file's rotor spins: the torque per thrust \
             is given positive, every rotor's spin reversed"
        );
    }
    if let Some(out) = &args.out {
        println!("wrote {}", out.display());
    }
    Ok(())
}
