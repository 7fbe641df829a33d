//! `quadsim ros2 <swarm world>`: every vehicle of a swarm on ROS 2 under its own namespace
//! (`/<name>/odom`, `/<name>/cmd_wrench`, frames `<name>/base_link` under the shared `odom`),
//! one `/clock` for all, each vehicle's node in the loop as `--input` and `--clock` say.

use std::time::Instant;

use anyhow::Context;
use quadsim_core::LogSink;
use quadsim_experiments::{SwarmFlightOptions, SwarmReport};
use quadsim_ros2::{Ros2Attachment, Ros2Options, SharedStats, VehicleFrames};
use quadsim_world::SwarmWorld;

use super::Ros2Args;
use crate::Failure;
use crate::hooks::CliHooks;
use crate::progress::Progress;

/// Vehicle `name`'s way onto the graph: `options` under its name, `/clock` published once per
/// time by the first vehicle still flying (`options`' clock publisher is shared).
fn vehicle_options(options: &Ros2Options, name: &str) -> Ros2Options {
    let mut options = options.clone();
    options.bridge.namespace = name.to_string();
    options.bridge.node_name = format!("quadsim_{name}");
    options.frames = VehicleFrames::of_vehicle(name);
    options
}

/// The world of `args` with `--duration-s`, refusing what a swarm does not take yet.
fn load(args: &Ros2Args) -> Result<SwarmWorld, Failure> {
    let path = args.world.display();
    if args.namespace.is_some() {
        return Err(Failure::bad_input(anyhow::anyhow!(
            "{path}: --namespace: a swarm's vehicles are each under their own name \
             (/<name>/odom, …); allowed: without --namespace"
        )));
    }
    let mut world = SwarmWorld::load(&args.world).map_err(Failure::bad_input)?;
    if let Some(d) = super::duration_s(args)? {
        world.set_duration_s(d);
    }
    Ok(world)
}

/// Each vehicle's attachment (to be applied to its builder), its sink and its stats.
type Attached = (
    Vec<Option<Ros2Attachment>>,
    Vec<Option<quadsim_ros2::Ros2Sink>>,
    Vec<(String, SharedStats)>,
);

/// Joins the graph once per vehicle.
fn attach(world: &SwarmWorld, options: &Ros2Options) -> Result<Attached, Failure> {
    let mut attachments = Vec::new();
    let mut sinks = Vec::new();
    let mut stats = Vec::new();
    for (name, scenario) in world.vehicles() {
        let o = vehicle_options(options, name);
        let mut a =
            Ros2Attachment::new(&o, scenario.config(), scenario.model().clone()).map_err(|e| {
                Failure::bad_input(anyhow::anyhow!(
                    "{}: vehicle {name}: {e}",
                    world.path().display()
                ))
            })?;
        stats.push((name.clone(), a.stats()));
        sinks.push(a.take_sink());
        attachments.push(Some(a));
    }
    Ok((attachments, sinks, stats))
}

/// The swarm's bag of `--bag`, in the run's folder.
fn open_bag(
    args: &Ros2Args,
    world: &SwarmWorld,
    folder: Option<&std::path::Path>,
) -> Result<Option<quadsim_ros2::SwarmBag>, Failure> {
    match (folder, args.bag) {
        (Some(dir), true) => Ok(Some(super::create_swarm_bag(
            world,
            &dir.join("bag"),
            100.0,
        )?)),
        (None, true) => Err(Failure::bad_input(anyhow::anyhow!(
            "--bag with --no-log: the bag goes into the run's folder; allowed: --bag without --no-log"
        ))),
        _ => Ok(None),
    }
}

fn announce(world: &SwarmWorld, options: &Ros2Options) {
    let names: Vec<&str> = world.vehicles().iter().map(|(n, _)| n.as_str()).collect();
    eprintln!(
        "quadsim on ROS 2: a swarm of {} ({}): /clock, /tf, /<name>/odom, /<name>/pose, \
         /<name>/imu; commands on /<name>/{} ({}, {})",
        names.len(),
        names.join(", "),
        options.input.topic(),
        options.input.name(),
        options.clock.name(),
    );
}

/// Writes `summary.json` into the run's folder and prints the report (or the JSON).
fn report(
    args: &Ros2Args,
    folder: Option<&std::path::Path>,
    mut report: SwarmReport,
    stats: &[(String, SharedStats)],
    wall_s: f64,
) -> Result<(), Failure> {
    // The certificate is of the world's references and controllers; here the nodes fly.
    report.separation_certified = false;
    report.certified_margin = None;
    let exchanges: serde_json::Map<String, serde_json::Value> = stats
        .iter()
        .zip(&report.summary.vehicles)
        .map(|((name, s), v)| {
            let sim_s = v.summary.sim_time_s;
            let e = super::exchange_report(&s.snapshot(), sim_s, wall_s);
            (name.clone(), e)
        })
        .collect();
    let path = folder.map(|dir| dir.join("summary.json"));
    report
        .files
        .extend(path.iter().map(|p| p.display().to_string()));
    let summary = serde_json::json!({ "run": report, "ros2": exchanges });
    let json = serde_json::to_string_pretty(&summary).context("encoding the summary")?;
    if let Some(path) = &path {
        std::fs::write(path, format!("{json}\n"))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if args.json {
        println!("{json}");
    } else {
        crate::run::swarm::print(&report);
        println!();
        for (name, e) in &exchanges {
            super::print_exchanges(&format!("ROS 2 {name}"), e, wall_s);
        }
    }
    Ok(())
}

pub(crate) fn ros2_swarm(args: &Ros2Args, options: &Ros2Options) -> Result<(), Failure> {
    let world = load(args)?;
    let (mut attachments, sinks, stats) = attach(&world, options)?;
    let folder =
        (!args.no_log).then(|| crate::output::run_folder(world.name(), args.out.as_deref()));
    let bag = open_bag(args, &world, folder.as_deref())?;
    // Each vehicle's bridge sink, with its part of the bag beside.
    let mut bag_sinks = bag
        .as_ref()
        .map(|b| b.sinks())
        .unwrap_or_default()
        .into_iter();
    let sinks: Vec<Box<dyn LogSink + '_>> = sinks
        .into_iter()
        .map(|s| Box::new(quadsim_core::Tee(s, bag_sinks.next())) as Box<dyn LogSink + '_>)
        .collect();
    let quiet = args.quiet || args.json;
    if !quiet {
        announce(&world, options);
    }
    let duration_s = world
        .vehicles()
        .iter()
        .map(|(_, s)| s.config().duration_s)
        .fold(0.0, f64::max);
    let hooks = CliHooks::new(Progress::new(world.name(), duration_s, quiet), None);
    let started = Instant::now();
    let flown = quadsim_experiments::fly_swarm(
        &world,
        SwarmFlightOptions {
            log_dir: folder.as_deref(),
            prepare: Some(Box::new(move |i, builder| {
                match attachments.get_mut(i).and_then(Option::take) {
                    Some(a) => a.apply(builder),
                    None => builder,
                }
            })),
            sinks,
            ..SwarmFlightOptions::default()
        },
        &hooks,
    );
    hooks.finish();
    let mut flown = flown?;
    flown
        .files
        .extend(bag.as_ref().map(|b| b.folder().display().to_string()));
    let wall_s = started.elapsed().as_secs_f64();
    report(args, folder.as_deref(), flown, &stats, wall_s)
}
