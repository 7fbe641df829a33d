//! [`Preflight`]: what is known of a world before it flies: its warnings and whether its
//! obstacles are certified clear of the reference.

use quadsim_sim::ClearanceReport;
use quadsim_world::Scenario;

use crate::ExperimentError;

/// A world's warnings and its clearance verdict, before it flies.
#[derive(Debug, Clone, PartialEq)]
pub struct Preflight {
    /// The world's and its controller's warnings, and the clearance check's when the world is not
    /// certified; each a line naming the file.
    pub warnings: Vec<String>,
    /// Whether the clearance check certified the reference collision-free (`None` without
    /// obstacles).
    pub certified: Option<bool>,
}

impl Preflight {
    /// Checks `scenario`: collects its warnings and, with obstacles, sweeps the tube around its
    /// reference against them at 10 ms.
    ///
    /// # Errors
    /// [`ExperimentError::World`] when the clearance sweep cannot be built.
    pub fn check(scenario: &Scenario) -> Result<Self, ExperimentError> {
        let mut warnings: Vec<String> = scenario.warnings().iter().map(|w| w.to_string()).collect();
        warnings.extend(scenario.controller_warnings());
        let certified = if scenario.obstacles().is_empty() {
            None
        } else {
            let report = scenario.clearance(0.01)?;
            if !report.certified() {
                warnings.push(format!(
                    "{}: warning: {} (flying anyway; see `quadsim check`)",
                    scenario.path().display(),
                    verdict(&report)
                ));
            }
            Some(report.certified())
        };
        Ok(Self {
            warnings,
            certified,
        })
    }
}

/// What the tube of a clearance check is made of, in words.
pub fn tube_description(scenario: &Scenario, report: &ClearanceReport) -> String {
    let kind = if scenario.funnels().is_some() {
        "reference ± funnel B_i(t) per axis"
    } else {
        "the reference itself (the controller guarantees no error bound)"
    };
    format!(
        "{kind}, grown by the vehicle's bounding radius {:.3} m, sampled every {} s over {} s",
        report.bounding_radius_m, report.step_s, report.duration_s
    )
}

/// One line about a clearance certificate.
pub fn verdict(report: &ClearanceReport) -> String {
    match (&report.first_contact, report.tightest()) {
        (Some(c), _) => format!(
            "NOT certified: the tube touches obstacle `{}` at t = {:.2} s (tube centre ({:.2}, {:.2}, {:.2}) m)",
            c.obstacle, c.time_s, c.centre_world[0], c.centre_world[1], c.centre_world[2]
        ),
        (None, Some(t)) => format!(
            "certified: the tube clears every obstacle; tightest `{}` by {:.3} m at t = {:.2} s",
            t.obstacle, t.min_clearance_m, t.time_s
        ),
        (None, None) => "certified: the world has no obstacles".into(),
    }
}
