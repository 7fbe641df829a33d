//! Many runs in one rapier world.

use quadsim_core::{LogSink, NullSink, VehicleState};
use rapier3d_f64::prelude::*;

use crate::plant::rapier_backend::{
    BodyForces, body_for_forces, body_state, insert_vehicle_without_collisions,
};
use crate::{RunSummary, SimError, Simulation, StepStatus};

/// Runs that share one rapier world: each vehicle is a rigid body of the same world, stepped by
/// one `PhysicsWorld::step` for all of them, with its own controller, actuators, disturbances,
/// faults and checks (everything of [`Simulation`] but the world). rapier's fixed cost per step
/// is paid once for the fleet instead of once per vehicle.
///
/// The vehicles never interact: their rapier colliders are disabled in the shared world, so
/// rapier has no pair of them to consider (collision groups would not do: rapier's broad phase
/// pairs overlapping colliders before groups filter them, and the runs of a sweep start at the
/// same place — 100 co-located vehicles with collision groups cost 3.6 µs per vehicle-step, more
/// than 100 separate worlds). Obstacles are met through quadsim's own obstacle world, as on the
/// model backend: contacts are detected and end a run (see [`crate::SimulationBuilder::shared`]).
///
/// Each vehicle's body is integrated exactly as in a world of its own (tested bit for bit), so a
/// sweep gives the same rows in a fleet or one world per sample.
///
/// ```
/// use quadsim_sim::{Fleet, Simulation};
///
/// let runs = (0..3)
///     .map(|k| {
///         Simulation::builder(quadsim_model::paper_quadrotor())
///             .controller(quadsim_control::GeometricController::default())
///             .duration_s(0.5 + k as f64)
///             .shared()
///             .build()
///     })
///     .collect::<Result<Vec<_>, _>>()?;
/// let mut fleet = Fleet::new(runs)?;
/// let summaries = fleet.run()?;
/// assert_eq!(summaries[2].steps, 2500);
/// # Ok::<(), quadsim_sim::SimError>(())
/// ```
pub struct Fleet {
    world: PhysicsWorld,
    members: Vec<Member>,
}

struct Member {
    sim: Simulation,
    body: RigidBodyHandle,
    forces: BodyForces,
    /// The body's state as read after the last step (what the next step's forces need), until
    /// the body is stepped again; `None` before the first step.
    state_read: Option<VehicleState>,
    running: bool,
}

impl std::fmt::Debug for Fleet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fleet")
            .field("vehicles", &self.members.len())
            .finish_non_exhaustive()
    }
}

impl Fleet {
    /// A fleet of `runs`, each built with [`crate::SimulationBuilder::shared`], all with the same physics
    /// rate and gravity.
    pub fn new(runs: Vec<Simulation>) -> Result<Self, SimError> {
        let mut world = PhysicsWorld::new();
        let mut members = Vec::with_capacity(runs.len());
        let mut rate: Option<(f64, f64)> = None;
        for (i, sim) in runs.into_iter().enumerate() {
            let model = sim.model().clone();
            let this = (sim.config().physics_rate_hz, model.gravity_m_s2);
            match rate {
                None => {
                    rate = Some(this);
                    world.gravity = Vector::new(0.0, 0.0, -this.1);
                    world.integration_parameters.dt = 1.0 / this.0;
                }
                Some(first) if first != this => {
                    return Err(SimError::NotShareable {
                        reason: format!(
                            "run {i} has physics rate {} Hz and gravity {} m/s², the fleet's first \
                             run {} Hz and {} m/s²; allowed: the same for all",
                            this.0, this.1, first.0, first.1
                        ),
                    });
                }
                Some(_) => {}
            }
            members.push(Self::member(&mut world, i, sim)?);
        }
        Ok(Self { world, members })
    }

    /// Run `sim`'s vehicle as a new body of `world`.
    fn member(world: &mut PhysicsWorld, i: usize, mut sim: Simulation) -> Result<Member, SimError> {
        let model = sim.model().clone();
        let Some(shared) = sim.plant_mut().shared_body() else {
            return Err(SimError::NotShareable {
                reason: format!("run {i} was not built with SimulationBuilder::shared"),
            });
        };
        // Obstacles are quadsim's own (the fleet's world holds only vehicles, which do not
        // collide with each other): the vehicle's colliders stay disabled for good.
        let (body, _) = insert_vehicle_without_collisions(world, &model, &shared.state);
        Ok(Member {
            sim,
            body,
            forces: BodyForces::new(&model),
            state_read: None,
            running: true,
        })
    }

    /// Replaces run `i` by `sim` (built with [`crate::SimulationBuilder::shared`], at the fleet's
    /// physics rate and gravity): its vehicle leaves the world and the new one enters it, fresh,
    /// flying bit for bit as alone (a reset of one environment of a batch). Returns the old run.
    pub fn replace(&mut self, i: usize, sim: Simulation) -> Result<Simulation, SimError> {
        let first = self.members[0].sim.config().physics_rate_hz;
        let gravity = self.members[0].sim.model().gravity_m_s2;
        let this = (sim.config().physics_rate_hz, sim.model().gravity_m_s2);
        if this != (first, gravity) {
            return Err(SimError::NotShareable {
                reason: format!(
                    "the new run has physics rate {} Hz and gravity {} m/s², the fleet {} Hz and {} \
                     m/s²; allowed: the same",
                    this.0, this.1, first, gravity
                ),
            });
        }
        let member = Self::member(&mut self.world, i, sim)?;
        let old = std::mem::replace(&mut self.members[i], member);
        self.world.remove_body(old.body);
        Ok(old.sim)
    }

    /// Holds run `i` out of the next steps (`false`; its vehicle leaves the world's work) or lets
    /// it go on (`true`, unless it has ended).
    pub fn set_running(&mut self, i: usize, running: bool) {
        let m = &mut self.members[i];
        m.running = running && m.sim.outcome().is_none();
        self.world.bodies[m.body].set_enabled(m.running);
    }

    /// Run `i`.
    pub fn run_at(&self, i: usize) -> &Simulation {
        &self.members[i].sim
    }

    /// Vehicles in the fleet.
    pub fn len(&self) -> usize {
        self.members.len()
    }

    /// Whether the fleet is empty.
    pub fn is_empty(&self) -> bool {
        self.members.is_empty()
    }

    /// The runs, in the order given.
    pub fn runs(&self) -> impl Iterator<Item = &Simulation> {
        self.members.iter().map(|m| &m.sim)
    }

    /// Whether any run is still going.
    pub fn running(&self) -> bool {
        self.members.iter().any(|m| m.running)
    }

    /// One physics step of every run still going, each recorded into its own sink
    /// (`sinks[i]` for run `i`; `sinks` as long as the fleet).
    pub fn step_recorded(&mut self, sinks: &mut [&mut dyn LogSink]) -> Result<(), SimError> {
        assert_eq!(sinks.len(), self.members.len(), "one sink per run");
        self.step_into(sinks)
    }

    fn step_into<S: Sinks + ?Sized>(&mut self, sinks: &mut S) -> Result<(), SimError> {
        for (i, m) in self.members.iter_mut().enumerate() {
            if m.running && m.sim.begin_shared_step(sinks.sink(i))?.is_some() {
                m.running = false;
            }
        }
        for m in &mut self.members {
            if m.running {
                let shared = m
                    .sim
                    .plant_mut()
                    .shared_body()
                    .expect("fleet runs are shared");
                // The body's state as rapier holds it (at the first step not quite the initial
                // state the run was given: the body is placed by its origin, not its centre).
                let rb = body_for_forces(&mut self.world.bodies, m.body);
                let state = m.state_read.unwrap_or_else(|| body_state(rb));
                m.forces.apply(rb, &state, &shared.forces);
            } else if self.world.bodies[m.body].is_enabled() {
                // An ended run's vehicle leaves the world's work.
                self.world.bodies[m.body].set_enabled(false);
            }
        }
        self.world.step();
        for (i, m) in self.members.iter_mut().enumerate() {
            if !m.running {
                continue;
            }
            let state = body_state(&self.world.bodies[m.body]);
            m.state_read = Some(state);
            m.sim
                .plant_mut()
                .shared_body()
                .expect("fleet runs are shared")
                .state = state;
            if m.sim.end_shared_step(sinks.sink(i))? != StepStatus::Running {
                m.running = false;
            }
        }
        Ok(())
    }

    /// One physics step of every run still going, unrecorded (allocates nothing).
    pub fn step(&mut self) -> Result<(), SimError> {
        self.step_into(&mut NullSink)
    }

    /// Flies every run to its end, recording run `i` into `sinks[i]`, and finishes the sinks;
    /// returns each run's summary (wall time: the fleet's, shared).
    pub fn run_recorded(
        &mut self,
        sinks: &mut [&mut dyn LogSink],
    ) -> Result<Vec<RunSummary>, SimError> {
        assert_eq!(sinks.len(), self.members.len(), "one sink per run");
        let wall = fly_recorded(self, sinks, Self::running, |f, s| f.step_into(s))?;
        Ok(self.members.iter().map(|m| m.sim.summary(wall)).collect())
    }

    /// Flies every run to its end, unrecorded.
    pub fn run(&mut self) -> Result<Vec<RunSummary>, SimError> {
        let started = std::time::Instant::now();
        while self.running() {
            self.step()?;
        }
        let wall = started.elapsed().as_secs_f64();
        Ok(self.members.iter().map(|m| m.sim.summary(wall)).collect())
    }
}

/// Steps `flyer` into `sinks` while it is `running`, then finishes the sinks whatever happened
/// (the flight's error first); the wall time, s. A fleet's and a swarm's `run_recorded`.
pub(crate) fn fly_recorded<T>(
    flyer: &mut T,
    sinks: &mut [&mut dyn LogSink],
    running: impl Fn(&T) -> bool,
    step: impl Fn(&mut T, &mut [&mut dyn LogSink]) -> Result<(), SimError>,
) -> Result<f64, SimError> {
    let started = std::time::Instant::now();
    let mut flown = Ok(());
    while flown.is_ok() && running(flyer) {
        flown = step(flyer, sinks);
    }
    for s in sinks.iter_mut() {
        s.finish()?;
    }
    flown?;
    Ok(started.elapsed().as_secs_f64())
}

/// Where run `i` of a fleet (or vehicle `i` of a swarm) records a step.
pub(crate) trait Sinks {
    fn sink(&mut self, i: usize) -> &mut dyn LogSink;
}

impl Sinks for [&mut dyn LogSink] {
    fn sink(&mut self, i: usize) -> &mut dyn LogSink {
        &mut *self[i]
    }
}

impl Sinks for NullSink {
    fn sink(&mut self, _: usize) -> &mut dyn LogSink {
        self
    }
}
