//! # quadsim
//!
//! Quadrotor simulation on the rapier physics engine, with flight controllers that plug into the
//! physics step. This facade re-exports the workspace's crates:
//!
//! | module | crate | what |
//! |---|---|---|
//! | [`core`] | `quadsim-core` | state, commands, traits (no physics engine) |
//! | [`model`] | `quadsim-model` | URDF vehicles, mixer, drag |
//! | [`control`] | `quadsim-control` | controllers and observers |
//! | [`trajectory`] | `quadsim-trajectory` | references |
//! | [`sim`] | `quadsim-sim` | rapier and model backends, the simulation loop |
//! | [`mcap`] | `quadsim-mcap` | MCAP logs for Foxglove: sink, reader, CSV export |
//! | [`plot`] | `quadsim-plot` | the paper's figures as SVG and PNG |
//! | [`world`] | `quadsim-world` | world files |
//! | [`log`] | `quadsim-log` | sinks: in-memory recording |
//! | [`metrics`] | `quadsim-metrics` | the paper's Table 3 metrics |
//!
//! ```no_run
//! use quadsim::core::NullSink;
//! use quadsim::world::Scenario;
//!
//! let scenario = Scenario::load("worlds/hover.toml")?;
//! let summary = scenario.simulation()?.run(&mut NullSink)?;
//! println!("{} after {} s", summary.outcome, summary.sim_time_s);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub use quadsim_control as control;
pub use quadsim_core as core;
pub use quadsim_log as log;
pub use quadsim_mcap as mcap;
pub use quadsim_metrics as metrics;
pub use quadsim_model as model;
pub use quadsim_plot as plot;
pub use quadsim_sim as sim;
pub use quadsim_trajectory as trajectory;
pub use quadsim_world as world;
