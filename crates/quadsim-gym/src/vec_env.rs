//! [`VecEnv`]: many environments stepped together, in parallel.

use std::sync::Arc;

use quadsim_sim::{BackendKind, Fleet};
use quadsim_world::Scenario;
use rayon::prelude::*;

use crate::env::EnvCore;
use crate::{Env, EnvError, EnvOptions, StepResult};

/// `N` environments of one world stepped in one call, across the machine's cores (rayon), with
/// gymnasium 1.x's "next-step" autoreset: the step after an episode ends resets that
/// environment (ignoring its action) and reports the reset observation with reward 0 and no end.
///
/// On the model backend each environment is a [`Env`] of its own; on rapier the environments are
/// split into one batch per worker thread, each batch one shared rapier world (a [`Fleet`]:
/// rapier's fixed cost per step paid once per batch), each vehicle flying bit for bit as alone.
///
/// Environment `i` of a vector reset with `seed` is seeded `seed + i`: it flies bit for bit as a
/// single [`Env`] reset with that seed.
pub struct VecEnv {
    engine: Engine,
    needs_reset: Vec<bool>,
    /// Whether [`VecEnv::reset`] has been called: [`VecEnv::step`] refuses before it.
    reset_called: bool,
    obs_len: usize,
    act_len: usize,
}

enum Engine {
    Separate(Vec<Env>),
    Shared(Vec<Batch>),
}

/// Environments sharing one rapier world.
struct Batch {
    cores: Vec<EnvCore>,
    fleet: Option<Fleet>,
}

impl std::fmt::Debug for VecEnv {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("VecEnv")
            .field("num_envs", &self.needs_reset.len())
            .field(
                "shared_worlds",
                &match &self.engine {
                    Engine::Separate(_) => 0,
                    Engine::Shared(b) => b.len(),
                },
            )
            .finish()
    }
}

impl VecEnv {
    /// `num_envs` environments of `scenario` (at least one), built with seeds `0..num_envs`;
    /// call [`VecEnv::reset`] before the first [`VecEnv::step`], as gymnasium's contract asks.
    pub fn new(
        scenario: Arc<Scenario>,
        options: EnvOptions,
        num_envs: usize,
    ) -> Result<Self, EnvError> {
        let num_envs = num_envs.max(1);
        let mut config = scenario.config().clone();
        if let Some(b) = options.backend {
            config.plant.backend = b;
        }
        let shared =
            config.plant.backend == BackendKind::Rapier && config.check_shareable().is_ok();
        let engine = if shared {
            let batches = rayon::current_num_threads().clamp(1, num_envs);
            let per = num_envs.div_ceil(batches);
            let cores = (0..num_envs)
                .map(|_| EnvCore::new(Arc::clone(&scenario), options))
                .collect::<Result<Vec<_>, _>>()?;
            let mut batches_out = Vec::new();
            let mut cores = cores.into_iter().peekable();
            while cores.peek().is_some() {
                batches_out.push(Batch {
                    cores: cores.by_ref().take(per).collect(),
                    fleet: None,
                });
            }
            Engine::Shared(batches_out)
        } else {
            Engine::Separate(
                (0..num_envs)
                    .into_par_iter()
                    .map(|_| Env::new(Arc::clone(&scenario), options))
                    .collect::<Result<Vec<_>, _>>()?,
            )
        };
        let probe = EnvCore::new(scenario, options)?;
        let mut v = Self {
            engine,
            needs_reset: vec![false; num_envs],
            reset_called: false,
            obs_len: probe.observation_len(),
            act_len: probe.action_len(),
        };
        let mut obs = vec![0.0; num_envs * v.obs_len];
        v.reset(Some(0), &mut obs)?;
        // Built and ready, but gymnasium's contract holds: reset before the first step.
        v.reset_called = false;
        Ok(v)
    }

    /// Environments in the vector.
    pub fn len(&self) -> usize {
        self.needs_reset.len()
    }

    /// Whether the vector is empty (never).
    pub fn is_empty(&self) -> bool {
        self.needs_reset.is_empty()
    }

    /// Numbers in an observation.
    pub fn observation_len(&self) -> usize {
        self.obs_len
    }

    /// Numbers in an action.
    pub fn action_len(&self) -> usize {
        self.act_len
    }

    /// The depth image and lidar scan each environment's observation may carry.
    pub fn images(&self) -> crate::ImageLayout {
        match &self.engine {
            Engine::Separate(envs) => envs[0].images().clone(),
            Engine::Shared(batches) => batches[0].cores[0].images().clone(),
        }
    }

    /// Every environment's latest depth image into its row of `depth` (`N ×` the image's
    /// length) and lidar scan into its row of `lidar` — one batch each, written in parallel; an
    /// empty slice skips it.
    pub fn write_images(&mut self, depth: &mut [f32], lidar: &mut [f32]) {
        let layout = self.images();
        let (dl, ll) = (layout.depth_len(), layout.lidar_len());
        let n = self.len();
        let (mut d_rows, mut l_rows) = (batch_rows(depth, dl, n), batch_rows(lidar, ll, n));
        match &mut self.engine {
            // `&mut` for rayon: a simulation is `Send`, not `Sync`.
            Engine::Separate(envs) => envs
                .par_iter_mut()
                .zip(d_rows.par_iter_mut())
                .zip(l_rows.par_iter_mut())
                .for_each(|((env, d), l)| layout.write(env.simulation(), d, l)),
            Engine::Shared(batches) => {
                let mut jobs = Vec::new();
                let (mut d_rest, mut l_rest) = (&mut d_rows[..], &mut l_rows[..]);
                for batch in batches.iter_mut() {
                    let k = batch.cores.len();
                    let (d, d_tail) = d_rest.split_at_mut(k);
                    let (l, l_tail) = l_rest.split_at_mut(k);
                    (d_rest, l_rest) = (d_tail, l_tail);
                    jobs.push((batch, d, l));
                }
                jobs.into_par_iter().for_each(|(batch, d, l)| {
                    let fleet = batch
                        .fleet
                        .as_mut()
                        .expect("a vector env is reset when made");
                    for (j, (d, l)) in d.iter_mut().zip(l.iter_mut()).enumerate() {
                        layout.write(fleet.run_at(j), d, l);
                    }
                });
            }
        }
    }

    /// The range finder's longest range, m (`None` without one).
    pub fn max_range_m(&self) -> Option<f64> {
        match &self.engine {
            Engine::Separate(envs) => envs[0].max_range_m(),
            Engine::Shared(batches) => batches[0].cores[0].max_range_m(),
        }
    }

    /// Whether the environments share rapier worlds (one per batch).
    pub fn shares_worlds(&self) -> bool {
        matches!(self.engine, Engine::Shared(_))
    }

    /// Resets every environment (`seed + i` for environment `i`, or continuing each one's
    /// draws) and writes the observations, one row per environment, into `obs`.
    pub fn reset(&mut self, seed: Option<u64>, obs: &mut [f64]) -> Result<(), EnvError> {
        let seeds: Option<Vec<u64>> =
            seed.map(|s| (0..self.len() as u64).map(|i| s.wrapping_add(i)).collect());
        self.reset_each(seeds.as_deref(), obs)
    }

    /// Resets every environment, environment `i` with `seeds[i]` (or each continuing its
    /// draws), and writes the observations into `obs`.
    pub fn reset_each(&mut self, seeds: Option<&[u64]>, obs: &mut [f64]) -> Result<(), EnvError> {
        let len = self.obs_len;
        match &mut self.engine {
            Engine::Separate(envs) => envs
                .par_iter_mut()
                .zip(obs.par_chunks_mut(len))
                .enumerate()
                .try_for_each(|(i, (env, row))| env.reset(seeds.map(|s| s[i]), row))?,
            Engine::Shared(batches) => {
                let mut start = 0;
                let mut jobs = Vec::new();
                let mut rest = &mut obs[..];
                for batch in batches.iter_mut() {
                    let n = batch.cores.len();
                    let (rows, tail) = rest.split_at_mut(n * len);
                    rest = tail;
                    jobs.push((batch, rows, start));
                    start += n;
                }
                jobs.into_par_iter()
                    .try_for_each(|(batch, rows, start)| batch.reset(seeds, start, rows, len))?;
            }
        }
        self.needs_reset.iter_mut().for_each(|r| *r = false);
        self.reset_called = true;
        Ok(())
    }

    /// Steps every environment with its row of `actions`, writing its observation into its row
    /// of `obs` and its result into `results`.
    pub fn step(
        &mut self,
        actions: &[f64],
        obs: &mut [f64],
        results: &mut [StepResult],
    ) -> Result<(), EnvError> {
        if !self.reset_called {
            return Err(EnvError::NotReset);
        }
        let (obs_len, act_len) = (self.obs_len, self.act_len);
        match &mut self.engine {
            Engine::Separate(envs) => envs
                .par_iter_mut()
                .zip(self.needs_reset.par_iter_mut())
                .zip(obs.par_chunks_mut(obs_len))
                .zip(actions.par_chunks(act_len))
                .zip(results.par_iter_mut())
                .try_for_each(|((((env, needs_reset), row), action), result)| {
                    if *needs_reset {
                        env.reset(None, row)?;
                        *needs_reset = false;
                        *result = StepResult::after_reset();
                        return Ok(());
                    }
                    *result = env.step(action, row)?;
                    *needs_reset = result.terminated || result.truncated;
                    Ok(())
                }),
            Engine::Shared(batches) => {
                let mut jobs = Vec::new();
                let (mut obs, mut actions, mut results, mut resets) = (
                    &mut obs[..],
                    actions,
                    &mut results[..],
                    &mut self.needs_reset[..],
                );
                for batch in batches.iter_mut() {
                    let n = batch.cores.len();
                    let (o, o_tail) = obs.split_at_mut(n * obs_len);
                    let (a, a_tail) = actions.split_at(n * act_len);
                    let (r, r_tail) = results.split_at_mut(n);
                    let (z, z_tail) = resets.split_at_mut(n);
                    (obs, actions, results, resets) = (o_tail, a_tail, r_tail, z_tail);
                    jobs.push((batch, o, a, r, z));
                }
                jobs.into_par_iter()
                    .try_for_each(|(batch, o, a, r, z)| batch.step(a, o, r, z, obs_len, act_len))
            }
        }
    }
}

/// `buf` as `n` rows of `len` (`n` empty rows when it is empty).
fn batch_rows(buf: &mut [f32], len: usize, n: usize) -> Vec<&mut [f32]> {
    if buf.is_empty() || len == 0 {
        (0..n).map(|_| &mut [][..]).collect()
    } else {
        buf.chunks_mut(len).collect()
    }
}

impl Batch {
    fn reset(
        &mut self,
        seeds: Option<&[u64]>,
        start: usize,
        rows: &mut [f64],
        len: usize,
    ) -> Result<(), EnvError> {
        let sims = self
            .cores
            .iter_mut()
            .enumerate()
            .map(|(j, core)| core.episode(seeds.map(|s| s[start + j]), true))
            .collect::<Result<Vec<_>, _>>()?;
        let fleet = Fleet::new(sims)?;
        for (j, (core, row)) in self.cores.iter().zip(rows.chunks_mut(len)).enumerate() {
            core.observe(fleet.run_at(j), row);
        }
        self.fleet = Some(fleet);
        Ok(())
    }

    fn step(
        &mut self,
        actions: &[f64],
        obs: &mut [f64],
        results: &mut [StepResult],
        needs_reset: &mut [bool],
        obs_len: usize,
        act_len: usize,
    ) -> Result<(), EnvError> {
        let fleet = self
            .fleet
            .as_mut()
            .expect("a vector env is reset when made");
        for (j, core) in self.cores.iter().enumerate() {
            if !needs_reset[j] {
                core.set_action(&actions[j * act_len..(j + 1) * act_len])?;
            }
        }
        let divider = self.cores[0].control_divider();
        for _ in 0..divider {
            if !fleet.running() {
                break;
            }
            fleet.step()?;
        }
        for (j, core) in self.cores.iter_mut().enumerate() {
            let row = &mut obs[j * obs_len..(j + 1) * obs_len];
            if needs_reset[j] {
                let sim = core.episode(None, true)?;
                fleet.replace(j, sim)?;
                core.observe(fleet.run_at(j), row);
                results[j] = StepResult::after_reset();
                needs_reset[j] = false;
            } else {
                let action = &actions[j * act_len..(j + 1) * act_len];
                let outcome = fleet.run_at(j).outcome().cloned();
                results[j] = core.result(fleet.run_at(j), action, outcome, row);
                needs_reset[j] = results[j].terminated || results[j].truncated;
            }
        }
        Ok(())
    }
}
