//! `quadsim run` of a swarm world (`[[vehicles]]`): every vehicle in one world, a row each, one
//! log (`run.mcap`, every vehicle under its name; with `--bag` a ROS 2 bag too), the contacts and
//! the smallest separation.

use anyhow::Context;
use quadsim_core::LogSink;
use quadsim_experiments::SwarmReport;
use quadsim_log::Recording;
use quadsim_world::SwarmWorld;

use super::RunArgs;
use crate::Failure;
use crate::hooks::CliHooks;
use crate::progress::Progress;
use crate::text_table::TextTable;

/// Refuses what a swarm does not take (yet).
fn refuse(args: &RunArgs) -> Result<(), Failure> {
    let path = args.world.display();
    if let Some(backend) = args.backend
        && backend != quadsim_sim::BackendKind::Rapier
    {
        return Err(Failure::bad_input(anyhow::anyhow!(
            "{path}: --backend {backend}: a swarm flies in one rapier world, where its vehicles \
             touch; allowed: --backend rapier"
        )));
    }
    Ok(())
}

/// Each vehicle's extra sinks: its part of the bag, its recording (for the figures).
fn vehicle_sinks<'a>(
    bag: Option<&'a super::SwarmBag>,
    recordings: &'a mut [Recording],
) -> Vec<Box<dyn LogSink + 'a>> {
    let mut bag_sinks = bag
        .map(crate::ros2::swarm_bag_sinks)
        .unwrap_or_default()
        .into_iter();
    let mut recordings = recordings.iter_mut();
    let count = bag_sinks.len().max(recordings.len());
    (0..count)
        .map(|_| {
            let sink = quadsim_core::Tee(bag_sinks.next(), recordings.next());
            Box::new(sink) as Box<dyn LogSink + 'a>
        })
        .collect()
}

/// The swarm's figures into `dir`: paths from above, the smallest clearance beside the
/// certified margin, each vehicle's error inside its funnel.
fn draw(
    dir: &std::path::Path,
    world: &SwarmWorld,
    recordings: &[Recording],
    report: &SwarmReport,
) -> Result<Vec<std::path::PathBuf>, Failure> {
    let vehicles: Vec<quadsim_plot::SwarmVehicleSeries> = world
        .vehicles()
        .iter()
        .zip(recordings)
        .map(|((name, s), r)| quadsim_plot::SwarmVehicleSeries {
            flight: quadsim_plot::FlightSeries::from_recording(name, r, &[]),
            radius_m: s.model().bounding_radius_m(),
        })
        .collect();
    let margin = report
        .certified_margin
        .as_ref()
        .filter(|_| report.separation_certified)
        .map(|m| m.min_margin_m);
    let files = quadsim_plot::write_swarm_figures(dir, &vehicles, margin)
        .with_context(|| format!("drawing the figures into {}", dir.display()))?;
    Ok(files)
}

/// The live view of `--live` (fed by the log: none without one).
fn start_live(
    args: &RunArgs,
    world: &SwarmWorld,
    logged: bool,
) -> Result<Option<super::LiveRun>, Failure> {
    match (args.live, logged) {
        (false, _) => Ok(None),
        (true, false) => Err(Failure::bad_input(anyhow::anyhow!(
            "--live with --no-log: the live view is fed by the log; allowed: --live without --no-log"
        ))),
        (true, true) => Ok(Some(super::LiveRun::start(
            args.port,
            args.speed,
            world.name(),
        )?)),
    }
}

/// `report` as JSON, written to `summary.json` in the run's folder (listed among its files).
fn write_summary(
    folder: Option<&std::path::Path>,
    report: &mut SwarmReport,
) -> Result<String, Failure> {
    let path = folder.map(|dir| dir.join("summary.json"));
    report
        .files
        .extend(path.iter().map(|p| p.display().to_string()));
    let json = serde_json::to_string_pretty(&*report).context("encoding the summary")?;
    if let Some(path) = &path {
        std::fs::write(path, format!("{json}\n"))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(json)
}

pub(super) fn run(args: &RunArgs) -> Result<(), Failure> {
    let world = SwarmWorld::load(&args.world).map_err(Failure::bad_input)?;
    refuse(args)?;
    let mcap = args.mcap_options()?;
    let folder =
        (!args.no_log).then(|| crate::output::run_folder(world.name(), args.out.as_deref()));
    let live = start_live(args, &world, folder.is_some())?;
    let duration_s = world
        .vehicles()
        .iter()
        .map(|(_, s)| s.config().duration_s)
        .fold(0.0, f64::max);
    let quiet = args.quiet || args.json;
    let progress = Progress::new(world.name(), duration_s, quiet);
    let hooks = CliHooks::new(progress, live.as_ref().map(|l| &l.pace));
    let tee = live.as_ref().map(|l| l.view.tee());
    let bag = match super::bag_folder(args, folder.as_deref())? {
        Some(dir) => Some(crate::ros2::create_swarm_bag(&world, &dir, args.bag_rate)?),
        None => None,
    };
    let plot_dir = args
        .plots
        .clone()
        .or_else(|| folder.clone())
        .filter(|_| !args.no_plots);
    let mut recordings: Vec<Recording> = match plot_dir {
        Some(_) => world
            .vehicles()
            .iter()
            .map(|(_, s)| Recording::with_capacity(s.config().total_steps() as usize + 1))
            .collect(),
        None => Vec::new(),
    };
    let options = quadsim_experiments::SwarmFlightOptions {
        log_dir: folder.as_deref(),
        mcap,
        tee,
        sinks: vehicle_sinks(bag.as_ref(), &mut recordings),
        ..Default::default()
    };
    let flown = quadsim_experiments::fly_swarm(&world, options, &hooks);
    hooks.finish();
    if let Some(live) = live {
        live.view.stop();
    }
    let mut report = flown?;
    if let Some(bag) = &bag {
        report.files.push(bag.folder().display().to_string());
    }
    if let Some(dir) = &plot_dir {
        let figures = draw(dir, &world, &recordings, &report)?;
        report
            .files
            .extend(figures.iter().map(|p| p.display().to_string()));
    }
    let json = write_summary(folder.as_deref(), &mut report)?;
    if args.json {
        println!("{json}");
    } else {
        print(&report);
    }
    if report.interrupted() {
        return Err(Failure {
            code: 130,
            error: anyhow::anyhow!("interrupted (the logs and summary are written)"),
        });
    }
    Ok(())
}

/// The report as text: a row per vehicle, then the contacts and the smallest separation.
pub(crate) fn print(r: &SwarmReport) {
    println!("world      {} ({})", r.world, r.path);
    println!(
        "swarm      {} vehicles, on contact: {}, downwash {}",
        r.summary.vehicles.len(),
        r.on_contact,
        if r.downwash { "on" } else { "off" }
    );
    println!();
    let table = TextTable {
        header: [
            "vehicle",
            "outcome",
            "max |e| (m)",
            "rms |e| (m)",
            "time (s)",
        ]
        .map(String::from)
        .to_vec(),
        rows: r
            .summary
            .vehicles
            .iter()
            .map(|v| {
                vec![
                    v.name.clone(),
                    v.summary.outcome.to_string(),
                    format!("{:.4}", v.summary.max_position_error_m),
                    format!("{:.4}", v.summary.rms_position_error_m),
                    format!("{:.3}", v.summary.sim_time_s),
                ]
            })
            .collect(),
        label_columns: 2,
    };
    print!("{}", table.aligned());
    println!();
    if r.summary.contacts.is_empty() {
        println!("contacts   none");
    }
    for c in &r.summary.contacts {
        println!(
            "contact    {} and {} at t = {:.3} s at ({:.2}, {:.2}, {:.2}) m",
            c.vehicle, c.other, c.time_s, c.point_world[0], c.point_world[1], c.point_world[2]
        );
    }
    if let Some(s) = &r.summary.smallest_separation {
        println!(
            "closest    {} and {}: {:.3} m between centres ({:.3} m clear of their bounding \
             balls) at t = {:.3} s",
            s.vehicles[0], s.vehicles[1], s.distance_m, s.clearance_m, s.time_s
        );
    }
    if let Some(m) = &r.certified_margin {
        let verdict = if r.separation_certified {
            "certified"
        } else {
            "not certified (sufficient, not necessary)"
        };
        println!(
            "certified  {verdict}: smallest margin {:.3} m between {} and {} at t = {:.2} s",
            m.min_margin_m, m.vehicles[0], m.vehicles[1], m.time_s
        );
    }
    println!(
        "speed      {:.1} s of flight in {:.2} s of wall time",
        r.summary.sim_time_s, r.summary.wall_time_s
    );
    if !r.files.is_empty() {
        println!();
        println!("files:");
        for f in &r.files {
            println!("  {f}");
        }
    }
}
