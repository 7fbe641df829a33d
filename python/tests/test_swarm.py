"""Swarm worlds from Python: ``quadsim.Scenario.load`` of a world with ``[[vehicles]]`` runs like
any other, with a row per vehicle, the contacts, the certificate; bad vehicle tables are refused
naming the file, the vehicle and the key."""

from __future__ import annotations

from pathlib import Path

import pytest

import quadsim
from conftest import REPO


def test_a_swarm_world_runs_with_a_row_per_vehicle_and_its_contact(tmp_path: Path) -> None:
    scenario = quadsim.Scenario.load(REPO / "worlds" / "swarms" / "cross.toml")
    assert isinstance(scenario, quadsim.SwarmScenario)
    assert scenario.vehicles == ["east", "north", "bystander"]
    assert scenario.duration_s == 8.0
    run = scenario.run(log_dir=tmp_path)
    rows = {v["name"]: v for v in run.summary["vehicles"]}
    assert rows["east"]["outcome_detail"] == {
        **rows["east"]["outcome_detail"],
        "type": "vehicle_collision",
        "other_vehicle": "north",
    }
    assert rows["bystander"]["outcome_detail"]["type"] == "completed"
    (contact,) = run.summary["contacts"]
    assert contact["vehicle"] == "east" and contact["other"] == {"kind": "vehicle", "name": "north"}
    assert 3.0 < contact["time_s"] < 4.0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bystander.mcap", "east.mcap", "north.mcap"]


def test_the_separation_certificate_from_python() -> None:
    formation = quadsim.Scenario.load(REPO / "worlds" / "swarms" / "formation.toml")
    report = formation.separation()
    assert report["first_violation"] is None
    assert min(p["min_margin_m"] for p in report["pairs"]) == pytest.approx(0.557, abs=1e-3)
    tight = quadsim.Scenario.load(REPO / "worlds" / "swarms" / "formation_tight.toml")
    violation = tight.separation()["first_violation"]
    assert violation["vehicles"] == ["q0", "q1"] and violation["time_s"] == 0.0


def test_a_bad_vehicle_table_is_refused_by_name(tmp_path: Path) -> None:
    text = (REPO / "worlds" / "swarms" / "cross.toml").read_text()
    text = text.replace("../../models/", f"{REPO}/models/").replace(
        'name = "north"', 'name = "north"\nwings = 2'
    )
    world = tmp_path / "bad.toml"
    world.write_text(text)
    with pytest.raises(quadsim.WorldError) as caught:
        quadsim.Scenario.load(world)
    message = str(caught.value)
    assert "bad.toml:" in message and "vehicles[1].wings" in message
    assert "vehicle north: unknown key wings" in message
    with pytest.raises(quadsim.QuadsimError):
        quadsim.Scenario.load(REPO / "worlds" / "swarms" / "cross.toml").run(backend="model")
