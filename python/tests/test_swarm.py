"""Swarm worlds from Python: ``quadsim.Scenario.load`` of a world with ``[[vehicles]]`` runs like
any other, with a row per vehicle, the contacts, the certificate; bad vehicle tables are refused
naming the file, the vehicle and the key."""

from __future__ import annotations

from pathlib import Path

import numpy as np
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
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.mcap"]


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


def test_the_swarm_environment_passes_pettingzoos_parallel_api_test() -> None:
    from pettingzoo.test import parallel_api_test

    from quadsim.pettingzoo import parallel_env

    env = parallel_env("formation")
    assert env.possible_agents == ["q0", "q1", "q2", "q3"]
    parallel_api_test(env, num_cycles=200)


def test_each_agent_sees_its_neighbours_and_a_crossing_ends_both_agents_in_it() -> None:
    from quadsim.pettingzoo import parallel_env

    # Residual actions of zero: each vehicle flies its own controller along its line.
    env = parallel_env("cross", action="residual", initial_spread_m=0.0)
    observations, _ = env.reset(seed=1)
    east, north = observations["east"], observations["north"]
    own = env.observation_space("east").shape[0] - 12
    # Each agent's neighbours in the swarm's order: north starts 4 m east and 4 m south of east.
    assert np.allclose(east[own : own + 3], [4.0, -4.0, 0.0], atol=1e-9), east[own:]
    assert np.allclose(north[own : own + 3], [-4.0, 4.0, 0.0], atol=1e-9), north[own:]
    assert np.allclose(east[own + 3 : own + 6], [-1.0, 1.0, 0.0], atol=1e-9), "relative velocity"
    ended = {}
    steps = 0
    while env.agents:
        actions = {a: np.zeros(env.action_space(a).shape) for a in env.agents}
        _, rewards, terminations, truncations, infos = env.step(actions)
        steps += 1
        for a in terminations:
            if terminations[a] or truncations[a]:
                ended[a] = (terminations[a], infos[a].get("outcome"), steps)
    # The crossing ends east and north together (terminated, vehicle_collision) just before 4 s;
    # the bystander flies its whole run (truncated at its end, completed).
    assert ended["east"][:2] == (True, "vehicle_collision")
    assert ended["north"][:2] == (True, "vehicle_collision")
    assert ended["east"][2] == ended["north"][2] < env.max_episode_steps // 2
    assert ended["bystander"][:2] == (False, "completed")


def test_the_packaged_swarm_worlds_are_the_repositorys() -> None:
    from quadsim.pettingzoo import SWARM_WORLDS, swarm_world_path

    for name in SWARM_WORLDS:
        packaged = Path(swarm_world_path(name)).read_bytes()
        assert packaged == (REPO / "worlds" / "swarms" / f"{name}.toml").read_bytes(), name
