//! [`VecEnv`]: many environments stepped together, in parallel.

use rayon::prelude::*;

use crate::{Env, EnvError, StepResult};

/// `N` environments of one world stepped in one call, across the machine's cores (rayon), with
/// gymnasium 1.x's "next-step" autoreset: the step after an episode ends resets that
/// environment (ignoring its action) and reports the reset observation with reward 0 and no end.
///
/// Environment `i` of a vector reset with `seed` is seeded `seed + i`: it flies bit for bit as a
/// single [`Env`] reset with that seed.
#[derive(Debug)]
pub struct VecEnv {
    envs: Vec<Env>,
    needs_reset: Vec<bool>,
}

impl VecEnv {
    /// The vector of `envs` (at least one, all of one world).
    pub fn new(envs: Vec<Env>) -> Self {
        let n = envs.len();
        Self {
            envs,
            needs_reset: vec![false; n],
        }
    }

    /// Environments in the vector.
    pub fn len(&self) -> usize {
        self.envs.len()
    }

    /// Whether the vector is empty.
    pub fn is_empty(&self) -> bool {
        self.envs.is_empty()
    }

    /// The environments.
    pub fn envs(&self) -> &[Env] {
        &self.envs
    }

    /// Resets every environment (`seed + i` for environment `i`, or continuing each one's
    /// draws) and writes the observations, one row per environment, into `obs`.
    pub fn reset(&mut self, seed: Option<u64>, obs: &mut [f64]) -> Result<(), EnvError> {
        let seeds: Option<Vec<u64>> = seed.map(|s| {
            (0..self.envs.len() as u64)
                .map(|i| s.wrapping_add(i))
                .collect()
        });
        self.reset_each(seeds.as_deref(), obs)
    }

    /// Resets every environment, environment `i` with `seeds[i]` (or each continuing its
    /// draws), and writes the observations into `obs`.
    pub fn reset_each(&mut self, seeds: Option<&[u64]>, obs: &mut [f64]) -> Result<(), EnvError> {
        let len = self.envs[0].observation_len();
        self.envs
            .par_iter_mut()
            .zip(obs.par_chunks_mut(len))
            .enumerate()
            .try_for_each(|(i, (env, row))| env.reset(seeds.map(|s| s[i]), row))?;
        self.needs_reset.iter_mut().for_each(|r| *r = false);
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
        let obs_len = self.envs[0].observation_len();
        let act_len = self.envs[0].action_len();
        self.envs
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
            })
    }
}
