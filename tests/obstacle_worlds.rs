//! Obstacle worlds: the example worlds fly to their documented outcomes, collisions are found at
//! the right time with the right name, the clearance certificate holds and fails where it must,
//! range finders read true, and bad obstacle input is refused with file, line and key.
//!
//! Longer than the ~450 lines a source file should be, on purpose: every file under `tests/` is
//! a binary of its own that links all of quadsim and rapier (seconds of CI each), so one concern,
//! the obstacle worlds, stays one binary.

mod common;

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use quadsim::core::{ObstacleShape, Outcome};
use quadsim::log::Recording;
use quadsim::sim::{BackendKind, plant::ObstacleGeometry};
use quadsim::world::Scenario;

fn world(name: &str) -> PathBuf {
    common::repo().join("worlds").join(name)
}

fn load(name: &str) -> Scenario {
    Scenario::load(world(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Flies a scenario, returning the recording and the outcome.
fn fly(s: &Scenario) -> (Recording, Outcome, Vec<quadsim::sim::Contact>) {
    let mut sim = s
        .simulation()
        .unwrap_or_else(|e| panic!("{}: {e}", s.name()));
    let mut rec = Recording::with_capacity(s.config().total_steps() as usize + 1);
    let summary = sim.run(&mut rec).expect("in-memory recording cannot fail");
    (rec, summary.outcome, sim.contacts().to_vec())
}

/// Largest `|e_i(t)| / B_i(t)` over a recording (< 1: the funnel held).
fn worst_funnel_ratio(s: &Scenario, rec: &Recording) -> f64 {
    let funnels = s.funnels().expect("a funnel world");
    rec.position_error_world()
        .zip(&rec.time_s)
        .map(|(e, &t)| {
            (0..3)
                .map(|i| e[i].abs() / funnels[i].value(t))
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

#[test]
fn every_world_in_the_worlds_folder_parses() {
    let mut names = Vec::new();
    for entry in std::fs::read_dir(common::repo().join("worlds")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let s = Scenario::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            s.simulation()
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            names.push(path.file_name().unwrap().to_string_lossy().into_owned());
        }
    }
    for expected in [
        "forest.toml",
        "gates.toml",
        "paper_obstacles.toml",
        "crash.toml",
        "paper_case1.toml",
        "hover.toml",
    ] {
        assert!(names.iter().any(|n| n == expected), "{expected} missing");
    }
}

#[test]
fn crash_ends_in_a_collision_with_the_wall_at_the_analytic_time() {
    let s = load("crash.toml");
    let contact = common::crash_contact();
    for backend in [BackendKind::Rapier, BackendKind::Model] {
        let mut s = s.clone();
        s.set_backend(backend);
        let (_, outcome, _) = fly(&s);
        let Outcome::Collision {
            time_s,
            obstacle,
            point_world,
        } = outcome
        else {
            panic!("{backend}: expected a collision, got {outcome:?}")
        };
        assert_eq!(obstacle, "wall", "{backend}");
        assert!(
            contact.matches(time_s),
            "{backend}: contact at {time_s} s, analytic {contact:?}"
        );
        assert!(
            (point_world[0] - contact.face_x_m).abs() < 2e-3,
            "{backend}: contact point {point_world:?} not on the face {contact:?}"
        );
    }
}

#[test]
fn with_on_collision_continue_contacts_are_recorded_and_the_run_goes_on() {
    let path = world("crash.toml");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("on_collision = \"stop\"", "on_collision = \"continue\"");
    let s = Scenario::parse(&text, &path).unwrap();
    let (rec, outcome, contacts) = fly(&s);
    assert!(
        !matches!(outcome, Outcome::Collision { .. }),
        "continue must not stop: {outcome:?}"
    );
    assert!(rec.time_s.last().unwrap() > &2.0, "the run went on");
    let first = contacts.first().expect("the wall contact is recorded");
    assert_eq!(first.obstacle, "wall");
    let contact = common::crash_contact();
    assert!(contact.matches(first.time_s), "{first:?}, {contact:?}");
    // The wall is physical: the vehicle does not pass through it.
    let max_x = rec
        .position_world
        .iter()
        .map(|p| p.x)
        .fold(f64::MIN, f64::max);
    assert!(
        max_x < 5.0,
        "the vehicle went through the wall: x = {max_x}"
    );
}

#[test]
fn forest_is_certified_and_flies_through_at_least_50_trees_without_contact() {
    let s = load("forest.toml");
    let trees = s
        .obstacles()
        .iter()
        .filter(|o| o.name.starts_with("tree["))
        .count();
    assert!(trees >= 50, "{trees} trees");
    let report = s.clearance(0.01).unwrap();
    assert!(report.certified(), "{:?}", report.first_contact);
    let (rec, outcome, contacts) = fly(&s);
    assert_eq!(outcome, Outcome::Completed);
    assert!(contacts.is_empty());
    assert!(worst_funnel_ratio(&s, &rec) < 1.0);
    // The path does thread the forest: trees on both sides of it along the way.
    let end = rec.position_world.last().unwrap();
    assert!(end.x > 30.0, "reached the far side: {end:?}");
    let beside = |side: f64| {
        s.obstacles().iter().any(|o| {
            let c = o.pose_world.translation.vector;
            o.name.starts_with("tree[")
                && rec.position_world.iter().any(|p| {
                    (p.x - c.x).abs() < 0.5 && side * (c.y - p.y) > 0.0 && (c.y - p.y).abs() < 3.0
                })
        })
    };
    assert!(
        beside(1.0) && beside(-1.0),
        "trees on both sides of the path"
    );
}

#[test]
fn forest_scatter_is_reproducible_from_its_seed() {
    let path = world("forest.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let a = Scenario::parse(&text, &path).unwrap();
    let b = Scenario::parse(&text, &path).unwrap();
    assert_eq!(a.obstacles(), b.obstacles());
    let c = Scenario::parse(&text.replace("seed = 7", "seed = 8"), &path).unwrap();
    assert_ne!(a.obstacles(), c.obstacles());
    // Spacing and keep-clear hold for every tree.
    let trees: Vec<Vector3<f64>> = a
        .obstacles()
        .iter()
        .filter(|o| o.name.starts_with("tree["))
        .map(|o| o.pose_world.translation.vector)
        .collect();
    for (i, p) in trees.iter().enumerate() {
        for q in &trees[i + 1..] {
            assert!((p - q).norm() >= 1.5);
        }
    }
}

#[test]
fn gates_are_flown_through_their_openings() {
    let s = load("gates.toml");
    let report = s.clearance(0.01).unwrap();
    assert!(report.certified(), "{:?}", report.first_contact);
    let (rec, outcome, _) = fly(&s);
    assert_eq!(outcome, Outcome::Completed);
    assert!(worst_funnel_ratio(&s, &rec) < 1.0);
    let gates: Vec<_> = s
        .obstacle_configs()
        .iter()
        .filter_map(|o| match o {
            quadsim::world::ObstacleConfig::Gate(g) => {
                Some((g.name.clone(), g.xyz, g.rpy, g.width, g.height))
            }
            _ => None,
        })
        .collect();
    assert!(gates.len() >= 4);
    let mut heights = Vec::new();
    let mut headings = Vec::new();
    for (name, xyz, rpy, width, height) in gates {
        let pose = nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::new(xyz[0], xyz[1], xyz[2]),
            quadsim::core::euler::quaternion_from_rpy(&Vector3::new(rpy[0], rpy[1], rpy[2])),
        );
        // The vehicle crosses the gate's plane (local x = 0) inside the opening.
        let local: Vec<_> = rec
            .position_world
            .iter()
            .map(|p| pose.inverse_transform_point(&(*p).into()))
            .collect();
        let crossing = local
            .windows(2)
            .find(|w| w[0].x < 0.0 && w[1].x >= 0.0 && w[0].coords.norm() < 3.0)
            .unwrap_or_else(|| panic!("{name}: never crossed"));
        let p = crossing[1];
        assert!(
            p.y.abs() < width / 2.0 - 0.45 && p.z.abs() < height / 2.0 - 0.04,
            "{name}: crossed at local ({:.2}, {:.2}), opening {width} × {height}",
            p.y,
            p.z
        );
        heights.push(xyz[2]);
        headings.push(rpy[2]);
    }
    heights.sort_by(f64::total_cmp);
    headings.sort_by(f64::total_cmp);
    heights.dedup();
    headings.dedup();
    assert!(heights.len() >= 3 && headings.len() >= 4);
}

#[test]
fn paper_obstacles_is_certified_and_its_run_never_collides() {
    let s = load("paper_obstacles.toml");
    let report = s.clearance(0.01).unwrap();
    assert!(report.certified(), "{:?}", report.first_contact);
    // Every obstacle is more than 6.5 m from the start.
    let start = s.config().plant.initial_state.position_world;
    for o in s.obstacles() {
        let d = o.min_distance_to_points_m(&[start]).unwrap();
        assert!(d > 6.5, "{} is {d} m from the start", o.name);
    }
    for backend in [BackendKind::Rapier, BackendKind::Model] {
        let mut s = s.clone();
        s.set_backend(backend);
        let (rec, outcome, _) = fly(&s);
        assert_eq!(outcome, Outcome::Completed, "{backend}");
        assert!(worst_funnel_ratio(&s, &rec) < 1.0, "{backend}");
    }
}

#[test]
fn moving_one_obstacle_onto_the_funnel_tube_fails_the_certificate_with_its_name() {
    let path = world("paper_obstacles.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    // The figure eight crosses itself at (10, 0) near z = 9 m.
    let moved = text.replace("xyz = [10.0, -6.5, 9.0]", "xyz = [10.0, 0.0, 8.9]");
    assert_ne!(moved, text);
    let s = Scenario::parse(&moved, &path).unwrap();
    let report = s.clearance(0.01).unwrap();
    let contact = report.first_contact.expect("not certified");
    assert_eq!(contact.obstacle, "beacon_south");
    let beacon = report
        .obstacles
        .iter()
        .find(|o| o.obstacle == "beacon_south")
        .unwrap();
    assert_eq!(beacon.min_clearance_m, 0.0);
    // The others keep their clearance.
    assert!(
        report
            .obstacles
            .iter()
            .filter(|o| o.obstacle != "beacon_south")
            .all(|o| o.min_clearance_m > 0.5)
    );
}

#[test]
fn the_certificate_is_conservative_for_the_flown_run() {
    // The tube's clearance bounds the flown vehicle's: for every obstacle, the vehicle's closest
    // approach (its bounding sphere) is at least the certificate's clearance.
    let s = load("gates.toml");
    let report = s.clearance(0.01).unwrap();
    let (rec, _, _) = fly(&s);
    let radius = s.model().bounding_radius_m();
    for (o, c) in s.obstacles().iter().zip(&report.obstacles) {
        let d = o.min_distance_to_points_m(&rec.position_world).unwrap() - radius;
        assert!(
            d >= c.min_clearance_m - 1e-9,
            "{}: flown {d:.3} m < certified {:.3} m",
            o.name,
            c.min_clearance_m
        );
    }
}

fn range_world(backend: &str, distance_m: f64, yaw: f64) -> String {
    format!(
        r#"
[vehicle]
urdf = "../models/paper_quad.urdf"

[initial]
position = [0.0, 0.0, 1.5]
rpy = [0.0, 0.0, {yaw}]

[run]
duration_s = 2.0
backend = "{backend}"

[trajectory]
type = "hover"
position = [0.0, 0.0, 1.5]
yaw = {yaw}

[controller]
type = "funnel"
phi0_m = [0.5, 0.5, 0.5]
phi_inf_m = [0.1, 0.1, 0.1]

[range_finder]
directions_body = [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]
max_range_m = 20.0

[[obstacles]]
type = "ground"

[[obstacles]]
type = "box"
name = "wall"
xyz = [{x}, 0.0, 2.0]
size = [0.2, 6.0, 4.0]
"#,
        x = distance_m + 0.1
    )
}

#[test]
fn a_range_finder_facing_a_wall_reads_its_distance_within_a_millimetre() {
    let path = world("range_test.toml");
    for backend in ["rapier", "model"] {
        for distance in [1.7, 4.0, 9.25] {
            let s = Scenario::parse(&range_world(backend, distance, 0.0), &path).unwrap();
            let (rec, outcome, _) = fly(&s);
            assert_eq!(outcome, Outcome::Completed, "{backend}");
            let mut sim = s.simulation().unwrap();
            for _ in 0..500 {
                sim.step();
                let r = sim.ranges_m();
                let p = sim.state().position_world;
                assert_eq!(r.len(), 3);
                // Forward: the wall (the vehicle holds x = 0 to well under a millimetre).
                assert!(
                    (r[0] - (distance - p.x)).abs() < 1e-3 && (r[0] - distance).abs() < 1e-3,
                    "{backend}: forward range {} for a wall {distance} m ahead",
                    r[0]
                );
                // Down: the ground at z = 0.
                assert!((r[1] - p.z).abs() < 1e-3, "{backend}: down range {}", r[1]);
                // Left: nothing within 20 m.
                assert_eq!(r[2], 20.0, "{backend}");
            }
            // Recorded every step: the forward beam reads the wall all along.
            assert_eq!(rec.ranges_m.len(), rec.time_s.len());
            assert!(rec.ranges_m.iter().all(|r| (r[0] - distance).abs() < 1e-3));
        }
    }
}

/// Wraps a controller and keeps what it is given: at every update, the down beam's range and the
/// height it was flying at; every image and scan it is shown.
struct Probe {
    inner: Box<dyn quadsim::core::Controller>,
    ranges: std::sync::Arc<std::sync::Mutex<Vec<(f64, f64)>>>,
    frames: std::sync::Arc<std::sync::Mutex<Seen>>,
}

impl Probe {
    fn new(inner: Box<dyn quadsim::core::Controller>) -> Self {
        Self {
            inner,
            ranges: Default::default(),
            frames: Default::default(),
        }
    }
}

impl quadsim::core::Controller for Probe {
    fn name(&self) -> &str {
        "probe"
    }
    fn reset(
        &mut self,
        vehicle: &quadsim::core::VehicleParams,
        initial: &quadsim::core::Measurement,
    ) {
        self.inner.reset(vehicle, initial);
    }
    fn update(&mut self, input: &quadsim::core::ControlInput<'_>) -> quadsim::core::Command {
        let m = input.measurement;
        if let Ok(mut seen) = self.ranges.lock() {
            seen.push((m.ranges_m[1], m.state.position_world.z));
        }
        self.inner.update(input)
    }
    fn observe(&mut self, frame: &quadsim::core::SensorFrame<'_>) {
        let mut seen = self.frames.lock().unwrap();
        match frame {
            quadsim::core::SensorFrame::Depth(f) => {
                seen.images
                    .push((f.name.to_string(), f.time_s, f.depth_m.to_vec()));
            }
            quadsim::core::SensorFrame::Cloud(c) => {
                seen.scans
                    .push((c.name.to_string(), c.time_s, c.points_body.to_vec()));
            }
        }
    }
}

/// The range finder's rays are cast for a controller that reads them (the default of
/// `Controller::reads_ranges`): climbing half a metre from 1 m, it sees the ground's range
/// follow its height at every update; the funnel controller, which never reads them, says so
/// (its runs do not cast them).
#[test]
fn a_controller_that_reads_the_ranges_gets_them_fresh_at_every_update() {
    let path = world("range_test.toml");
    for backend in ["rapier", "model"] {
        let text = range_world(backend, 4.0, 0.0)
            .replacen(
                "position = [0.0, 0.0, 1.5]",
                "position = [0.0, 0.0, 1.0]",
                1,
            )
            .replace("phi0_m = [0.5, 0.5, 0.5]", "phi0_m = [0.8, 0.8, 0.8]");
        let s = Scenario::parse(&text, &path).unwrap();
        assert!(!s.controller().reads_ranges());
        let reader = Probe::new(s.controller());
        let seen = reader.ranges.clone();
        let mut sim = s.builder().controller(reader).build().unwrap();
        let summary = sim.run(&mut quadsim::core::NullSink).unwrap();
        assert_eq!(summary.outcome, Outcome::Completed, "{backend}");
        let seen = seen.lock().unwrap();
        assert!(seen.len() > 1000, "{backend}: {} updates", seen.len());
        let climbed = seen.last().unwrap().1 - seen[0].1;
        assert!(climbed > 0.3, "{backend}: climbed {climbed} m");
        for (range, z) in seen.iter() {
            assert!(
                (range - z).abs() < 1e-3,
                "{backend}: range {range} at height {z}"
            );
        }
    }
}

#[test]
fn a_range_finder_turns_with_the_vehicle() {
    // Yawed by −90°, the body x beam looks along world −y (it misses the wall) and the body y
    // beam along world +x (it reads the wall).
    let path = world("range_test.toml");
    let s = Scenario::parse(
        &range_world("rapier", 3.0, -std::f64::consts::FRAC_PI_2),
        &path,
    )
    .unwrap();
    let mut sim = s.simulation().unwrap();
    sim.step();
    assert_eq!(sim.ranges_m()[0], 20.0);
    assert!(
        (sim.ranges_m()[2] - 3.0).abs() < 1e-3,
        "{}",
        sim.ranges_m()[2]
    );
}

#[test]
fn a_take_off_from_the_ground_is_not_a_collision_but_a_landing_into_it_is() {
    let path = world("takeoff_test.toml");
    let flight = |start_z: f64, points: &str, times: &str| {
        format!(
            r#"
[vehicle]
urdf = "../models/paper_quad.urdf"

[initial]
position = [0.0, 0.0, {start_z}]

[run]
duration_s = 9.0

[trajectory]
type = "waypoints"
points = {points}
times = {times}

[controller]
type = "geometric"

[[obstacles]]
type = "ground"
"#
        )
    };
    // Standing on the ground: the rotor disc's underside (0.04 m below the centre) touches z = 0.
    let up = flight(0.04, "[[0.0, 0.0, 0.04], [0.0, 0.0, 2.0]]", "[0.5, 4.0]");
    let s = Scenario::parse(&up, &path).unwrap();
    let (rec, outcome, _) = fly(&s);
    assert_eq!(outcome, Outcome::Completed);
    assert!((rec.position_world.last().unwrap().z - 2.0).abs() < 0.02);
    // Taking off from the ground, then flying back down into it: a collision with the ground.
    let up_and_down = flight(
        0.04,
        "[[0.0, 0.0, 0.04], [0.0, 0.0, 2.0], [0.0, 0.0, -1.0]]",
        "[0.5, 4.0, 7.0]",
    );
    let s = Scenario::parse(&up_and_down, &path).unwrap();
    let (_, outcome, _) = fly(&s);
    match outcome {
        Outcome::Collision {
            obstacle, time_s, ..
        } => {
            assert_eq!(obstacle, "ground");
            assert!(time_s > 4.0, "{time_s}");
        }
        other => panic!("expected a ground collision, got {other:?}"),
    }
}

fn mesh_world(file: &str) -> String {
    format!(
        r#"
[vehicle]
urdf = "../../models/paper_quad.urdf"

[initial]
position = [0.0, 0.0, 1.5]
velocity = [3.0, 0.0, 0.0]

[run]
duration_s = 3.0
control_rate_hz = 500.0

[trajectory]
type = "line"
start = [0.0, 0.0, 1.5]
velocity = [3.0, 0.0, 0.0]

[controller]
type = "funnel"
phi0_m = [0.5, 0.5, 0.5]
phi_inf_m = [0.1, 0.1, 0.1]

[[obstacles]]
type = "mesh"
name = "slab"
file = "{file}"
xyz = [4.1, 0.0, 2.0]            # face at x = 4.0 m
"#
    )
}

#[test]
fn obj_and_stl_meshes_are_obstacles() {
    let path = common::repo().join("tests/data/mesh_test.toml");
    for file in ["meshes/slab.obj", "meshes/slab.stl"] {
        let s = Scenario::parse(&mesh_world(file), &path).unwrap_or_else(|e| panic!("{e}"));
        let ObstacleShape::TriMesh { triangles, .. } = &s.obstacles()[0].shape else {
            panic!("a mesh")
        };
        assert_eq!(triangles.len(), 12, "{file}");
        let (_, outcome, _) = fly(&s);
        let Outcome::Collision {
            time_s, obstacle, ..
        } = outcome
        else {
            panic!("{file}: {outcome:?}")
        };
        assert_eq!(obstacle, "slab");
        let analytic = (4.0 - 0.45) / 3.0;
        assert!(
            (time_s - analytic).abs() <= 0.002,
            "{file}: {time_s} vs {analytic}"
        );
    }
}

#[test]
fn grids_make_named_copies() {
    let path = world("grid_test.toml");
    let text = r#"
[vehicle]
urdf = "../models/paper_quad.urdf"
[initial]
position = [0.0, 0.0, 1.5]
[run]
duration_s = 1.0
[trajectory]
type = "hover"
position = [0.0, 0.0, 1.5]
[controller]
type = "geometric"
[[obstacles]]
type = "grid"
name = "post"
shape = { type = "box", size = [0.2, 0.2, 3.0] }
origin = [5.0, -2.0, 1.5]
count = [3, 2, 1]
spacing = [2.0, 4.0, 0.0]
"#;
    let s = Scenario::parse(text, &path).unwrap();
    let names: Vec<_> = s.obstacles().iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names.len(), 6);
    assert!(names.contains(&"post[2,1,0]"));
    let last = s
        .obstacles()
        .iter()
        .find(|o| o.name == "post[2,1,0]")
        .unwrap();
    assert_eq!(
        last.pose_world.translation.vector,
        Vector3::new(9.0, 2.0, 1.5)
    );
}

fn bad(file: &str) -> String {
    let path = common::repo().join("tests/data/bad/world").join(file);
    // Some input is only refused when the run is built (a start inside an obstacle).
    match Scenario::load(&path).and_then(|s| s.simulation().map(|_| ())) {
        Ok(()) => panic!("{file} loaded"),
        Err(e) => e.to_string(),
    }
}

fn assert_names(message: &str, parts: &[&str]) {
    for p in parts {
        assert!(message.contains(p), "expected {p:?} in: {message}");
    }
}

#[test]
fn parse_errors_name_the_file_the_line_and_the_key() {
    // An unknown key inside an obstacle.
    assert_names(
        &bad("obstacle_unknown_key.toml"),
        &[
            "obstacle_unknown_key.toml:29:",
            "unknown field `sise`",
            "`sise = [0.1, 4.0, 4.0]`",
        ],
    );
    // A wrong type.
    assert_names(
        &bad("obstacle_wrong_type.toml"),
        &[
            "obstacle_wrong_type.toml:29:",
            "invalid type",
            "`radius = \"large\"`",
        ],
    );
    assert_names(
        &bad("wrong_type.toml"),
        &["wrong_type.toml:16:", "invalid type", "physics_rate_hz"],
    );
    // A missing vehicle file.
    assert_names(
        &bad("missing_vehicle_file.toml"),
        &[
            "missing_vehicle_file.toml:7:",
            "vehicle.urdf",
            "no_such_vehicle.urdf",
            "cannot read",
        ],
    );
    // An unknown obstacle type, with the valid choices.
    assert_names(
        &bad("unknown_obstacle_type.toml"),
        &[
            "unknown_obstacle_type.toml:26:",
            "`type = \"cone\"`",
            "unknown variant `cone`",
            "`box`",
            "`sphere`",
            "`cylinder`",
            "`capsule`",
            "`mesh`",
            "`gate`",
            "`scatter`",
        ],
    );
}

#[test]
fn bad_obstacles_are_refused_with_the_key_and_the_allowed_range() {
    assert_names(
        &bad("obstacle_negative_radius.toml"),
        &[
            "obstacle_negative_radius.toml:29:",
            "obstacles[1].radius = -0.5",
            "allowed: a finite number > 0",
        ],
    );
    assert_names(
        &bad("duplicate_obstacle_name.toml"),
        &[
            "duplicate_obstacle_name.toml:27:",
            "obstacles[1].name",
            "`ground` is already used by obstacles[0]",
        ],
    );
    assert_names(
        &bad("missing_mesh.toml"),
        &[
            "missing_mesh.toml:28:",
            "obstacles[1].file",
            "no_such_rock.obj",
            "cannot read",
        ],
    );
    assert_names(
        &bad("scatter_impossible.toml"),
        &[
            "scatter_impossible.toml:",
            "obstacles[1].count = 50",
            "placed only",
        ],
    );
    assert_names(
        &bad("starts_inside_obstacle.toml"),
        &["starts_inside_obstacle.toml:", "inside obstacle boulder"],
    );
    assert_names(
        &bad("trajectory_out_of_bounds.toml"),
        &[
            "trajectory_out_of_bounds.toml:15:",
            "leaves the world bounds at t = 2.0",
            "bounds.max",
        ],
    );
}

#[test]
fn waypoint_trajectories_need_exactly_one_of_times_and_max_speed() {
    let path = Path::new("worlds/x.toml");
    let base = |extra: &str| {
        format!(
            "[vehicle]\nurdf = \"../models/paper_quad.urdf\"\n[run]\nduration_s = 1.0\n[trajectory]\ntype = \"waypoints\"\npoints = [[0.0, 0.0, 1.0], [1.0, 0.0, 1.0]]\n{extra}\n[controller]\ntype = \"geometric\"\n"
        )
    };
    let root = common::repo().join(path);
    let both = Scenario::parse(&base("times = [0.0, 1.0]\nmax_speed_m_s = 1.0"), &root)
        .unwrap_err()
        .to_string();
    assert_names(
        &both,
        &["trajectory", "exactly one of `times` and `max_speed_m_s`"],
    );
    let neither = Scenario::parse(&base(""), &root).unwrap_err().to_string();
    assert_names(&neither, &["exactly one"]);
    let backwards = Scenario::parse(&base("times = [1.0, 0.5]"), &root)
        .unwrap_err()
        .to_string();
    assert_names(&backwards, &["increasing"]);
}

#[test]
fn an_obstacle_world_flies_bit_identically_twice() {
    let s = load("forest.toml");
    let (a, _, _) = fly(&s);
    let (b, _, _) = fly(&load("forest.toml"));
    assert_eq!(a.position_world, b.position_world);
    assert_eq!(a.attitude, b.attitude);
}

/// What a controller that flies by sight was shown: per frame, the sensor, the time, and the
/// depth image's pixels or the scan's points.
#[derive(Default)]
struct Seen {
    images: Vec<(String, f64, Vec<f32>)>,
    scans: Vec<(String, f64, Vec<[f32; 3]>)>,
}

/// A Rust controller sees the cameras' images and the lidars' scans (`Controller::observe`), each
/// the step it is taken and the same to the bit as the stack's reading of it (the plant's true
/// image with the sensor's noise, as `sim.depth_image` and `sim.lidar_scan` give it): forest_vision's
/// 64 × 48 camera at 30 Hz and 16 × 360 lidar at 10 Hz over its first 2 s, on both backends.
#[test]
fn a_controller_is_shown_every_image_and_scan_as_taken() {
    let scenario = Scenario::load(world("forest_vision.toml")).unwrap();
    for backend in [BackendKind::Rapier, BackendKind::Model] {
        let seer = Probe::new(scenario.controller());
        let seen = seer.frames.clone();
        let mut s = scenario.clone();
        s.set_backend(backend);
        let mut sim = s.simulation_with(seer).unwrap();
        let (camera, lidar) = ("front".to_string(), "top".to_string());
        let mut last_image_time = -1.0;
        let mut last_scan_time = -1.0;
        for _ in 0..2000 {
            assert_eq!(sim.step(), quadsim::sim::StepStatus::Running);
            let seen = seen.lock().unwrap();
            let image = sim.depth_image(&camera).unwrap();
            assert_eq!(image.time_s(), sim.camera(&camera).unwrap().time_s());
            if image.time_s() != last_image_time {
                // A new image since the last step: the controller was shown that very image.
                let (name, time_s, depth) = seen.images.last().expect("an image shown");
                assert_eq!((name, *time_s), (&camera, image.time_s()), "{backend}");
                assert!(
                    depth
                        .iter()
                        .zip(image.depth_m())
                        .all(|(a, b)| a.to_bits() == b.to_bits()),
                    "{backend}: the image shown is the camera's"
                );
                last_image_time = image.time_s();
            }
            let scan = sim.lidar_scan(&lidar).unwrap();
            assert_eq!(scan.time_s(), sim.lidar(&lidar).unwrap().time_s());
            if scan.time_s() != last_scan_time {
                let (name, time_s, points) = seen.scans.last().expect("a scan shown");
                assert_eq!((name, *time_s), (&lidar, scan.time_s()), "{backend}");
                assert_eq!(points.as_slice(), scan.points_body(), "{backend}");
                last_scan_time = scan.time_s();
            }
        }
        let seen = seen.lock().unwrap();
        // Every frame taken was shown once, the first (taken when the run is built) at step 0.
        let cam = sim.camera(&camera).unwrap();
        let lid = sim.lidar(&lidar).unwrap();
        assert_eq!(seen.images.len() as u64, cam.frames(), "{backend}");
        assert_eq!(seen.scans.len() as u64, lid.scans(), "{backend}");
        assert!(
            seen.images.len() >= 60 && seen.scans.len() >= 20,
            "{backend}"
        );
        // The plant's image is the truth; the stack's reading of it carries the camera's noise
        // (forest_vision's: 1 % of the depth, 1 % of the pixels dropped), and nothing else.
        let truth = sim.camera(&camera).unwrap().exact_depth_m();
        let read = sim.depth_image(&camera).unwrap().depth_m();
        let (mut noisy, mut dropped) = (0, 0);
        for (&t, &r) in truth.iter().zip(read) {
            if !t.is_finite() {
                assert_eq!(r, t as f32, "{backend}");
            } else if r.is_nan() {
                dropped += 1;
            } else {
                assert!(
                    (r as f64 / t - 1.0).abs() < 0.06,
                    "{backend}: {r} read of {t}"
                );
                noisy += usize::from(r != t as f32);
            }
        }
        assert!(noisy > 100, "{backend}: {noisy} pixels with noise");
        assert!(dropped < 100, "{backend}: {dropped} pixels dropped");
    }
}
