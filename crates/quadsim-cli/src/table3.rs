//! The Table-3-style comparison printed by `quadsim run` on paper worlds.

use quadsim_metrics::{PaperMetrics, table3};

const AXES: [&str; 3] = ["e_x", "e_y", "e_z"];

/// Prints the metrics; with `paper`, the paper's proposed-method column beside them.
pub(crate) fn print(m: &PaperMetrics, paper: bool) {
    let p = |v: f64| if paper { format!("{v:>10.4}") } else { format!("{:>10}", "") };
    println!();
    println!(
        "{:<34} {:>4} {:>10} {:>10}",
        "metric",
        "axis",
        "quadsim",
        if paper { "paper" } else { "" }
    );
    for i in 0..3 {
        println!(
            "{:<34} {:>4} {:>10.4} {}",
            if i == 0 { "convergence time (s) [1]" } else { "" },
            AXES[i],
            m.convergence_time_s[i],
            p(table3::PROPOSED_CONVERGENCE_TIME_S[i])
        );
    }
    for i in 0..3 {
        println!(
            "{:<34} {:>4} {:>10.4} {}",
            if i == 0 { "tracking std (m) [2]" } else { "" },
            AXES[i],
            m.tracking_std_m[i],
            p(table3::PROPOSED_TRACKING_STD_M[i])
        );
    }
    for i in 0..3 {
        println!(
            "{:<34} {:>4} {:>10.4} {:>10}",
            if i == 0 { "tracking std w/o [8.9, 12] s (m) [3]" } else { "" },
            AXES[i],
            m.tracking_std_no_transient_m[i],
            ""
        );
    }
    let e = &m.control_effort;
    for (name, value, published) in [
        ("Q_phi", e.q_phi, Some(table3::PROPOSED_CONTROL_EFFORT[0])),
        ("Q_theta", e.q_theta, Some(table3::PROPOSED_CONTROL_EFFORT[1])),
        ("Q_psi", e.q_psi, Some(table3::PROPOSED_CONTROL_EFFORT[2])),
        ("Q_T = ∫|u_T − mg|", e.q_thrust, None),
    ] {
        println!(
            "{:<34} {:>4} {:>10.3} {}",
            if name == "Q_phi" { "control effort ∫|u| dt [4]" } else { "" },
            name,
            value,
            match published {
                Some(v) if paper => format!("{v:>10.3}"),
                _ => String::new(),
            }
        );
    }
    if !m.estimation.is_empty() {
        println!();
        println!("{:<34} {:>10} {:>10} {:>10}", "observer channel (after 1 s)", "rms err", "max err", "rms truth");
        for c in &m.estimation {
            println!("{:<34} {:>10.4} {:>10.4} {:>10.4}", c.channel, c.rms, c.max, c.true_rms);
        }
    }
    println!();
    println!("[1] last time before 9 s at which |e_i| > 5 % of |e_i(0)|");
    println!("[2] standard deviation of e_i over [t_conv,i, end]");
    println!("[3] the same without the t = 9 s velocity-step transient, [8.9, 12] s");
    println!(
        "[4] ∫|u_j| dt of the applied torques (N·m·s); the paper's Q_psi ≈ 101 matches ∫|u_T − mg| dt, \
         not a yaw torque (spec §8)"
    );
}
