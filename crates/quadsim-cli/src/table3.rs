//! The Table-3-style comparison printed by `quadsim run`.

use quadsim_experiments::PaperColumn;
use quadsim_metrics::{PaperMetrics, table3};

const AXES: [&str; 3] = ["e_x", "e_y", "e_z"];

/// Three rows (x, y, z) of one metric, with the published values beside when given.
fn rows(label: &str, values: &[f64; 3], published: Option<[f64; 3]>) {
    for (i, (axis, value)) in AXES.iter().zip(values).enumerate() {
        let paper = published.map_or(String::new(), |p| format!("{:>10.4}", p[i]));
        let label = if i == 0 { label } else { "" };
        println!("{label:<38} {axis:>8} {value:>10.4} {paper}");
    }
}

/// Prints the metrics; with `paper`, that column of the paper's Table 3 beside them.
pub(crate) fn print(m: &PaperMetrics, column: Option<PaperColumn>) {
    let paper = column.is_some();
    let (conv, std, effort) = match column {
        Some(PaperColumn::Csmc) => (
            table3::CSMC_CONVERGENCE_TIME_S,
            table3::CSMC_TRACKING_STD_M,
            table3::CSMC_CONTROL_EFFORT,
        ),
        _ => (
            table3::PROPOSED_CONVERGENCE_TIME_S,
            table3::PROPOSED_TRACKING_STD_M,
            table3::PROPOSED_CONTROL_EFFORT,
        ),
    };
    let published = |v: [f64; 3]| if paper { Some(v) } else { None };
    println!();
    println!(
        "{:<38} {:>8} {:>10} {:>10}",
        "metric",
        "axis",
        "quadsim",
        match column {
            Some(PaperColumn::Proposed) => "paper",
            Some(PaperColumn::Csmc) => "paper CSMC",
            None => "",
        }
    );
    rows(
        "convergence time (s) [1]",
        &m.convergence_time_s,
        published(conv),
    );
    rows("tracking std (m) [2]", &m.tracking_std_m, published(std));
    rows(
        "tracking std w/o [8.9, 12] s (m) [3]",
        &m.tracking_std_no_transient_m,
        None,
    );
    let e = &m.control_effort;
    let q = effort;
    for (i, (name, value, published)) in [
        ("Q_phi", e.q_phi, Some(q[0])),
        ("Q_theta", e.q_theta, Some(q[1])),
        ("Q_psi", e.q_psi, Some(q[2])),
        ("Q_T", e.q_thrust, None),
    ]
    .into_iter()
    .enumerate()
    {
        let label = if i == 0 {
            "control effort ∫|u| dt [4]"
        } else {
            ""
        };
        let published = match published {
            Some(v) if paper => format!("{v:>10.3}"),
            _ => String::new(),
        };
        println!("{label:<38} {name:>8} {value:>10.3} {published}");
    }
    print_estimation(m);
    println!();
    println!("[1] last time before 9 s at which |e_i| > max(5 % of |e_i(0)|, 1 cm)");
    println!("[2] standard deviation of e_i over [t_conv,i, end]");
    println!("[3] the same without the t = 9 s velocity-step transient, [8.9, 12] s");
    println!(
        "[4] ∫|u_j| dt of the applied torques (N·m·s) and Q_T = ∫|u_T − mg| dt (N·s); the paper's \
         Q_psi ≈ 101 matches Q_T, not a yaw torque (spec §8)"
    );
}

/// The observers' estimation errors, when the controller reports any.
fn print_estimation(m: &PaperMetrics) {
    if !m.estimation.is_empty() {
        println!();
        println!(
            "{:<24} {:>10} {:>10} {:>10} {:>8} {:>14}",
            "observer (after 1 s)", "rms err", "max err", "rms truth", "rel", "rel w/o [3]"
        );
        for c in &m.estimation {
            println!(
                "{:<24} {:>10.4} {:>10.4} {:>10.4} {:>7.1}% {:>13.1}%",
                c.channel,
                c.rms,
                c.max,
                c.true_rms,
                100.0 * c.rms / c.true_rms,
                100.0 * c.rms_no_transient / c.true_rms_no_transient
            );
        }
    }
}
