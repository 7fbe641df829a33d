//! [`SwarmWorld`]: a world file with `[[vehicles]]`: many vehicles in one world, the top-level
//! tables the defaults every vehicle shares, each `[[vehicles]]` entry what is its own.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use quadsim_sim::{
    Environment, SimError, SimulationBuilder, Swarm, SwarmBuilder, SwarmContactPolicy,
};
use serde::{Deserialize, Serialize};

use crate::{Scenario, WorldError};

/// The keys a `[[vehicles]]` entry may hold: its name and the tables of a world file that
/// belong to one vehicle. The run's settings, the wind and the obstacles are the world's.
pub const VEHICLE_KEYS: [&str; 11] = [
    "name",
    "vehicle",
    "initial",
    "bounds",
    "trajectory",
    "controller",
    "disturbances",
    "range_finder",
    "faults",
    "sensors",
    "estimator",
];

/// `[swarm]`: what a contact does and whether the vehicles' wakes act.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SwarmConfig {
    /// `"stop"` (default: the first contact ends the run), `"drop_out"` (the vehicles in it end
    /// and leave the world, the others fly on) or `"continue"` (contacts are physical and
    /// recorded).
    pub on_contact: SwarmContactPolicy,
    /// Whether a vehicle's wake pushes down the vehicles below it (default false;
    /// gym-pybullet-drones' empirical model with each vehicle's URDF coefficients).
    pub downwash: bool,
}

/// A validated swarm world: one [`Scenario`] per vehicle (the world's defaults with the vehicle's
/// own tables merged in), the obstacles they share, the `[swarm]` settings.
///
/// A `[[vehicles]]` entry's tables merge into the world's key by key (`initial = { position =
/// … }` keeps the world's `initial.rpy`); a `trajectory` or `controller` of another `type`
/// replaces the world's whole; arrays (`sensors`, `faults`, `disturbances`) replace the world's.
#[derive(Debug, Clone)]
pub struct SwarmWorld {
    name: String,
    path: PathBuf,
    text: String,
    vehicles: Vec<(String, Scenario)>,
    environment: Arc<Environment>,
    config: SwarmConfig,
}

impl SwarmWorld {
    /// Whether world-file text describes a swarm (it has `[[vehicles]]`).
    pub fn is_swarm(text: &str) -> bool {
        toml::from_str::<toml::Table>(text).is_ok_and(|t| t.contains_key("vehicles"))
    }

    /// Reads, parses and validates a swarm world file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, WorldError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| WorldError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses and validates swarm world-file text; `path` names it and anchors relative paths.
    pub fn parse(text: &str, path: &Path) -> Result<Self, WorldError> {
        Self::parse_unlocated(text, path).map_err(|e| e.located(text))
    }

    fn parse_unlocated(text: &str, path: &Path) -> Result<Self, WorldError> {
        let invalid = |field: String, value: String, reason: String| WorldError::Invalid {
            path: path.to_path_buf(),
            line: None,
            field,
            value,
            reason,
        };
        let mut table: toml::Table = toml::from_str(text).map_err(|e| {
            // The same message and place as a world without vehicles.
            match crate::error_mapping::parse_toml(text, path) {
                Err(located) => located,
                Ok(_) => invalid("".into(), String::new(), e.message().to_string()),
            }
        })?;
        let entries = match table.remove("vehicles") {
            Some(toml::Value::Array(entries)) if !entries.is_empty() => entries,
            _ => {
                return Err(invalid(
                    "vehicles".into(),
                    String::new(),
                    "allowed: one [[vehicles]] table or more".into(),
                ));
            }
        };
        let config = match table.remove("swarm") {
            Some(value) => value.try_into::<SwarmConfig>().map_err(|e| {
                invalid(
                    "swarm".into(),
                    String::new(),
                    e.message().trim().to_string(),
                )
            })?,
            None => SwarmConfig::default(),
        };
        if table.contains_key("variants") {
            return Err(invalid(
                "variants".into(),
                String::new(),
                "a swarm world has no [[variants]]; allowed: [[vehicles]] alone".into(),
            ));
        }
        let name = match table.get("name") {
            Some(toml::Value::String(n)) => n.clone(),
            _ => path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "swarm".into()),
        };
        let mut vehicles: Vec<(String, Scenario)> = Vec::with_capacity(entries.len());
        for (i, entry) in entries.into_iter().enumerate() {
            let (vehicle, own) = vehicle_entry(i, entry, &vehicles, &invalid)?;
            let mut merged = table.clone();
            merge(&mut merged, own);
            merged.insert(
                "name".into(),
                toml::Value::String(format!("{name}/{vehicle}")),
            );
            let merged_text = toml::to_string(&merged)
                .map_err(|e| invalid(format!("vehicles[{i}]"), String::new(), e.to_string()))?;
            let scenario =
                Scenario::parse_merged(&merged_text, path).map_err(|e| WorldError::InVehicle {
                    vehicle: vehicle.clone(),
                    error: Box::new(relocated(e, text, i)),
                })?;
            vehicles.push((vehicle, scenario));
        }
        let environment = Arc::clone(&vehicles[0].1.config().plant.environment);
        Ok(Self {
            name,
            path: path.to_path_buf(),
            text: text.to_string(),
            vehicles,
            environment,
            config,
        })
    }

    /// The world's name (its `name`, else the file's stem).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The world file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The vehicles: each name with its scenario (the world's defaults and its own tables).
    pub fn vehicles(&self) -> &[(String, Scenario)] {
        &self.vehicles
    }

    /// The `[swarm]` settings.
    pub fn config(&self) -> &SwarmConfig {
        &self.config
    }

    /// The obstacles every vehicle flies among (laid out, for `scatter` entries that keep clear
    /// of the path, around the first vehicle's trajectory).
    pub fn environment(&self) -> &Arc<Environment> {
        &self.environment
    }

    /// The separation certificate (`quadsim check`): every pair of vehicles swept with its
    /// references, funnels (for funnel-controlled vehicles; the reference alone otherwise) and
    /// bounding radii, sampled every `step_s` over the longest vehicle's run.
    pub fn separation(&self, step_s: f64) -> Result<quadsim_sim::SeparationReport, WorldError> {
        let trajectories: Vec<_> = self.vehicles.iter().map(|(_, s)| s.trajectory()).collect();
        let zero = |_: f64| nalgebra::Vector3::zeros();
        let bounds: Vec<Option<_>> = self.vehicles.iter().map(|(_, s)| s.error_bound()).collect();
        let vehicles: Vec<quadsim_sim::CertifiedVehicle<'_>> = self
            .vehicles
            .iter()
            .zip(&trajectories)
            .zip(&bounds)
            .map(
                |(((name, scenario), trajectory), bound)| quadsim_sim::CertifiedVehicle {
                    name,
                    trajectory: trajectory.as_ref(),
                    half_width: match bound {
                        Some(b) => b,
                        None => &zero,
                    },
                    bounding_radius_m: scenario.model().bounding_radius_m(),
                },
            )
            .collect();
        let duration_s = self
            .vehicles
            .iter()
            .map(|(_, s)| s.config().duration_s)
            .fold(0.0, f64::max);
        quadsim_sim::sweep_separation(&vehicles, duration_s, step_s).map_err(|e| {
            WorldError::Invalid {
                path: self.path.clone(),
                line: None,
                field: "step_s".into(),
                value: step_s.to_string(),
                reason: e.to_string(),
            }
        })
    }

    /// A builder with the world's obstacles and `[swarm]` settings and no vehicles (add them
    /// with [`SwarmBuilder::vehicle`]: an environment builds each vehicle's run its own way).
    pub fn builder_without_vehicles(&self) -> SwarmBuilder {
        Swarm::builder()
            .environment(Arc::clone(&self.environment))
            .on_contact(self.config.on_contact)
            .downwash(self.config.downwash)
    }

    /// A builder pre-filled with every vehicle and the world's settings.
    pub fn builder(&self) -> SwarmBuilder {
        self.builder_with(|_, builder| builder)
    }

    /// A builder pre-filled with every vehicle, vehicle `i`'s builder changed by `prepare(i, …)`
    /// last (a bridge that wraps its flight stack: quadsim-ros2's `Ros2Attachment::apply`).
    pub fn builder_with(
        &self,
        mut prepare: impl FnMut(usize, SimulationBuilder) -> SimulationBuilder,
    ) -> SwarmBuilder {
        let mut builder = self.builder_without_vehicles();
        for (i, (name, scenario)) in self.vehicles.iter().enumerate() {
            builder = builder.vehicle(name.clone(), prepare(i, scenario.builder()));
        }
        builder
    }

    /// A ready swarm of this world; a refusal names the vehicle and its key.
    pub fn swarm(&self) -> Result<Swarm, WorldError> {
        self.swarm_with(|_, builder| builder)
    }

    /// A ready swarm of this world, vehicle `i`'s builder changed by `prepare(i, …)` last (see
    /// [`SwarmWorld::builder_with`]).
    pub fn swarm_with(
        &self,
        prepare: impl FnMut(usize, SimulationBuilder) -> SimulationBuilder,
    ) -> Result<Swarm, WorldError> {
        self.builder_with(prepare)
            .build()
            .map_err(|e| self.swarm_error(e))
    }

    /// Every vehicle flies `duration_s` instead of its world's duration.
    pub fn set_duration_s(&mut self, duration_s: f64) {
        for (_, scenario) in &mut self.vehicles {
            scenario.set_duration_s(duration_s);
        }
    }

    /// `e`, raised while building the swarm, as an error of this file.
    fn swarm_error(&self, e: SimError) -> WorldError {
        let index = |name: &str| self.vehicles.iter().position(|(n, _)| n == name);
        let text = &self.text;
        match e {
            SimError::InVehicle { vehicle, source } => {
                let i = index(&vehicle).unwrap_or(0);
                let scenario = &self.vehicles[i].1;
                let inner = scenario
                    .located(Err(*source))
                    .expect_err("an error stays one");
                WorldError::InVehicle {
                    vehicle,
                    error: Box::new(relocated(inner, text, i)),
                }
            }
            SimError::VehiclesOverlap { ref second, .. } => {
                let i = index(second).unwrap_or(0);
                let p = self.vehicles[i]
                    .1
                    .config()
                    .plant
                    .initial_state
                    .position_world;
                let field = format!("vehicles[{i}].initial.position");
                WorldError::Invalid {
                    path: self.path.clone(),
                    line: crate::locate::line_of(text, &field),
                    field,
                    value: format!("[{}, {}, {}]", p.x, p.y, p.z),
                    reason: e.to_string(),
                }
            }
            other => WorldError::Invalid {
                path: self.path.clone(),
                line: crate::locate::line_of(text, "swarm"),
                field: "swarm".into(),
                value: String::new(),
                reason: other.to_string(),
            },
        }
    }
}

/// The name and the own tables of `[[vehicles]]` entry `i`, checked: a table, a name of its
/// own, no key that is not a vehicle's.
fn vehicle_entry(
    i: usize,
    entry: toml::Value,
    before: &[(String, Scenario)],
    invalid: &dyn Fn(String, String, String) -> WorldError,
) -> Result<(String, toml::Table), WorldError> {
    let toml::Value::Table(mut own) = entry else {
        return Err(invalid(
            format!("vehicles[{i}]"),
            entry.to_string(),
            "allowed: a table ([[vehicles]])".into(),
        ));
    };
    let name = match own.remove("name") {
        Some(toml::Value::String(n)) if !n.is_empty() && !n.contains(['/', ' ']) => n,
        other => {
            return Err(invalid(
                format!("vehicles[{i}].name"),
                other.map(|v| v.to_string()).unwrap_or_default(),
                "allowed: a name of letters, digits, '_' or '-' (required; it names the \
                 vehicle's frames and its row)"
                    .into(),
            ));
        }
    };
    if let Some(j) = before.iter().position(|(n, _)| *n == name) {
        return Err(invalid(
            format!("vehicles[{i}].name"),
            format!("{name:?}"),
            format!(
                "vehicle {name} is named twice (vehicles[{j}] and vehicles[{i}]); allowed: a different name for each"
            ),
        ));
    }
    if let Some(key) = own.keys().find(|k| !VEHICLE_KEYS.contains(&k.as_str())) {
        return Err(invalid(
            format!("vehicles[{i}].{key}"),
            own[key].to_string(),
            format!(
                "vehicle {name}: unknown key {key}; allowed: {} (the run, the wind and the \
                 obstacles are the world's)",
                VEHICLE_KEYS.join(", ")
            ),
        ));
    }
    Ok((name, own))
}

/// `over` merged into `base`: tables key by key, but a table with another `type` (a trajectory,
/// a controller) and every other value replaced.
fn merge(base: &mut toml::Table, over: toml::Table) {
    for (key, value) in over {
        match (base.get_mut(&key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o))
                if b.get("type")
                    .is_none_or(|t| o.get("type").is_none_or(|u| t == u)) =>
            {
                merge(b, o)
            }
            (_, value) => {
                base.insert(key, value);
            }
        }
    }
}

/// `e`, an error of vehicle `i`'s merged world, as one of the file: its key under
/// `vehicles[i]` when the vehicle wrote it, else the world's default; the line in `text`.
fn relocated(e: WorldError, text: &str, i: usize) -> WorldError {
    match e {
        WorldError::Invalid {
            path,
            field,
            value,
            reason,
            ..
        } => {
            let own = format!("vehicles[{i}].{field}");
            let (field, line) = match crate::locate::line_of(text, &own)
                .filter(|_| written_under(text, i, &field))
            {
                Some(line) => (own, Some(line)),
                None => {
                    let line = crate::locate::line_of(text, &field);
                    (field, line)
                }
            };
            WorldError::Invalid {
                path,
                line,
                field,
                value,
                reason,
            }
        }
        WorldError::Vehicle { path, error, .. } => WorldError::Vehicle {
            line: crate::locate::line_of(text, &format!("vehicles[{i}].vehicle"))
                .or_else(|| crate::locate::line_of(text, "vehicle.urdf")),
            path,
            error,
        },
        WorldError::Parse { path, message, .. } => {
            let line = key_in_message(&message)
                .and_then(|key| line_in_vehicle(text, i, &key))
                .or_else(|| crate::locate::line_of(text, &format!("vehicles[{i}].name")))
                .unwrap_or(1);
            WorldError::Parse {
                path,
                line,
                column: 1,
                message,
            }
        }
        other => other,
    }
}

/// Whether the first segment of `field` is one of vehicle `i`'s own tables in `text`.
fn written_under(text: &str, i: usize, field: &str) -> bool {
    let Ok(table) = toml::from_str::<toml::Table>(text) else {
        return false;
    };
    let first = field.split(['.', '[']).next().unwrap_or("");
    table
        .get("vehicles")
        .and_then(|v| v.get(i))
        .and_then(|v| v.as_table())
        .is_some_and(|own| own.contains_key(first))
}

/// The key a parse error is about (`unknown field `k``), if it names one.
fn key_in_message(message: &str) -> Option<String> {
    let start = message.find("unknown field `")? + "unknown field `".len();
    let end = message[start..].find('`')? + start;
    Some(message[start..end].to_string())
}

/// The line of `[[vehicles]]` entry `i` (up to the next table header) that writes `key`,
/// alone or in an inline table.
fn line_in_vehicle(text: &str, i: usize, key: &str) -> Option<usize> {
    let start = crate::locate::line_of(text, &format!("vehicles[{i}].name"))?;
    let writes = |line: &str| {
        let t = line.trim_start();
        let assigns = |rest: &str| rest.trim_start().starts_with('=');
        t.strip_prefix(key).is_some_and(assigns)
            || [format!("{{ {key}"), format!(", {key}")]
                .iter()
                .any(|p| line.split(p.as_str()).skip(1).any(assigns))
    };
    let mut lines = text.lines().enumerate().skip(start.saturating_sub(2));
    // Back to the entry's header, then forward to the next header.
    let header = lines.find(|(_, l)| l.trim_start().starts_with("[[vehicles]]"))?;
    text.lines()
        .enumerate()
        .skip(header.0 + 1)
        .take_while(|(_, l)| !l.trim_start().starts_with('['))
        .find(|(_, l)| writes(l))
        .map(|(n, _)| n + 1)
}
