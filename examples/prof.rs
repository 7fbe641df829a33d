use quadsim::world::Scenario;
fn main() {
    let s = Scenario::load("worlds/forest.toml").unwrap();
    for _ in 0..8 {
        let mut sim = s.simulation().unwrap();
        while sim.step() == quadsim::sim::StepStatus::Running {}
    }
}
