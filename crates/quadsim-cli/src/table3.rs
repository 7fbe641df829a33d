//! The Table-3-style comparison printed by `quadsim run`.

use quadsim_experiments::PaperColumn;
use quadsim_metrics::{PaperMetrics, table3};

/// Prints the metrics; with `column`, that column of the paper's Table 3 beside them.
pub(crate) fn print(m: &PaperMetrics, column: Option<PaperColumn>) {
    let published = |row: &table3::Table3Row| match (column, row.paper) {
        (Some(PaperColumn::Proposed), Some([proposed, _])) => Some(proposed),
        (Some(PaperColumn::Csmc), Some([_, csmc])) => Some(csmc),
        _ => None,
    };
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
    for row in &table3::ROWS {
        let digits = row.digits;
        let paper = published(row).map_or(String::new(), |p| format!("{p:>10.digits$}"));
        println!(
            "{:<38} {:>8} {:>10.digits$} {paper}",
            row.metric,
            row.axis,
            (row.value)(m)
        );
    }
    print_estimation(m);
    println!();
    println!(
        "convergence time: the last time before 9 s at which |e_i| > max(5 % of |e_i(0)|, 1 cm)"
    );
    println!("tracking std: the standard deviation of e_i over [t_conv,i, end]; w/o [8.9, 12] s:");
    println!("  the same without the t = 9 s velocity-step transient");
    println!(
        "control effort: ∫|u_j| dt of the applied torques (N·m·s) and Q_T = ∫|u_T − mg| dt (N·s); \
         the paper's Q_psi ≈ 101 matches Q_T, not a yaw torque (spec §8)"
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
