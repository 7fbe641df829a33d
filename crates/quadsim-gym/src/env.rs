//! [`Env`]: one world as an episodic environment.

use std::sync::{Arc, Mutex};

use nalgebra::Vector3;
use quadsim_control::FunnelBoundary;
use quadsim_core::{Outcome, SplitMix64};
use quadsim_sim::{BackendKind, Simulation, StepStatus};
use quadsim_world::Scenario;

use crate::gym_controller::{ActionSlot, GymController};
use crate::{ActionKind, ActionMap, EnvError, ObservationLayout, RewardWeights};

/// How an environment is made from a world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvOptions {
    /// What an action is.
    pub action: ActionKind,
    /// The dynamics (`None`: the world's).
    pub backend: Option<BackendKind>,
    /// Each reset moves the world's initial position by a uniform draw in ±this per axis, m
    /// (default 0.1).
    pub initial_spread_m: f64,
    /// A residual action's share of the thrust–torque ranges (default 0.25).
    pub residual_scale: f64,
    /// The reward.
    pub reward: RewardWeights,
}

impl Default for EnvOptions {
    fn default() -> Self {
        Self {
            action: ActionKind::ThrustTorque,
            backend: None,
            initial_spread_m: 0.1,
            residual_scale: 0.25,
            reward: RewardWeights::default(),
        }
    }
}

/// What one step did besides the observation.
#[derive(Debug, Clone, PartialEq)]
pub struct StepResult {
    /// The step's reward ([`RewardWeights`]).
    pub reward: f64,
    /// The episode ended in a collision, a non-finite value or a fly-away.
    pub terminated: bool,
    /// The episode reached the world's duration.
    pub truncated: bool,
    /// 1 when the true position error is outside the funnel on some axis at the step's end (the
    /// safety-gymnasium convention for constrained RL), else 0; always 0 without a funnel.
    pub cost: f64,
    /// `B_i(t) − |e_i(t)|` per axis at the step's end, m (∞ without a funnel).
    pub funnel_margin_m: [f64; 3],
    /// How the episode ended, on its last step.
    pub outcome: Option<Outcome>,
}

impl StepResult {
    /// What the step that resets an environment reports (gymnasium's autoreset): reward 0, no
    /// end, no cost, no margin known.
    pub fn after_reset() -> Self {
        Self {
            reward: 0.0,
            terminated: false,
            truncated: false,
            cost: 0.0,
            funnel_margin_m: [f64::INFINITY; 3],
            outcome: None,
        }
    }
}

/// Everything of an environment but its simulation: the world, the action map, the
/// observation layout, the funnel, the action slot its controller reads, the draws.
pub(crate) struct EnvCore {
    scenario: Arc<Scenario>,
    options: EnvOptions,
    map: ActionMap,
    layout: ObservationLayout,
    funnels: Option<[FunnelBoundary; 3]>,
    slot: ActionSlot,
    rng: SplitMix64,
    control_divider: u64,
    ended: Option<Outcome>,
    images: crate::ImageLayout,
}

impl EnvCore {
    pub(crate) fn new(scenario: Arc<Scenario>, options: EnvOptions) -> Result<Self, EnvError> {
        quadsim_core::OutOfRange::non_negative("initial_spread_m", options.initial_spread_m)?;
        quadsim_core::OutOfRange::positive("residual_scale", options.residual_scale)?;
        let map = ActionMap::new(options.action, scenario.model(), options.residual_scale);
        let layout = ObservationLayout {
            beams: scenario
                .config()
                .plant
                .range_finder
                .as_ref()
                .map_or(0, |r| r.directions_body.len()),
        };
        let slot: ActionSlot = Arc::new(Mutex::new(vec![0.0; map.len()]));
        Ok(Self {
            images: crate::ImageLayout::of(&scenario),
            funnels: scenario.funnels(),
            control_divider: scenario.config().control_divider()?,
            scenario,
            options,
            map,
            layout,
            slot,
            rng: SplitMix64::stream(0, quadsim_core::stream_ids::GYM_EPISODE),
            ended: None,
        })
    }

    /// A new episode's run (built to share a rapier world with `shared`): the draws start
    /// afresh from `seed` when given, and the initial position moves by the next draw.
    pub(crate) fn episode(
        &mut self,
        seed: Option<u64>,
        shared: bool,
    ) -> Result<Simulation, EnvError> {
        let mut builder = self.episode_builder(seed);
        if shared {
            builder = builder.shared();
        }
        Ok(self.scenario.located(builder.build())?)
    }

    /// The builder of a new episode's run (see [`Self::episode`]), its controller reading the
    /// action slot.
    pub(crate) fn episode_builder(&mut self, seed: Option<u64>) -> quadsim_sim::SimulationBuilder {
        if let Some(seed) = seed {
            self.rng = SplitMix64::stream(seed, quadsim_core::stream_ids::GYM_EPISODE);
        }
        let spread = self.options.initial_spread_m;
        let offset = Vector3::new(
            self.rng.uniform(-spread, spread),
            self.rng.uniform(-spread, spread),
            self.rng.uniform(-spread, spread),
        );
        let scenario = &self.scenario;
        let mut initial = scenario.config().plant.initial_state;
        initial.position_world += offset;
        self.slot
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .iter_mut()
            .for_each(|a| *a = 0.0);
        let controller = GymController {
            map: self.map.clone(),
            slot: Arc::clone(&self.slot),
            inner: (self.map.kind() == ActionKind::Residual).then(|| scenario.controller()),
        };
        let mut builder = scenario
            .builder()
            .initial_state(initial)
            .controller(controller);
        if let Some(backend) = self.options.backend {
            builder = builder.backend(backend);
        }
        self.ended = None;
        builder
    }

    /// Hands `action` to the controller for the next control period.
    pub(crate) fn set_action(&self, action: &[f64]) -> Result<(), EnvError> {
        if let Some(outcome) = &self.ended {
            return Err(EnvError::Ended(outcome.kind().to_string()));
        }
        self.map.check(action)?;
        self.slot
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .copy_from_slice(action);
        Ok(())
    }

    /// The observation of `sim` into `obs`.
    pub(crate) fn observe(&self, sim: &Simulation, obs: &mut [f64]) {
        self.layout
            .fill(sim.state(), sim.reference(), sim.ranges_m().as_slice(), obs);
    }

    /// What a control period with `action` that ended with `outcome` (if the run ended) did;
    /// the observation at its end into `obs`.
    pub(crate) fn result(
        &mut self,
        sim: &Simulation,
        action: &[f64],
        outcome: Option<Outcome>,
        obs: &mut [f64],
    ) -> StepResult {
        self.observe(sim, obs);
        let state = sim.state();
        let reference = sim.reference();
        let e_p = state.position_world - reference.position_world;
        let e_v = state.velocity_world - reference.velocity_world;
        let (terminated, truncated) = match &outcome {
            None => (false, false),
            Some(Outcome::Completed) | Some(Outcome::Interrupted { .. }) => (false, true),
            Some(_) => (true, false),
        };
        let reward = self
            .options
            .reward
            .reward(e_p.norm(), e_v.norm(), action, terminated);
        let mut funnel_margin_m = [f64::INFINITY; 3];
        let mut cost = 0.0;
        if let Some(funnels) = &self.funnels {
            let t = sim.time_s();
            for i in 0..3 {
                let b = funnels[i].value(t);
                funnel_margin_m[i] = b - e_p[i].abs();
                if quadsim_core::outside_funnel(e_p[i], b) {
                    cost = 1.0;
                }
            }
        }
        self.ended = outcome.clone();
        StepResult {
            reward,
            terminated,
            truncated,
            cost,
            funnel_margin_m,
            outcome,
        }
    }

    pub(crate) fn images(&self) -> &crate::ImageLayout {
        &self.images
    }

    pub(crate) fn max_range_m(&self) -> Option<f64> {
        self.scenario
            .config()
            .plant
            .range_finder
            .as_ref()
            .map(|r| r.max_range_m)
    }

    pub(crate) fn control_divider(&self) -> u64 {
        self.control_divider
    }

    pub(crate) fn observation_len(&self) -> usize {
        self.layout.len()
    }

    pub(crate) fn action_len(&self) -> usize {
        self.map.len()
    }
}

/// One world as an environment: [`Env::reset`] starts an episode, [`Env::step`] flies one
/// control period with an action.
pub struct Env {
    core: EnvCore,
    sim: Simulation,
    /// Whether [`Env::reset`] has been called: [`Env::step`] refuses before it.
    reset_called: bool,
}

impl std::fmt::Debug for Env {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Env")
            .field("world", &self.core.scenario.name())
            .field("action", &self.core.options.action)
            .finish()
    }
}

impl Env {
    /// An environment of `scenario`, its run built (with seed 0) but not started: call
    /// [`Env::reset`] before the first [`Env::step`], as gymnasium's contract asks.
    pub fn new(scenario: Arc<Scenario>, options: EnvOptions) -> Result<Self, EnvError> {
        let mut core = EnvCore::new(scenario, options)?;
        let sim = core.episode(Some(0), false)?;
        Ok(Self {
            core,
            sim,
            reset_called: false,
        })
    }

    /// Starts an episode and writes its first observation into `obs`. With a seed, the draws of
    /// the initial position start afresh from it; without, they continue.
    pub fn reset(&mut self, seed: Option<u64>, obs: &mut [f64]) -> Result<(), EnvError> {
        self.sim = self.core.episode(seed, false)?;
        self.core.observe(&self.sim, obs);
        self.reset_called = true;
        Ok(())
    }

    /// Flies one control period with `action` and writes the observation at its end into `obs`.
    ///
    /// # Errors
    /// [`EnvError::NotReset`] before the first [`Env::reset`], [`EnvError::Ended`] after the
    /// episode's end, [`EnvError::ActionLength`] for an action of the wrong length.
    pub fn step(&mut self, action: &[f64], obs: &mut [f64]) -> Result<StepResult, EnvError> {
        if !self.reset_called {
            return Err(EnvError::NotReset);
        }
        self.core.set_action(action)?;
        let mut outcome = None;
        for _ in 0..self.core.control_divider {
            if let StepStatus::Finished(o) = self.sim.step() {
                outcome = Some(o);
                break;
            }
        }
        Ok(self.core.result(&self.sim, action, outcome, obs))
    }

    /// Numbers in an observation.
    pub fn observation_len(&self) -> usize {
        self.core.observation_len()
    }

    /// Numbers in an action.
    pub fn action_len(&self) -> usize {
        self.core.action_len()
    }

    /// The action map (the vehicle's ranges).
    pub fn action_map(&self) -> &ActionMap {
        &self.core.map
    }

    /// The simulation of the current episode.
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// The world.
    pub fn scenario(&self) -> &Scenario {
        &self.core.scenario
    }

    /// How the episode ended, once it has.
    pub fn ended(&self) -> Option<&Outcome> {
        self.core.ended.as_ref()
    }

    /// The depth image and lidar scan the observation may carry.
    pub fn images(&self) -> &crate::ImageLayout {
        self.core.images()
    }

    /// The latest depth image into `depth` and lidar scan into `lidar` (see
    /// [`crate::ImageLayout::write`]).
    pub fn write_images(&self, depth: &mut [f32], lidar: &mut [f32]) {
        self.core.images().write(&self.sim, depth, lidar);
    }

    /// The range finder's longest range, m (`None` without one).
    pub fn max_range_m(&self) -> Option<f64> {
        self.core.max_range_m()
    }

    /// Control periods in a whole episode.
    pub fn max_episode_steps(&self) -> u64 {
        self.core
            .scenario
            .config()
            .total_steps()
            .div_ceil(self.core.control_divider)
    }
}
