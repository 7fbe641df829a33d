//! [`SwarmEnv`]: a swarm world as a multi-agent environment (PettingZoo's parallel API): one
//! agent per vehicle, all acting at once, each observing itself and its neighbours.

use std::sync::Arc;

use quadsim_core::Outcome;
use quadsim_world::SwarmWorld;

use crate::env::EnvCore;
use crate::{EnvError, EnvOptions, StepResult};

/// A swarm world as an environment of one agent per vehicle (named as the vehicles are). Each
/// agent's action drives its vehicle's controller as [`crate::Env`]'s does; its observation is a
/// single vehicle's ([`crate::ObservationLayout`]) followed by, for every other vehicle in the
/// swarm's order, its position and velocity relative to this one (world frame, m and m/s: six
/// numbers; zeros for a vehicle that has left the world). Each agent's reward is a single
/// vehicle's; a contact ends the agents in it (`terminated`), and what it does to the others is
/// the world's `[swarm] on_contact` (`swarm_stopped` ends them `truncated`).
pub struct SwarmEnv {
    world: Arc<SwarmWorld>,
    cores: Vec<EnvCore>,
    swarm: Option<quadsim_sim::Swarm>,
    /// Whether each agent is still acting in this episode.
    active: Vec<bool>,
    control_divider: u64,
}

impl std::fmt::Debug for SwarmEnv {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SwarmEnv")
            .field("world", &self.world.name())
            .field("agents", &self.cores.len())
            .finish_non_exhaustive()
    }
}

impl SwarmEnv {
    /// An environment of `world` (every vehicle at the same control rate), not started: call
    /// [`Self::reset`] first.
    pub fn new(world: Arc<SwarmWorld>, options: EnvOptions) -> Result<Self, EnvError> {
        let mut cores = Vec::with_capacity(world.vehicles().len());
        let mut divider = None;
        for (_, scenario) in world.vehicles() {
            let core = EnvCore::new(Arc::new(scenario.clone()), options)?;
            let d = *divider.get_or_insert(core.control_divider());
            if d != core.control_divider() {
                return Err(EnvError::Option(quadsim_core::OutOfRange::new(
                    "run.control_rate_hz",
                    format!(
                        "{} physics steps per control period",
                        core.control_divider()
                    ),
                    format!("the same for every vehicle ({d})"),
                )));
            }
            cores.push(core);
        }
        Ok(Self {
            control_divider: divider.unwrap_or(1),
            active: vec![false; cores.len()],
            cores,
            world,
            swarm: None,
        })
    }

    /// The agents' names (the vehicles'), in order.
    pub fn agents(&self) -> Vec<String> {
        self.world
            .vehicles()
            .iter()
            .map(|(n, _)| n.clone())
            .collect()
    }

    /// Numbers in agent `i`'s observation.
    pub fn observation_len(&self, i: usize) -> usize {
        self.cores[i].observation_len() + 6 * (self.cores.len() - 1)
    }

    /// Numbers in agent `i`'s action.
    pub fn action_len(&self, i: usize) -> usize {
        self.cores[i].action_len()
    }

    /// Whether agent `i` still acts in this episode.
    pub fn is_active(&self, i: usize) -> bool {
        self.active[i]
    }

    /// Control periods in a whole episode (the longest vehicle's).
    pub fn max_episode_steps(&self) -> u64 {
        self.world
            .vehicles()
            .iter()
            .map(|(_, s)| s.config().total_steps())
            .max()
            .unwrap_or(0)
            .div_ceil(self.control_divider)
    }

    /// Starts an episode (each vehicle's draws from `seed` plus its index, when given) and
    /// writes each agent's first observation into `obs[i]`.
    pub fn reset(&mut self, seed: Option<u64>, obs: &mut [Vec<f64>]) -> Result<(), EnvError> {
        let mut builder = self.world.builder_without_vehicles();
        for (i, (core, (name, _))) in self.cores.iter_mut().zip(self.world.vehicles()).enumerate() {
            let run = core.episode_builder(seed.map(|s| s.wrapping_add(i as u64)));
            builder = builder.vehicle(name.clone(), run);
        }
        let swarm = builder.build().map_err(EnvError::Sim)?;
        self.active.iter_mut().for_each(|a| *a = true);
        self.swarm = Some(swarm);
        for (i, o) in obs.iter_mut().enumerate().take(self.cores.len()) {
            self.observe(i, o);
        }
        Ok(())
    }

    /// Agent `i`'s observation into `obs`.
    fn observe(&self, i: usize, obs: &mut [f64]) {
        let swarm = self.swarm.as_ref().expect("reset first");
        let own = self.cores[i].observation_len();
        self.cores[i].observe(swarm.vehicle(i), &mut obs[..own]);
        let me = swarm.vehicle(i).state();
        let mut k = own;
        for j in (0..self.cores.len()).filter(|&j| j != i) {
            let other = swarm.vehicle(j);
            let (dp, dv) = if other.outcome().is_some() && !self.active[j] {
                (nalgebra::Vector3::zeros(), nalgebra::Vector3::zeros())
            } else {
                (
                    other.state().position_world - me.position_world,
                    other.state().velocity_world - me.velocity_world,
                )
            };
            obs[k..k + 3].copy_from_slice(dp.as_slice());
            obs[k + 3..k + 6].copy_from_slice(dv.as_slice());
            k += 6;
        }
    }

    /// Flies one control period with `actions[i]` for every active agent `i` (the others'
    /// entries are ignored) and writes the observations at its end into `obs`; returns each
    /// active agent's result (`None` for the agents that had ended before).
    ///
    /// # Errors
    /// [`EnvError::NotReset`] before the first [`Self::reset`], [`EnvError::ActionLength`] for
    /// an action of the wrong length.
    pub fn step(
        &mut self,
        actions: &[Vec<f64>],
        obs: &mut [Vec<f64>],
    ) -> Result<Vec<Option<StepResult>>, EnvError> {
        let Some(swarm) = self.swarm.as_mut() else {
            return Err(EnvError::NotReset);
        };
        for (i, core) in self.cores.iter().enumerate() {
            if self.active[i] {
                core.set_action(&actions[i])?;
            }
        }
        for _ in 0..self.control_divider {
            if !swarm.running() {
                break;
            }
            swarm.step()?;
        }
        let mut results = Vec::with_capacity(self.cores.len());
        for i in 0..self.cores.len() {
            if !self.active[i] {
                results.push(None);
                continue;
            }
            let swarm = self.swarm.as_ref().expect("reset");
            let outcome = swarm.vehicle(i).outcome().cloned().map(|o| match o {
                // Stopped by another's contact: the episode is cut short, not failed.
                Outcome::SwarmStopped { time_s, .. } => Outcome::Interrupted { time_s },
                other => other,
            });
            let own = self.cores[i].observation_len();
            let result = self.cores[i].result(
                swarm.vehicle(i),
                &actions[i],
                outcome.clone(),
                &mut obs[i][..own],
            );
            results.push(Some(result));
        }
        for (i, r) in results.iter().enumerate() {
            if r.as_ref().is_some_and(|r| r.terminated || r.truncated) {
                self.active[i] = false;
            }
        }
        for (i, o) in obs.iter_mut().enumerate().take(self.cores.len()) {
            if results[i].is_some() {
                self.observe(i, o);
            }
        }
        Ok(results)
    }
}
