//! [`ImageLayout`]: the depth image and the lidar scan an environment's observation may carry
//! beside its state, and how they are written into a batch.

use quadsim_sim::{Simulation, plant::RaySensorKind};
use quadsim_world::Scenario;

/// One ray-cast sensor in an observation: its name, its shape (rows × columns: a camera's height
/// and width, a lidar's channels and samples) and its longest reading, m.
#[derive(Debug, Clone, PartialEq)]
pub struct ImageSensor {
    /// The sensor's name in the world.
    pub name: String,
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub columns: usize,
    /// Readings are clipped to `[0, max_m]`.
    pub max_m: f64,
}

impl ImageSensor {
    /// Numbers in one image.
    pub fn len(&self) -> usize {
        self.rows * self.columns
    }

    /// Whether it holds none (never: a sensor has a pixel).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The world's first depth camera and first lidar, as an observation shows them: `float32`,
/// clipped to `[0, max]` so that a bounded space holds them — beyond the range (`+∞`) and
/// dropped (NaN) read the maximum, too near (`−∞`) reads 0.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ImageLayout {
    /// The depth camera (rows: its height; columns: its width).
    pub depth: Option<ImageSensor>,
    /// The lidar (rows: channels; columns: samples), its ranges.
    pub lidar: Option<ImageSensor>,
}

impl ImageLayout {
    /// The layout of `scenario`'s sensors.
    pub fn of(scenario: &Scenario) -> Self {
        let mut layout = Self::default();
        for sensor in &scenario.config().plant.ray_sensors {
            match &sensor.kind {
                RaySensorKind::DepthCamera(p) if layout.depth.is_none() => {
                    layout.depth = Some(ImageSensor {
                        name: sensor.name.clone(),
                        rows: p.height as usize,
                        columns: p.width as usize,
                        max_m: p.max_depth_m,
                    });
                }
                RaySensorKind::Lidar(p) if layout.lidar.is_none() => {
                    layout.lidar = Some(ImageSensor {
                        name: sensor.name.clone(),
                        rows: p.channels as usize,
                        columns: p.samples as usize,
                        max_m: p.max_range_m,
                    });
                }
                _ => {}
            }
        }
        layout
    }

    /// Numbers in a depth image (0 without a camera).
    pub fn depth_len(&self) -> usize {
        self.depth.as_ref().map_or(0, ImageSensor::len)
    }

    /// Numbers in a lidar scan (0 without a lidar).
    pub fn lidar_len(&self) -> usize {
        self.lidar.as_ref().map_or(0, ImageSensor::len)
    }

    /// `sim`'s latest depth image into `depth` and lidar scan into `lidar` (each of its length;
    /// an empty slice skips it), clipped.
    pub fn write(&self, sim: &Simulation, depth: &mut [f32], lidar: &mut [f32]) {
        if let Some(d) = &self.depth
            && !depth.is_empty()
            && let Some(image) = sim.depth_image(&d.name)
        {
            clip_into(image.depth_m(), d.max_m as f32, depth);
        }
        if let Some(l) = &self.lidar
            && !lidar.is_empty()
            && let Some(scan) = sim.lidar_scan(&l.name)
        {
            clip_into(scan.ranges_m(), l.max_m as f32, lidar);
        }
    }
}

fn clip_into(readings: &[f32], max: f32, out: &mut [f32]) {
    for (o, &r) in out.iter_mut().zip(readings) {
        *o = if r.is_nan() { max } else { r.clamp(0.0, max) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn infinities_and_dropouts_are_clipped_into_the_range() {
        let mut out = [0.0f32; 5];
        clip_into(
            &[1.5, f32::INFINITY, f32::NEG_INFINITY, f32::NAN, 25.0],
            20.0,
            &mut out,
        );
        assert_eq!(out, [1.5, 20.0, 0.0, 20.0, 20.0]);
    }
}
