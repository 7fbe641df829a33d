//! The ray-cast sensors' cost: one 64 × 48 depth image (`worlds/forest_depth.toml`'s camera, with
//! its noise and without, and at 320 × 240, cast in bands of rows) and one 16 × 360 lidar scan
//! (`worlds/forest_vision.toml`'s) among the forest's 61 obstacles, from
//! the poses the vehicle flies through, against the same images cast ray by ray on every obstacle
//! (`RayScene::cast`: the reference the renders are tested against).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use quadsim::core::VehicleState;
use quadsim::sim::{
    StepStatus, plant::DepthCamera, plant::Lidar, plant::RayScene, plant::RaySensorKind,
    stack::DepthImage, stack::LidarScan,
};
use quadsim::world::Scenario;

fn path(name: &str) -> String {
    format!("{}/worlds/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// The world, its scene and the states of a flight through it, one every 1/30 s.
fn flown(world: &str) -> (Scenario, RayScene, Vec<VehicleState>) {
    let scenario = Scenario::load(path(world)).expect("the world loads");
    let scene =
        RayScene::new(&scenario.config().plant.environment.obstacles).expect("the scene builds");
    let mut sim = scenario
        .builder()
        .backend(quadsim::sim::BackendKind::Model)
        .build()
        .expect("the world builds");
    let mut states = Vec::new();
    let mut step = 0u64;
    while sim.step() == StepStatus::Running {
        if step.is_multiple_of(33) {
            states.push(*sim.state());
        }
        step += 1;
    }
    (scenario, scene, states)
}

fn ray_sensors(c: &mut Criterion) {
    let mut group = c.benchmark_group("ray_sensors/forest");
    depth_cameras(&mut group);
    lidar(&mut group);
    group.finish();
}

type Group<'a> = criterion::BenchmarkGroup<'a, criterion::measurement::WallTime>;

/// forest_depth's camera: its true image with the stack's read (noise) and without, at
/// 320 × 240, and cast ray by ray.
fn depth_cameras(group: &mut Group) {
    let (scenario, scene, states) = flown("forest_depth.toml");
    let RaySensorKind::DepthCamera(params) = scenario.config().plant.ray_sensors[0].kind else {
        panic!("forest_depth's first sensor is its camera");
    };
    let mut camera = DepthCamera::new(&params).expect("the camera builds");
    let mut image = DepthImage::new(&params);
    let mut k = 0;
    group.bench_function("depth_64x48", |b| {
        b.iter(|| {
            k = (k + 1) % states.len();
            camera.render(&scene, &states[k], 0.0);
            image.read(&camera);
            black_box(image.depth_m()[0])
        })
    });
    // The plant's true image alone (the stack's read, with its noise, left out).
    group.bench_function("depth_64x48_without_noise", |b| {
        b.iter(|| {
            k = (k + 1) % states.len();
            camera.render(&scene, &states[k], 0.0);
            black_box(camera.exact_depth_m()[0])
        })
    });
    // A 320 × 240 image: cast in bands of rows, one per core.
    let mut large = DepthCamera::new(&quadsim::sensors::DepthCameraParams {
        width: 320,
        height: 240,
        ..params
    })
    .expect("the camera builds");
    group.bench_function("depth_320x240_in_bands", |b| {
        b.iter(|| {
            k = (k + 1) % states.len();
            large.render(&scene, &states[k], 0.0);
            black_box(large.exact_depth_m()[0])
        })
    });
    // The reference: every pixel's ray cast on every obstacle.
    let k_matrix = *camera.intrinsics();
    let mount = *camera.mount();
    let mut image = vec![0.0f64; k_matrix.pixels()];
    group.bench_function("depth_64x48_every_ray_on_every_obstacle", |b| {
        b.iter(|| {
            k = (k + 1) % states.len();
            let s = &states[k];
            let to_world = s.attitude * mount.optical_rotation_body();
            let origin = s.position_world + s.attitude * mount.position_body;
            for (i, px) in image.iter_mut().enumerate() {
                let (u, v) = ((i % 64) as f64, (i / 64) as f64);
                let d = to_world * k_matrix.ray_optical(u, v);
                let n = d.norm();
                *px = scene
                    .cast(&origin, &(d / n), params.max_depth_m * n)
                    .map_or(f64::INFINITY, |t| t / n);
            }
            black_box(image[0])
        })
    });
}

/// forest_vision's lidar.
fn lidar(group: &mut Group) {
    let (scenario, scene, states) = flown("forest_vision.toml");
    let mut k = 0;
    let Some(params) = scenario
        .config()
        .plant
        .ray_sensors
        .iter()
        .find_map(|s| match s.kind {
            RaySensorKind::Lidar(p) => Some(p),
            _ => None,
        })
    else {
        panic!("forest_vision has a lidar");
    };
    let mut lidar = Lidar::new(&params).expect("the lidar builds");
    let mut scan = LidarScan::new(&params);
    group.bench_function("lidar_16x360", |b| {
        b.iter(|| {
            k = (k + 1) % states.len();
            lidar.render(&scene, &states[k], 0.0);
            scan.read(&lidar);
            black_box(scan.ranges_m()[0])
        })
    });
}

criterion_group!(benches, ray_sensors);
criterion_main!(benches);
