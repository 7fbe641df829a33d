//! `[[sensors]]` and `[estimator]`: what the vehicle carries and what fuses it. Serde reads each
//! entry straight into the sensors' and the filter's own parameter structs (a key left out keeps
//! its part's or class's value, an unknown key is refused), and [`build_sensing`] checks them
//! and makes the run's [`quadsim_sim::stack::Sensing`].

use quadsim_core::OutOfRange;
use quadsim_estimation::EkfParams;
use quadsim_sensors::{
    BarometerParams, DepthCameraParams, ImuParams, LidarParams, MagnetometerParams,
    PositionSensorParams, SensorSuiteParams,
};
use quadsim_sim::{plant::RaySensor, plant::RaySensorKind, stack::Sensing};
use serde::de::{DeserializeOwned, Error as _};
use serde::{Deserialize, Deserializer, Serialize};

use crate::validation::{Invalid, out_of_range};
use crate::{WorldError, WorldFile};

/// One `[[sensors]]` entry, chosen by `type`: the part's parameters with the keys given on top.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum SensorConfig {
    /// Gyroscope and accelerometer: [`ImuParams::ADIS16448`] under the keys given
    /// (`gyroscope = { noise_density = 1e-4 }` changes that figure alone).
    Imu(ImuEntry),
    /// Motion capture or GNSS: its `class`'s figures under the keys given.
    Position(PositionEntry),
    /// A barometric altimeter: [`BarometerParams::PX4_SITL`] under the keys given.
    Barometer(BarometerParams),
    /// A three-axis magnetometer: [`MagnetometerParams::PX4_SITL`] under the keys given.
    Magnetometer(MagnetometerParams),
    /// A depth camera: [`DepthCameraParams::default`] under the keys given, and a `name`
    /// (default `"depth"`).
    DepthCamera(RayEntry<DepthCameraParams>),
    /// A lidar: [`LidarParams::default`] under the keys given, and a `name` (default `"lidar"`).
    Lidar(RayEntry<LidarParams>),
}

/// `type = "depth_camera"` or `"lidar"`: the sensor's name and parameters. Ray-cast sensors are
/// the world's to render (they see the obstacles): they need no estimator, and the estimator
/// does not fuse them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RayEntry<P> {
    /// The name: the log's topic (`/camera/<name>/…`, `/lidar/<name>`) and the key of Python's
    /// `sim.sensors`.
    pub name: String,
    /// The sensor's parameters.
    #[serde(flatten)]
    pub params: P,
}

/// `type = "imu"`: the IMU's parameters and its sample rate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ImuEntry {
    /// Samples per second, Hz (default: the physics rate, which it must divide).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rate_hz: Option<f64>,
    /// The noise of its axes and its seed (mixed with `estimator.seed`).
    #[serde(flatten)]
    pub params: ImuParams,
}

/// `type = "position"`: a class and its parameters. Giving `sigma_horizontal_m` alone scales the
/// vertical σ with it (the class's ratio).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PositionEntry {
    /// Whose figures the keys left out keep.
    pub class: PositionClass,
    /// The sensor's parameters.
    #[serde(flatten)]
    pub params: PositionSensorParams,
}

/// `sensors.position.class`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PositionClass {
    /// [`PositionSensorParams::MOCAP`]: σ 1 mm, 120 Hz, 10 ms, with attitude.
    #[default]
    Mocap,
    /// [`PositionSensorParams::RTK_GNSS`]: σ 2 cm / 4 cm, velocity, 10 Hz, 100 ms.
    RtkGnss,
    /// [`PositionSensorParams::GNSS`]: σ 1.5 m / 3 m, velocity, 5 Hz, 200 ms.
    Gnss,
}

impl PositionClass {
    /// The class's figures.
    pub fn params(self) -> PositionSensorParams {
        match self {
            Self::Mocap => PositionSensorParams::MOCAP,
            Self::RtkGnss => PositionSensorParams::RTK_GNSS,
            Self::Gnss => PositionSensorParams::GNSS,
        }
    }
}

/// `[estimator]`: the filter's parameters (every key optional) and its `type`.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct EstimatorConfig {
    /// `"ekf"` (the only estimator a world file can name; the default).
    #[serde(rename = "type")]
    pub kind: EstimatorKind,
    /// The EKF's parameters; its `seed` seeds the run's whole sensing (every sensor's noise,
    /// mixed with each one's own seed, and the filter's initial error).
    #[serde(flatten)]
    pub ekf: EkfParams,
}

/// `estimator.type`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum EstimatorKind {
    /// The error-state EKF.
    #[default]
    Ekf,
}

/// `T` read from `table`, each key left out keeping `base`'s value (nested tables too).
fn over<T: Serialize + DeserializeOwned>(base: &T, table: toml::Table) -> Result<T, String> {
    let mut merged = toml::Table::try_from(base).map_err(|e| e.to_string())?;
    merge(&mut merged, table);
    T::deserialize(toml::Value::Table(merged)).map_err(|e| e.message().to_string())
}

fn merge(into: &mut toml::Table, from: toml::Table) {
    for (key, value) in from {
        match (into.get_mut(&key), value) {
            (Some(toml::Value::Table(a)), toml::Value::Table(b)) => merge(a, b),
            (_, value) => {
                into.insert(key, value);
            }
        }
    }
}

/// `key` taken out of `table`, read as `T`.
fn take<T: DeserializeOwned>(table: &mut toml::Table, key: &str) -> Result<Option<T>, String> {
    table
        .remove(key)
        .map(|v| T::deserialize(v).map_err(|e| format!("{key}: {}", e.message())))
        .transpose()
}

impl<'de> Deserialize<'de> for SensorConfig {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        const TYPES: &[&str] = &[
            "imu",
            "position",
            "barometer",
            "magnetometer",
            "depth_camera",
            "lidar",
        ];
        let mut table = toml::Table::deserialize(d)?;
        let kind: String = take(&mut table, "type")
            .map_err(D::Error::custom)?
            .ok_or_else(|| D::Error::missing_field("type"))?;
        let entry = match kind.as_str() {
            "imu" => take(&mut table, "rate_hz").and_then(|rate_hz| {
                let params = over(&ImuParams::ADIS16448, table)?;
                Ok(Self::Imu(ImuEntry { rate_hz, params }))
            }),
            "position" => position_entry(table).map(Self::Position),
            "barometer" => over(&BarometerParams::PX4_SITL, table).map(Self::Barometer),
            "magnetometer" => over(&MagnetometerParams::PX4_SITL, table).map(Self::Magnetometer),
            "depth_camera" => take(&mut table, "name").and_then(|name: Option<String>| {
                let params = over(&DepthCameraParams::default(), table)?;
                let name = name.unwrap_or_else(|| "depth".into());
                Ok(Self::DepthCamera(RayEntry { name, params }))
            }),
            "lidar" => take(&mut table, "name").and_then(|name: Option<String>| {
                let params = over(&LidarParams::default(), table)?;
                let name = name.unwrap_or_else(|| "lidar".into());
                Ok(Self::Lidar(RayEntry { name, params }))
            }),
            other => return Err(D::Error::unknown_variant(other, TYPES)),
        };
        entry.map_err(D::Error::custom)
    }
}

/// A position entry: its class's figures under the keys given, the vertical σ scaled with a
/// horizontal one given alone.
fn position_entry(mut table: toml::Table) -> Result<PositionEntry, String> {
    let class: PositionClass = take(&mut table, "class")?.unwrap_or_default();
    let base = class.params();
    if let Some(h) = table.remove("sigma_m") {
        // The key's name in files written before it was `sigma_horizontal_m`.
        if table.contains_key("sigma_horizontal_m") {
            return Err("give one of `sigma_horizontal_m` and `sigma_m` (the same key)".into());
        }
        table.insert("sigma_horizontal_m".into(), h);
    }
    if let Some(h) = table.get("sigma_horizontal_m").cloned()
        && !table.contains_key("sigma_vertical_m")
    {
        let h: f64 = f64::deserialize(h).map_err(|e| e.message().to_string())?;
        let ratio = base.sigma_vertical_m / base.sigma_horizontal_m;
        table.insert("sigma_vertical_m".into(), toml::Value::Float(h * ratio));
    }
    let params = over(&base, table)?;
    Ok(PositionEntry { class, params })
}

impl<'de> Deserialize<'de> for EstimatorConfig {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut table = toml::Table::deserialize(d)?;
        let kind = take(&mut table, "type")
            .map_err(D::Error::custom)?
            .unwrap_or_default();
        let ekf = EkfParams::deserialize(toml::Value::Table(table))
            .map_err(|e| D::Error::custom(e.message()))?;
        Ok(Self { kind, ekf })
    }
}

impl SensorConfig {
    /// The estimator's sensors: their slot and name (`None` for a ray-cast sensor).
    fn kind(&self) -> Option<(usize, &'static str)> {
        match self {
            Self::Imu(_) => Some((0, "imu")),
            Self::Position(_) => Some((1, "position sensor")),
            Self::Barometer(_) => Some((2, "barometer")),
            Self::Magnetometer(_) => Some((3, "magnetometer")),
            Self::DepthCamera(_) | Self::Lidar(_) => None,
        }
    }

    /// The entry as a ray-cast sensor of the environment (`None` for the estimator's sensors).
    pub fn ray_sensor(&self) -> Option<RaySensor> {
        let (name, kind) = match self {
            Self::DepthCamera(e) => (&e.name, RaySensorKind::DepthCamera(e.params)),
            Self::Lidar(e) => (&e.name, RaySensorKind::Lidar(e.params)),
            _ => return None,
        };
        Some(RaySensor {
            name: name.clone(),
            kind,
        })
    }
}

/// The sensing of `file` (`None` without `[[sensors]]`), checked; errors name the entry and key.
pub(crate) fn build_sensing(
    file: &WorldFile,
    invalid: &Invalid,
) -> Result<Option<Sensing>, WorldError> {
    if file.sensors.iter().all(|s| s.kind().is_none()) {
        if file.estimator.is_some() {
            return Err(invalid(
                "estimator",
                "[estimator]".into(),
                "an estimator needs sensors: add [[sensors]] entries (an imu at least; depth \
                 cameras and lidars are not fused)",
            ));
        }
        return Ok(None);
    }
    let mut suite = SensorSuiteParams::default();
    let mut seen = [None::<usize>; 4];
    for (i, s) in file.sensors.iter().enumerate() {
        let Some((kind, name)) = s.kind() else {
            continue;
        };
        if let Some(first) = seen[kind] {
            return Err(invalid(
                &format!("sensors[{i}].type"),
                format!("{name:?}"),
                &format!("a second {name} (the first is sensors[{first}]); allowed: one of each"),
            ));
        }
        seen[kind] = Some(i);
        s.apply(file.run.physics_rate_hz, &mut suite)
            .map_err(|e| out_of_range(invalid, &format!("sensors[{i}]"), e))?;
    }
    if seen[0].is_none() {
        return Err(invalid(
            "sensors",
            format!("{} entries", file.sensors.len()),
            "the estimator integrates an IMU: add a [[sensors]] entry with type = \"imu\"",
        ));
    }
    let est = file.estimator.clone().unwrap_or_default();
    est.ekf
        .validate()
        .map_err(|e| out_of_range(invalid, "estimator", e))?;
    suite.seed = est.ekf.seed;
    let range_noise_std_m = file.range_finder.as_ref().map_or(0.0, |r| r.noise_std_m);
    Ok(Some(Sensing {
        sensors: suite,
        ekf: est.ekf,
        range_noise_std_m,
    }))
}

impl SensorConfig {
    /// Checks the entry and puts it into `suite`; errors name its keys.
    fn apply(&self, physics_rate_hz: f64, suite: &mut SensorSuiteParams) -> Result<(), OutOfRange> {
        match self {
            Self::Imu(ImuEntry { rate_hz, params }) => {
                params.validate()?;
                suite.imu = *params;
                if let Some(rate) = rate_hz {
                    suite.imu_divider = imu_divider(*rate, physics_rate_hz)?;
                }
            }
            Self::Position(PositionEntry { class, params }) => {
                params.validate()?;
                check_class(*class, params)?;
                suite.position = Some(*params);
            }
            Self::Barometer(b) => {
                b.validate()?;
                suite.barometer = Some(*b);
            }
            Self::Magnetometer(m) => {
                m.validate()?;
                suite.magnetometer = Some(*m);
            }
            Self::DepthCamera(_) | Self::Lidar(_) => {}
        }
        Ok(())
    }
}

/// The depth cameras and lidars of `file`'s `[[sensors]]`, checked; errors name the entry and
/// key.
pub(crate) fn build_ray_sensors(
    file: &WorldFile,
    invalid: &Invalid,
) -> Result<Vec<RaySensor>, WorldError> {
    let mut sensors: Vec<RaySensor> = Vec::new();
    for (i, entry) in file.sensors.iter().enumerate() {
        let Some(sensor) = entry.ray_sensor() else {
            continue;
        };
        let checked = match &sensor.kind {
            RaySensorKind::DepthCamera(p) => p.validate(),
            RaySensorKind::Lidar(p) => p.validate(),
        };
        checked.map_err(|e| out_of_range(invalid, &format!("sensors[{i}]"), e))?;
        if sensor.name.is_empty() || sensors.iter().any(|s| s.name == sensor.name) {
            return Err(invalid(
                &format!("sensors[{i}].name"),
                format!("{:?}", sensor.name),
                "a name no other depth camera or lidar of the world has",
            ));
        }
        sensors.push(sensor);
    }
    Ok(sensors)
}

/// What a class cannot report: attitude from GNSS, velocity from motion capture.
fn check_class(class: PositionClass, p: &PositionSensorParams) -> Result<(), OutOfRange> {
    let base = class.params();
    if base.sigma_attitude_rad.is_none()
        && let Some(a) = p.sigma_attitude_rad
    {
        return Err(OutOfRange::new(
            "sigma_attitude_rad",
            a,
            "none: a GNSS class reports no attitude (allowed with class = \"mocap\")",
        ));
    }
    if !base.velocity && (p.velocity || p.sigma_velocity_m_s != 0.0) {
        return Err(OutOfRange::new(
            "sigma_velocity_m_s",
            p.sigma_velocity_m_s,
            "none: motion capture reports no velocity (allowed with a GNSS class)",
        ));
    }
    Ok(())
}

/// Physics steps per IMU sample for `rate_hz`, which must divide the physics rate.
fn imu_divider(rate_hz: f64, physics_rate_hz: f64) -> Result<u64, OutOfRange> {
    quadsim_core::PeriodSteps::of(rate_hz, 1.0 / physics_rate_hz)
        .exact()
        .filter(|d| (1..=1000).contains(d))
        .ok_or_else(|| {
            OutOfRange::new(
                "rate_hz",
                rate_hz,
                format!(
                    "a rate that divides run.physics_rate_hz = {physics_rate_hz}, at most 1000 \
                     physics steps per sample"
                ),
            )
        })
}
