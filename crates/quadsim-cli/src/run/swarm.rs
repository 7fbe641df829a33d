//! `quadsim run` of a swarm world (`[[vehicles]]`): every vehicle in one world, a row each, one
//! log (`run.mcap`, every vehicle under its name; with `--bag` a ROS 2 bag too), the contacts and
//! the smallest separation.

use anyhow::Context;
use quadsim_experiments::SwarmReport;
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
    if args.plots.is_some() {
        return Err(Failure::bad_input(anyhow::anyhow!(
            "{path}: --plots is not available for a swarm world yet (its run.mcap holds every \
             vehicle); allowed: without --plots"
        )));
    }
    Ok(())
}

pub(super) fn run(args: &RunArgs) -> Result<(), Failure> {
    let world = SwarmWorld::load(&args.world).map_err(Failure::bad_input)?;
    refuse(args)?;
    let mcap = args.mcap_options()?;
    let folder =
        (!args.no_log).then(|| crate::output::run_folder(world.name(), args.out.as_deref()));
    let live = match (args.live, &folder) {
        (false, _) => None,
        (true, None) => {
            return Err(Failure::bad_input(anyhow::anyhow!(
                "--live with --no-log: the live view is fed by the log; allowed: --live without --no-log"
            )));
        }
        (true, Some(_)) => Some(super::LiveRun::start(args.port, args.speed, world.name())?),
    };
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
    let options = quadsim_experiments::SwarmFlightOptions {
        log_dir: folder.as_deref(),
        mcap,
        tee,
        sinks: bag
            .as_ref()
            .map(crate::ros2::swarm_bag_sinks)
            .unwrap_or_default(),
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
    let json = match &folder {
        Some(dir) => {
            let path = dir.join("summary.json");
            report.files.push(path.display().to_string());
            let json = serde_json::to_string_pretty(&report).context("encoding the summary")?;
            std::fs::write(&path, format!("{json}\n"))
                .with_context(|| format!("writing {}", path.display()))?;
            json
        }
        None => serde_json::to_string_pretty(&report).context("encoding the summary")?,
    };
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
