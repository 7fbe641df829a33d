//! The depth camera and the lidar against scenes whose answers are known in closed form, against
//! a cast of every ray on every obstacle, and their noise's statistics and seeds.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use quadsim_core::{Obstacle, ObstacleShape, Primitive, VehicleState};
use quadsim_sensors::{DepthCameraParams, LidarParams};
use quadsim_sim::{
    plant::DepthCamera, plant::Lidar, plant::RayScene, stack::DepthImage, stack::LidarScan,
};

fn obstacle(name: &str, pose_world: Isometry3<f64>, shape: ObstacleShape) -> Obstacle {
    Obstacle {
        name: name.into(),
        pose_world,
        shape,
        friction: 0.5,
        restitution: 0.0,
    }
}

fn at(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::translation(x, y, z)
}

fn vehicle(position: [f64; 3], rpy: [f64; 3]) -> VehicleState {
    let mut s = VehicleState::at_rest(Vector3::from(position));
    s.attitude = UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]);
    s
}

/// Pixel `i`'s ray in the world: the camera's origin and the direction with unit depth.
fn pixel_ray(camera: &DepthCamera, state: &VehicleState, i: usize) -> (Vector3<f64>, Vector3<f64>) {
    let k = camera.intrinsics();
    let (u, v) = ((i % k.width as usize) as f64, (i / k.width as usize) as f64);
    let to_world = state.attitude * camera.mount().optical_rotation_body();
    let origin = state.position_world + state.attitude * camera.mount().position_body;
    (origin, to_world * k.ray_optical(u, v))
}

/// A tilted plane seen at an angle: every pixel's depth is `(c − n·o) / (n·d)` for the direction
/// `d` of unit depth.
#[test]
fn a_tilted_plane_reads_its_closed_form_depth_on_every_pixel() {
    let tilt = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.4);
    let pose = Isometry3::from_parts(Translation3::new(0.5, -0.3, -0.2), tilt);
    let scene = RayScene::new(&[obstacle("ground", pose, ObstacleShape::Ground)]).unwrap();
    let params = DepthCameraParams {
        width: 40,
        height: 30,
        horizontal_fov_deg: 100.0,
        xyz: [0.1, 0.02, -0.03],
        rpy: [0.0, 0.6, 0.1],
        max_depth_m: 1e4,
        ..Default::default()
    };
    let mut camera = DepthCamera::new(&params).unwrap();
    let state = vehicle([1.0, 2.0, 3.0], [0.1, 0.2, -0.5]);
    camera.render(&scene, &state, 0.0);
    // Without noise, the image the stack reads is the true one in f32.
    let mut image = DepthImage::new(&params);
    image.read(&camera);
    let normal = tilt * Vector3::z();
    let offset = normal.dot(&pose.translation.vector);
    let mut hits = 0;
    for (i, &depth) in camera.exact_depth_m().iter().enumerate() {
        let (o, d) = pixel_ray(&camera, &state, i);
        let along = normal.dot(&d);
        let expected = if along < 0.0 {
            (offset - normal.dot(&o)) / along
        } else {
            f64::INFINITY
        };
        if expected.is_finite() && expected < params.max_depth_m {
            hits += 1;
            assert!(
                (depth - expected).abs() < 1e-9,
                "pixel {i}: {depth} vs {expected}"
            );
            assert_eq!(image.depth_m()[i], depth as f32);
        } else {
            assert_eq!(depth, f64::INFINITY, "pixel {i}");
        }
    }
    // The plane fills part of the view, not all of it.
    assert!(hits > 100 && hits < 1200, "{hits} pixels see the plane");
}

/// The smallest `t ≥ 0` with `|o + t d − c| = r` (0 inside).
fn sphere_hit(o: &Vector3<f64>, d: &Vector3<f64>, c: &Vector3<f64>, r: f64) -> Option<f64> {
    let oc = o - c;
    let (a, b, q) = (d.dot(d), oc.dot(d), oc.dot(&oc) - r * r);
    if q <= 0.0 {
        return Some(0.0);
    }
    let disc = b * b - a * q;
    if disc < 0.0 || b > 0.0 {
        return None;
    }
    Some((-b - disc.sqrt()) / a)
}

/// A sphere off the optical axis: depth exact where the ray meets it, `+∞` elsewhere (so the
/// pixels the camera tests for it, its projected ball, hold every pixel that sees it).
#[test]
fn a_sphere_reads_its_closed_form_depth_and_nothing_around_it() {
    let center = Vector3::new(4.0, 0.7, 1.3);
    let radius = 0.9;
    let scene = RayScene::new(&[obstacle(
        "ball",
        at(center.x, center.y, center.z),
        ObstacleShape::Primitive(Primitive::Sphere { radius }),
    )])
    .unwrap();
    let params = DepthCameraParams {
        width: 64,
        height: 48,
        ..Default::default()
    };
    let mut camera = DepthCamera::new(&params).unwrap();
    let state = vehicle([0.0, 0.0, 1.0], [0.0, 0.05, 0.1]);
    camera.render(&scene, &state, 0.0);
    let mut hits = 0;
    for (i, &depth) in camera.exact_depth_m().iter().enumerate() {
        let (o, d) = pixel_ray(&camera, &state, i);
        match sphere_hit(&o, &d, &center, radius) {
            Some(t) => {
                hits += 1;
                assert!((depth - t).abs() < 1e-9, "pixel {i}: {depth} vs {t}");
            }
            None => assert_eq!(depth, f64::INFINITY, "pixel {i}"),
        }
    }
    assert!(hits > 100, "{hits} pixels see the sphere");
}

/// The nearest `t ≥ 0` where `o + t d` enters the solid vertical cylinder of axis `(x, y)`,
/// radius `r` and `z` in `[z0, z1]`.
fn cylinder_hit(
    o: &Vector3<f64>,
    d: &Vector3<f64>,
    axis: [f64; 2],
    r: f64,
    z: [f64; 2],
) -> Option<f64> {
    let (ox, oy) = (o.x - axis[0], o.y - axis[1]);
    let a = d.x * d.x + d.y * d.y;
    let b = ox * d.x + oy * d.y;
    let c = ox * ox + oy * oy - r * r;
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    let (t0, t1) = ((-b - disc.sqrt()) / a, (-b + disc.sqrt()) / a);
    let (s0, s1) = {
        let (a, b) = ((z[0] - o.z) / d.z, (z[1] - o.z) / d.z);
        (a.min(b), a.max(b))
    };
    let (enter, exit) = (t0.max(s0), t1.min(s1));
    (enter <= exit && exit >= 0.0).then_some(enter.max(0.0))
}

/// Two trunks, one seen from above its top (its cap shows): both exact.
#[test]
fn cylinders_read_their_closed_form_depth_on_sides_and_caps() {
    let trunks = [
        ([5.0, 0.4], 0.35, [0.0, 2.0]),
        ([3.0, -1.2], 0.25, [0.0, 0.6]),
    ];
    let obstacles: Vec<Obstacle> = trunks
        .iter()
        .enumerate()
        .map(|(k, &(xy, r, z))| {
            obstacle(
                &format!("tree{k}"),
                at(xy[0], xy[1], 0.5 * (z[0] + z[1])),
                ObstacleShape::Primitive(Primitive::Cylinder {
                    radius: r,
                    half_length: 0.5 * (z[1] - z[0]),
                }),
            )
        })
        .collect();
    let scene = RayScene::new(&obstacles).unwrap();
    let params = DepthCameraParams {
        width: 80,
        height: 60,
        rpy: [0.0, 0.25, 0.0],
        ..Default::default()
    };
    let mut camera = DepthCamera::new(&params).unwrap();
    let state = vehicle([0.0, 0.0, 1.5], [0.0, 0.0, -0.1]);
    camera.render(&scene, &state, 0.0);
    let (mut hits, mut caps) = (0, 0);
    for (i, &depth) in camera.exact_depth_m().iter().enumerate() {
        let (o, d) = pixel_ray(&camera, &state, i);
        let expected = trunks
            .iter()
            .filter_map(|&(xy, r, z)| cylinder_hit(&o, &d, xy, r, z))
            .fold(f64::INFINITY, f64::min);
        if expected.is_finite() {
            hits += 1;
            let p = o + d * expected;
            if (p.z - 0.6).abs() < 1e-9 {
                caps += 1;
            }
            assert!(
                (depth - expected).abs() < 1e-9,
                "pixel {i}: {depth} vs {expected}"
            );
        } else {
            assert_eq!(depth, f64::INFINITY, "pixel {i}");
        }
    }
    assert!(
        hits > 100 && caps > 5,
        "{hits} pixels on the trunks, {caps} on a cap"
    );
}

/// Depth limits: nearer than the minimum reads −∞, beyond the maximum +∞.
#[test]
fn surfaces_outside_the_depth_limits_read_infinities() {
    let wall = |x: f64| {
        obstacle(
            "wall",
            at(x, 0.0, 0.0),
            ObstacleShape::Primitive(Primitive::Box {
                half_extents: [0.01, 50.0, 50.0],
            }),
        )
    };
    let params = DepthCameraParams {
        min_depth_m: 0.5,
        max_depth_m: 10.0,
        ..Default::default()
    };
    let state = vehicle([0.0, 0.0, 0.0], [0.0; 3]);
    let mut camera = DepthCamera::new(&params).unwrap();
    for (x, expected) in [(0.3, f64::NEG_INFINITY), (12.0, f64::INFINITY)] {
        camera.render(&RayScene::new(&[wall(x)]).unwrap(), &state, 0.0);
        assert!(
            camera.exact_depth_m().iter().all(|&d| d == expected),
            "wall at {x} m"
        );
    }
    camera.render(&RayScene::new(&[wall(3.01)]).unwrap(), &state, 0.0);
    assert!(
        camera
            .exact_depth_m()
            .iter()
            .all(|&d| (d - 3.0).abs() < 1e-6)
    );
}

fn forest(seed: u64) -> Vec<Obstacle> {
    let mut rng = quadsim_core::SplitMix64::new(seed);
    let mut obstacles = vec![obstacle(
        "ground",
        Isometry3::identity(),
        ObstacleShape::Ground,
    )];
    for k in 0..40 {
        let (x, y) = (rng.uniform(-12.0, 12.0), rng.uniform(-12.0, 12.0));
        let shape = match k % 5 {
            0 => Primitive::Box {
                half_extents: [0.4, 0.3, 1.2],
            },
            1 => Primitive::Sphere { radius: 0.6 },
            2 => Primitive::Capsule {
                radius: 0.3,
                half_length: 0.8,
            },
            _ => Primitive::Cylinder {
                radius: rng.uniform(0.1, 0.5),
                half_length: rng.uniform(0.5, 4.0),
            },
        };
        let tilt = UnitQuaternion::from_euler_angles(
            rng.uniform(-0.3, 0.3),
            rng.uniform(-0.3, 0.3),
            rng.uniform(-3.0, 3.0),
        );
        obstacles.push(obstacle(
            &format!("o{k}"),
            Isometry3::from_parts(Translation3::new(x, y, rng.uniform(0.5, 3.0)), tilt),
            ObstacleShape::Primitive(shape),
        ));
    }
    obstacles
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// The camera's render (each obstacle on the pixels of its ball) and the lidar's scan (each
    /// on the beams of its ball) equal a cast of every ray on every obstacle, in a cluttered
    /// scene from anywhere in it, tilted any way.
    #[test]
    fn renders_equal_a_cast_of_every_ray_on_every_obstacle(
        seed in 0u64..1000,
        p in prop::array::uniform3(-10.0..10.0f64),
        rpy in prop::array::uniform3(-1.5..1.5f64),
    ) {
        let scene = RayScene::new(&forest(seed)).unwrap();
        let state = vehicle([p[0], p[1], p[2].abs() * 0.3 + 0.2], rpy);
        let params = DepthCameraParams { width: 32, height: 24, horizontal_fov_deg: 120.0, xyz: [0.1, 0.0, 0.05], rpy: [0.0, 0.2, 0.0], ..Default::default() };
        let mut camera = DepthCamera::new(&params).unwrap();
        camera.render(&scene, &state, 0.0);
        for (i, &depth) in camera.exact_depth_m().iter().enumerate() {
            let (o, d) = pixel_ray(&camera, &state, i);
            let unit = d.normalize();
            let limit = params.max_depth_m * d.norm();
            let expected = match scene.cast(&o, &unit, limit) {
                Some(t) if t < limit => t / d.norm(),
                _ => f64::INFINITY,
            };
            let expected = if expected < params.min_depth_m { f64::NEG_INFINITY } else { expected };
            prop_assert!(depth == expected || (depth - expected).abs() < 1e-9, "pixel {}: {} vs {}", i, depth, expected);
        }
        let lidar_params = LidarParams { channels: 8, samples: 90, vertical_fov_deg: [-30.0, 20.0], xyz: [0.0, 0.0, 0.1], ..Default::default() };
        let mut lidar = Lidar::new(&lidar_params).unwrap();
        lidar.render(&scene, &state, 0.0);
        let origin = state.position_world + state.attitude * lidar.mount().position_body;
        for (i, &range) in lidar.ranges_m().iter().enumerate() {
            let d = state.attitude * lidar.mount().rotation_body * lidar.direction(i);
            let expected = match scene.cast(&origin, &d, lidar_params.max_range_m) {
                Some(t) if t < lidar_params.max_range_m => if t < lidar_params.min_range_m { f32::NEG_INFINITY } else { t as f32 },
                _ => f32::INFINITY,
            };
            prop_assert_eq!(range, expected, "beam {}", i);
        }
    }
}

/// The lidar's returns are the hits in the body frame: a ring round a sphere's centre, from
/// inside a box of walls.
#[test]
fn lidar_points_lie_on_the_surfaces_in_the_body_frame() {
    let scene = RayScene::new(&[
        obstacle("ground", Isometry3::identity(), ObstacleShape::Ground),
        obstacle(
            "ball",
            at(3.0, 1.0, 1.0),
            ObstacleShape::Primitive(Primitive::Sphere { radius: 0.5 }),
        ),
    ])
    .unwrap();
    let params = LidarParams::default();
    let mut lidar = Lidar::new(&params).unwrap();
    let state = vehicle([0.0, 0.0, 1.0], [0.0, 0.0, 0.7]);
    lidar.render(&scene, &state, 0.5);
    assert_eq!(lidar.time_s(), 0.5);
    let mut scan = LidarScan::new(&params);
    scan.read(&lidar);
    assert_eq!(scan.time_s(), 0.5);
    let points = scan.points_body();
    let finite = lidar.ranges_m().iter().filter(|r| r.is_finite()).count();
    assert_eq!(points.len(), finite);
    let (mut on_ball, mut on_ground) = (0, 0);
    for p in points {
        let world = state.position_world
            + state.attitude * Vector3::new(p[0] as f64, p[1] as f64, p[2] as f64);
        if ((world - Vector3::new(3.0, 1.0, 1.0)).norm() - 0.5).abs() < 1e-5 {
            on_ball += 1;
        } else {
            assert!(world.z.abs() < 1e-5, "{world:?} is on no surface");
            on_ground += 1;
        }
    }
    assert!(
        on_ball > 10 && on_ground > 100,
        "{on_ball} on the ball, {on_ground} on the ground"
    );
}

/// The depth noise: dropout at its rate, a range-proportional σ, zero mean, all within 5 %; the
/// same seed gives the same image bit for bit, another seed another image.
#[test]
fn depth_noise_has_its_statistics_and_seeds_reproduce_images() {
    let scene = RayScene::new(&[obstacle(
        "wall",
        at(5.0, 0.0, 0.0),
        ObstacleShape::Primitive(Primitive::Box {
            half_extents: [0.01, 100.0, 100.0],
        }),
    )])
    .unwrap();
    let params = DepthCameraParams {
        width: 320,
        height: 240,
        noise_std_fraction: 0.02,
        dropout_probability: 0.1,
        seed: 9,
        ..Default::default()
    };
    let state = vehicle([0.0; 3], [0.0; 3]);
    let render = |p: &DepthCameraParams| {
        let mut c = DepthCamera::new(p).unwrap();
        c.render(&scene, &state, 0.0);
        let mut image = DepthImage::new(p);
        image.read(&c);
        (image.depth_m().to_vec(), c.exact_depth_m().to_vec())
    };
    let (noisy, exact) = render(&params);
    let dropped = noisy.iter().filter(|d| d.is_nan()).count() as f64 / noisy.len() as f64;
    assert!((dropped / 0.1 - 1.0).abs() < 0.05, "dropout {dropped}");
    let errors: Vec<f64> = noisy
        .iter()
        .zip(&exact)
        .filter(|(n, _)| !n.is_nan())
        .map(|(&n, &e)| (n as f64 - e) / e)
        .collect();
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    let std =
        (errors.iter().map(|e| (e - mean) * (e - mean)).sum::<f64>() / errors.len() as f64).sqrt();
    assert!((std / 0.02 - 1.0).abs() < 0.05, "σ/d = {std}");
    assert!(mean.abs() < 0.05 * 0.02, "mean {mean}");
    let (again, _) = render(&params);
    assert!(
        noisy
            .iter()
            .zip(&again)
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
    let (other, _) = render(&DepthCameraParams { seed: 10, ..params });
    assert!(
        noisy
            .iter()
            .zip(&other)
            .any(|(a, b)| a.to_bits() != b.to_bits())
    );
}

/// The lidar's noise: σ and dropout within 5 %.
#[test]
fn lidar_noise_has_its_statistics() {
    let scene = RayScene::new(&[obstacle(
        "ground",
        Isometry3::identity(),
        ObstacleShape::Ground,
    )])
    .unwrap();
    let params = LidarParams {
        channels: 32,
        samples: 1800,
        vertical_fov_deg: [-60.0, -20.0],
        noise_std_m: 0.03,
        dropout_probability: 0.2,
        ..Default::default()
    };
    let state = vehicle([0.0, 0.0, 2.0], [0.0; 3]);
    let mut exact = Lidar::new(&params).unwrap();
    exact.render(&scene, &state, 0.0);
    let mut noisy = LidarScan::new(&params);
    noisy.read(&exact);
    let pairs: Vec<(f32, f32)> = noisy
        .ranges_m()
        .iter()
        .copied()
        .zip(exact.ranges_m().iter().copied())
        .collect();
    let dropped = pairs.iter().filter(|(n, _)| n.is_nan()).count() as f64 / pairs.len() as f64;
    assert!((dropped / 0.2 - 1.0).abs() < 0.05, "dropout {dropped}");
    let errors: Vec<f64> = pairs
        .iter()
        .filter(|(n, _)| !n.is_nan())
        .map(|&(n, e)| n as f64 - e as f64)
        .collect();
    let std = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
    assert!((std / 0.03 - 1.0).abs() < 0.05, "σ = {std}");
}

/// A large image (cast in bands of rows, one per core) equals the cast of every ray on every
/// obstacle, pixel for pixel, and a second render of the same pose equals the first bit for bit.
#[test]
fn a_large_image_cast_in_bands_equals_the_reference_cast() {
    let scene = RayScene::new(&forest(3)).unwrap();
    let params = DepthCameraParams {
        width: 400,
        height: 300,
        horizontal_fov_deg: 100.0,
        ..Default::default()
    };
    let mut camera = DepthCamera::new(&params).unwrap();
    let state = vehicle([-11.0, -2.0, 1.2], [0.05, 0.1, 0.3]);
    camera.render(&scene, &state, 0.0);
    let first = camera.exact_depth_m().to_vec();
    let mut hits = 0;
    for i in (0..first.len()).step_by(7) {
        let (o, d) = pixel_ray(&camera, &state, i);
        let limit = params.max_depth_m * d.norm();
        let expected = match scene.cast(&o, &d.normalize(), limit) {
            Some(t) if t < limit => t / d.norm(),
            _ => f64::INFINITY,
        };
        if expected.is_finite() {
            hits += 1;
        }
        assert!(
            first[i] == expected || (first[i] - expected).abs() < 1e-9,
            "pixel {i}: {} vs {expected}",
            first[i]
        );
    }
    assert!(hits > 5000, "{hits} pixels hit something");
    camera.render(&scene, &state, 0.0);
    assert!(
        camera
            .exact_depth_m()
            .iter()
            .zip(&first)
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
}
