//! The human summary of `quadsim run`, rendered from its [`RunReport`].

use quadsim_experiments::RunReport;

/// Prints `report` as text.
pub(crate) fn print(report: &RunReport) {
    print_header(report);
    print_flight(report);
    crate::table3::print(&report.metrics.paper, report.paper_column);
    print_variants(report);
    if !report.files.is_empty() {
        println!();
        println!("files:");
        for f in &report.files {
            println!("  {f}");
        }
    }
}

fn print_header(r: &RunReport) {
    println!("world      {} ({})", r.world, r.world_path);
    println!(
        "vehicle    {} ({:.3} kg, {} rotors, {} actuators)",
        r.vehicle, r.vehicle_mass_kg, r.rotors, r.actuators
    );
    println!("controller {}   backend {}", r.controller, r.backend);
    println!("outcome    {}", r.outcome_message);
    if let Some(certified) = r.certified {
        let contacts = match r.contacts.first() {
            None => String::new(),
            Some(first) => format!(
                "; {} contacts, first with `{}` at t = {:.3} s",
                r.contacts.len(),
                first.obstacle,
                first.time_s
            ),
        };
        let verdict = if certified {
            "certified collision-free"
        } else {
            "not certified"
        };
        println!("obstacles  {} ({verdict}){contacts}", r.obstacles);
    }
}

fn print_flight(r: &RunReport) {
    println!(
        "flown      {:.3} s in {} steps, {:.3} s wall ({:.0}× real time)",
        r.summary.sim_time_s, r.summary.steps, r.summary.wall_time_s, r.real_time_factor
    );
    println!(
        "position error: final {:.4} m, max {:.4} m, rms {:.4} m",
        r.summary.final_position_error_m,
        r.summary.max_position_error_m,
        r.summary.rms_position_error_m
    );
    if let Some(e) = &r.summary.estimation {
        println!(
            "estimator  {}: what the controller saw was off by {:.1} mm rms, {:.1} mm at most (velocity {:.1} mm/s rms); mean NEES position {:.2}, velocity {:.2} (3 when consistent)",
            e.estimator,
            e.rms_position_error_m * 1e3,
            e.max_position_error_m * 1e3,
            e.rms_velocity_error_m_s * 1e3,
            e.mean_nees_position,
            e.mean_nees_velocity
        );
    }
    if let Some(funnel) = &r.funnel {
        let v = &r.metrics.paper.funnel_violations;
        match (v.first_time_s, v.first_axis) {
            (Some(t), Some(axis)) => println!(
                "funnel     VIOLATED: |e_{axis}| reached B_{axis} first at t = {t:.3} s; {} steps at or beyond the boundary (axes {:?})",
                v.count, v.axes
            ),
            _ => println!(
                "funnel     held: |e_i(t)| < B_i(t) on every axis for the whole run (B_∞ = {:.3}/{:.3}/{:.3} m at T = {:.2} s)",
                funnel.phi_inf_m[0],
                funnel.phi_inf_m[1],
                funnel.phi_inf_m[2],
                funnel.appointed_time_s
            ),
        }
    }
    if r.summary.saturated_steps > 0 {
        println!(
            "rotor limits: the command did not fit during {} steps (desaturated: thrust, then roll/pitch, then yaw)",
            r.summary.saturated_steps
        );
    }
}

fn print_variants(r: &RunReport) {
    if r.variants.is_empty() {
        return;
    }
    println!();
    println!(
        "{:<12} {:>24} {:>12} {:>8} {:>8} {:>8} {:>10}",
        "variant", "initial position (m)", "outcome", "t_x (s)", "t_y (s)", "t_z (s)", "violations"
    );
    for row in &r.variants {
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
