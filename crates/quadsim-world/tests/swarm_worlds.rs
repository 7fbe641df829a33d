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
