//! `quadsim run`.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use quadsim_log::Recording;
use quadsim_metrics::{MetricsDefinition, PaperMetrics};
use quadsim_sim::BackendKind;
use quadsim_world::Scenario;
use serde::Serialize;

use crate::Failure;

/// `quadsim run <world>`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The world file.
    world: PathBuf,
    /// Print one JSON object instead of the human summary.
    #[arg(long)]
    json: bool,
    /// Override the world's dynamics backend.
    #[arg(long, value_parser = parse_backend)]
    backend: Option<BackendKind>,
}

fn parse_backend(s: &str) -> Result<BackendKind, String> {
    s.parse()
}

#[derive(Serialize)]
struct JsonSummary<'a> {
    world: &'a str,
    vehicle: &'a str,
    controller: String,
    backend: BackendKind,
    outcome: &'static str,
    outcome_detail: &'a quadsim_sim::Outcome,
    outcome_message: String,
    sim_time_s: f64,
    steps: u64,
    wall_time_s: f64,
    real_time_factor: f64,
    final_position_error_m: f64,
    max_position_error_m: f64,
    rms_position_error_m: f64,
    saturated_steps: u64,
    final_position_world: [f64; 3],
    metrics: JsonMetrics,
    variants: Vec<JsonVariant>,
    obstacles: usize,
    certified: Option<bool>,
    contacts: &'a [quadsim_sim::Contact],
}

#[derive(Serialize)]
struct JsonMetrics {
    convergence_time_s: [f64; 3],
    tracking_std_m: [f64; 3],
    tracking_std_no_transient_m: [f64; 3],
    control_effort: quadsim_metrics::ControlEffort,
    funnel_violations: quadsim_metrics::FunnelViolations,
    estimation_rms: std::collections::BTreeMap<String, f64>,
    estimation: Vec<quadsim_metrics::EstimationError>,
}

impl From<&PaperMetrics> for JsonMetrics {
    fn from(m: &PaperMetrics) -> Self {
        Self {
            convergence_time_s: m.convergence_time_s,
            tracking_std_m: m.tracking_std_m,
            tracking_std_no_transient_m: m.tracking_std_no_transient_m,
            control_effort: m.control_effort,
            funnel_violations: m.funnel_violations.clone(),
            estimation_rms: m
                .estimation
                .iter()
                .map(|e| (e.channel.clone(), e.rms))
                .collect(),
            estimation: m.estimation.clone(),
        }
    }
}

/// One flown scenario: its summary and metrics.
struct Flight {
    summary: quadsim_sim::RunSummary,
    metrics: PaperMetrics,
    contacts: Vec<quadsim_sim::Contact>,
}

fn fly(scenario: &Scenario) -> Result<Flight, Failure> {
    let mut sim = scenario.simulation().map_err(Failure::bad_input)?;
    let mut recording = Recording::with_capacity(scenario.config.total_steps() as usize + 1);
    let summary = sim
        .run(&mut recording)
        .with_context(|| format!("running {}", scenario.path.display()))?;
    let metrics = PaperMetrics::compute(
        &recording,
        scenario.model.mass_kg(),
        scenario.model.gravity_m_s2,
        scenario.funnels().as_ref(),
        &MetricsDefinition::default(),
    );
    Ok(Flight {
        summary,
        metrics,
        contacts: sim.contacts().to_vec(),
    })
}

#[derive(Serialize)]
struct JsonVariant {
    name: String,
    initial_position: [f64; 3],
    outcome: &'static str,
    convergence_time_s: [f64; 3],
    funnel_violations: u64,
    tracking_std_no_transient_m: [f64; 3],
}

fn variant_rows(variants: &[(Scenario, Flight)]) -> Vec<JsonVariant> {
    variants
        .iter()
        .map(|(s, f)| {
            let p = s.config.initial_state.position_world;
            JsonVariant {
                name: s.name.clone(),
                initial_position: [p.x, p.y, p.z],
                outcome: f.summary.outcome.kind(),
                convergence_time_s: f.metrics.convergence_time_s,
                funnel_violations: f.metrics.funnel_violations.count,
                tracking_std_no_transient_m: f.metrics.tracking_std_no_transient_m,
            }
        })
        .collect()
}

pub(crate) fn run(args: &RunArgs) -> Result<(), Failure> {
    let mut scenario = Scenario::load(&args.world).map_err(Failure::bad_input)?;
    if let Some(b) = args.backend {
        scenario.set_backend(b);
    }
    for w in &scenario.warnings {
        eprintln!("{w}");
    }
    for w in scenario.controller_warnings() {
        eprintln!("{w}");
    }
    let clearance = if scenario.obstacles().is_empty() {
        None
    } else {
        let report = scenario.clearance(0.01).map_err(Failure::bad_input)?;
        if !report.certified() {
            eprintln!(
                "{}: warning: {} (flying anyway; see `quadsim check`)",
                scenario.path.display(),
                crate::check::verdict(&report)
            );
        }
        Some(report.certified())
    };
    let variants = scenario.variants().map_err(Failure::bad_input)?;
    let controller = scenario.controller().name().to_string();
    let Flight {
        summary,
        metrics,
        contacts,
    } = fly(&scenario)?;
    let mut flown_variants = Vec::new();
    for v in variants {
        let flight = fly(&v)?;
        flown_variants.push((v, flight));
    }
    let funnels = scenario.funnels();
    let rtf = summary.sim_time_s / summary.wall_time_s.max(1e-9);
    if args.json {
        let out = JsonSummary {
            world: &scenario.name,
            vehicle: &scenario.model.name,
            controller,
            backend: scenario.config.backend,
            outcome: summary.outcome.kind(),
            outcome_detail: &summary.outcome,
            outcome_message: summary.outcome.to_string(),
            sim_time_s: summary.sim_time_s,
            steps: summary.steps,
            wall_time_s: summary.wall_time_s,
            real_time_factor: rtf,
            final_position_error_m: summary.final_position_error_m,
            max_position_error_m: summary.max_position_error_m,
            rms_position_error_m: summary.rms_position_error_m,
            saturated_steps: summary.saturated_steps,
            final_position_world: summary.final_position_world,
            metrics: JsonMetrics::from(&metrics),
            variants: variant_rows(&flown_variants),
            obstacles: scenario.obstacles().len(),
            certified: clearance,
            contacts: &contacts,
        };
        println!(
            "{}",
            serde_json::to_string_pretty(&out).context("encoding the summary")?
        );
        return Ok(());
    }
    println!("world      {} ({})", scenario.name, scenario.path.display());
    println!(
        "vehicle    {} ({:.3} kg, {} rotors, {} actuators)",
        scenario.model.name,
        scenario.model.mass_kg(),
        scenario.model.rotors.len(),
        if scenario.model.has_limited_actuators() {
            "limited"
        } else {
            "ideal"
        }
    );
    println!(
        "controller {controller}   backend {}",
        scenario.config.backend
    );
    println!("outcome    {}", summary.outcome);
    if let Some(certified) = clearance {
        println!(
            "obstacles  {} ({}){}",
            scenario.obstacles().len(),
            if certified {
                "certified collision-free"
            } else {
                "not certified"
            },
            if contacts.is_empty() {
                String::new()
            } else {
                format!(
                    "; {} contacts, first with `{}` at t = {:.3} s",
                    contacts.len(),
                    contacts[0].obstacle,
                    contacts[0].time_s
                )
            }
        );
    }
    println!(
        "flown      {:.3} s in {} steps, {:.3} s wall ({:.0}× real time)",
        summary.sim_time_s, summary.steps, summary.wall_time_s, rtf
    );
    println!(
        "position error: final {:.4} m, max {:.4} m, rms {:.4} m",
        summary.final_position_error_m, summary.max_position_error_m, summary.rms_position_error_m
    );
    if let Some(funnels) = &funnels {
        let v = &metrics.funnel_violations;
        match (v.first_time_s, v.first_axis) {
            (Some(t), Some(axis)) => println!(
                "funnel     VIOLATED: |e_{axis}| reached B_{axis} first at t = {t:.3} s; {} steps at or beyond the boundary (axes {:?})",
                v.count, v.axes
            ),
            _ => println!(
                "funnel     held: |e_i(t)| < B_i(t) on every axis for the whole run (B_∞ = {:.3}/{:.3}/{:.3} m at T = {:.2} s)",
                funnels[0].phi_inf_m(),
                funnels[1].phi_inf_m(),
                funnels[2].phi_inf_m(),
                funnels[0].appointed_time_s()
            ),
        }
    }
    if summary.saturated_steps > 0 {
        println!(
            "rotor limits: the command did not fit during {} steps (desaturated: thrust, then roll/pitch, then yaw)",
            summary.saturated_steps
        );
    }
    crate::table3::print(&metrics, scenario.is_paper_world());
    if !flown_variants.is_empty() {
        println!();
        println!(
            "{:<12} {:>24} {:>12} {:>8} {:>8} {:>8} {:>10}",
            "variant",
            "initial position (m)",
            "outcome",
            "t_x (s)",
            "t_y (s)",
            "t_z (s)",
            "violations"
        );
        for row in variant_rows(&flown_variants) {
            let p = row.initial_position;
            let t = row.convergence_time_s;
            println!(
                "{:<12} {:>24} {:>12} {:>8.3} {:>8.3} {:>8.3} {:>10}",
                row.name,
                format!("({:.1}, {:.1}, {:.1})", p[0], p[1], p[2]),
                row.outcome,
                t[0],
                t[1],
                t[2],
                row.funnel_violations
            );
        }
    }
    Ok(())
}
