//! Swarm world files: `[[vehicles]]` over shared defaults, flown in one world; bad vehicle
//! tables refused with the file, the vehicle and the key.

use std::path::{Path, PathBuf};

use quadsim_core::Outcome;
use quadsim_world::{SwarmWorld, WorldError};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn world(name: &str) -> SwarmWorld {
    SwarmWorld::load(repo().join("worlds").join(name)).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_crossing_world_collides_and_names_both_vehicles() {
    let w = world("swarms/cross.toml");
    let names: Vec<_> = w.vehicles().iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["east", "north", "bystander"]);
    // The defaults reach every vehicle; its own tables merge over them.
    let bystander = &w.vehicles()[2].1;
    assert_eq!(bystander.config().duration_s, 8.0);
    assert_eq!(bystander.obstacles().len(), 1);
    let summary = w.swarm().unwrap().run().unwrap();
    assert_eq!(summary.contacts.len(), 1, "{:?}", summary.contacts);
    let c = &summary.contacts[0];
    assert_eq!(c.vehicle, "east");
    assert_eq!(c.other, quadsim_sim::Party::Vehicle("north".into()));
    assert!((3.0..4.0).contains(&c.time_s), "{}", c.time_s);
    assert!(matches!(
        &summary.vehicles[1].summary.outcome,
        Outcome::VehicleCollision { other_vehicle, .. } if other_vehicle == "east"
    ));
    assert!(summary.vehicles[2].summary.outcome.is_completed());
}

#[test]
fn the_formation_flies_clean_inside_its_funnels() {
    let w = world("swarms/formation.toml");
    assert_eq!(w.vehicles().len(), 4);
    let summary = w.swarm().unwrap().run().unwrap();
    assert!(summary.contacts.is_empty(), "{:?}", summary.contacts);
    for v in &summary.vehicles {
        assert!(
            v.summary.outcome.is_completed(),
            "{}: {}",
            v.name,
            v.summary.outcome
        );
        assert!(
            v.summary.max_position_error_m < 0.5,
            "{}: {}",
            v.name,
            v.summary.max_position_error_m
        );
    }
    let s = summary.smallest_separation.unwrap();
    assert!((2.0..2.6).contains(&s.distance_m), "{s:?}");
}

fn refused(text: &str) -> String {
    let path = repo().join("worlds/bad_swarm.toml");
    match SwarmWorld::parse(text, &path).and_then(|w| w.swarm().map(|_| ())) {
        Ok(()) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

const DEFAULTS: &str = r#"
[vehicle]
urdf = "../models/paper_quad.urdf"

[run]
duration_s = 1.0

[controller]
type = "geometric"

[trajectory]
type = "hover"
position = [0.0, 0.0, 2.0]
"#;

#[test]
fn bad_vehicle_tables_are_refused_with_the_file_the_vehicle_and_the_key() {
    let e = refused(&format!(
        "{DEFAULTS}\n[[vehicles]]\nname = \"a\"\n\n[[vehicles]]\nname = \"a\"\n"
    ));
    assert!(
        e.contains("bad_swarm.toml:19: vehicles[1].name = \"a\""),
        "{e}"
    );
    assert!(e.contains("named twice"), "{e}");

    let e = refused(&format!(
        "{DEFAULTS}\n[[vehicles]]\nname = \"a\"\ncolour = \"red\"\n"
    ));
    assert!(e.contains("bad_swarm.toml:17: vehicles[0].colour"), "{e}");
    assert!(
        e.contains("vehicle a: unknown key colour; allowed: name, vehicle"),
        "{e}"
    );

    let e = refused(&format!(
        "{DEFAULTS}\n[[vehicles]]\nname = \"a\"\ninitial = {{ position = [1.0, 0.0, 2.0], spin = 1.0 }}\n"
    ));
    assert!(
        e.contains("bad_swarm.toml:17:1: vehicle a: unknown field `spin`"),
        "{e}"
    );

    let e = refused(&format!(
        "{DEFAULTS}\n[[vehicles]]\nname = \"a\"\n\n[[vehicles]]\nname = \"b\"\ninitial = {{ position = [0.2, 0.0, 0.0] }}\n"
    ));
    assert!(
        e.contains("bad_swarm.toml:20: vehicles[1].initial.position = [0.2, 0, 0]"),
        "{e}"
    );
    assert!(e.contains("vehicles a and b start"), "{e}");

    let e = refused(&format!(
        "{DEFAULTS}\n[[vehicles]]\nname = \"a\"\ninitial = {{ position = [0.0, 0.0, 2.0] }}\nrun = {{ duration_s = 2.0 }}\n"
    ));
    assert!(e.contains("vehicles[0].run"), "{e}");

    // A vehicle's own value out of range: its key under vehicles[i], its line.
    let e = refused(&format!(
        "{DEFAULTS}\n[[vehicles]]\nname = \"a\"\ninitial = {{ position = [0.0, 0.0, nan] }}\n"
    ));
    assert!(
        e.contains("bad_swarm.toml:17: vehicle a: vehicles[0].initial.position"),
        "{e}"
    );

    let e = refused(&format!(
        "{DEFAULTS}\n[swarm]\nspeed = 2\n[[vehicles]]\nname = \"a\"\n"
    ));
    assert!(
        e.contains("swarm") && e.contains("unknown field `speed`"),
        "{e}"
    );
    let _ = WorldError::InVehicle {
        vehicle: String::new(),
        error: Box::new(WorldError::Io {
            path: PathBuf::new(),
            source: std::io::Error::other("x"),
        }),
    };
}

#[test]
fn the_certified_formation_keeps_apart_by_more_than_its_certified_margin() {
    let w = world("swarms/formation.toml");
    let certificate = w.separation(0.01).unwrap();
    assert!(certificate.certified(), "{:?}", certificate.first_violation);
    let margin = certificate.tightest().unwrap().min_margin_m;
    // 2.5 m apart less two funnels of 0.3 m per axis at the start and two bounding radii.
    let radius = w.vehicles()[0].1.model().bounding_radius_m();
    let want = 2.5 - 2.0 * (3.0f64 * 0.3 * 0.3).sqrt() - 2.0 * radius;
    // The sampled interval is a little wider than the instant (the reference moves within it).
    assert!(
        (0.0..1e-6).contains(&(want - margin)),
        "{margin} against {want}"
    );
    let flown = w.swarm().unwrap().run().unwrap();
    let s = flown.smallest_separation.unwrap();
    assert!(
        s.clearance_m >= margin,
        "flown {} m clear of the bounding balls, certified {margin} m",
        s.clearance_m
    );
}

#[test]
fn a_refused_formation_is_shown_why_it_still_flies_clean() {
    // The certificate is sufficient, not necessary: the tight square is refused ...
    let w = world("swarms/formation_tight.toml");
    let certificate = w.separation(0.01).unwrap();
    let v = certificate.first_violation.as_ref().expect("refused");
    assert_eq!(v.vehicles, ["q0".to_string(), "q1".to_string()]);
    assert_eq!(v.time_s, 0.0);
    // ... because its references keep 1.2 m apart, more than the two sizes but less than the
    // sizes and the funnels; flown, every error stays far inside its funnel (0.15 m from the
    // appointed time), so no two vehicles come closer than their sizes.
    let radius = w.vehicles()[0].1.model().bounding_radius_m();
    let flown = w.swarm().unwrap().run().unwrap();
    assert!(flown.contacts.is_empty(), "{:?}", flown.contacts);
    let worst = flown
        .vehicles
        .iter()
        .map(|v| v.summary.max_position_error_m)
        .fold(0.0, f64::max);
    assert!(worst < 0.01, "{worst} m");
    let s = flown.smallest_separation.unwrap();
    assert!(s.distance_m > 2.0 * radius, "{s:?}");
    assert!((s.distance_m - 1.2).abs() <= 2.0 * worst + 1e-9, "{s:?}");
}
