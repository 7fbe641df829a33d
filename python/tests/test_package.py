"""The package: what it ships, what it registers, what it raises."""

from __future__ import annotations

from pathlib import Path

import gymnasium
import pytest

import quadsim
from conftest import REPO


def test_the_packaged_worlds_are_the_repositorys():
    for name in quadsim.WORLDS:
        packaged = Path(quadsim.world_path(name)).read_bytes()
        assert packaged == (REPO / "worlds" / f"{name}.toml").read_bytes(), name
    urdf = Path(quadsim.__file__).parent / "models" / "paper_quad.urdf"
    assert urdf.read_bytes() == (REPO / "models" / "paper_quad.urdf").read_bytes()


@pytest.mark.parametrize("env_id", sorted(quadsim.gym.ENV_IDS))
def test_every_registered_id_makes_and_resets(env_id):
    env = gymnasium.make(env_id)
    obs, info = env.reset(seed=0)
    if isinstance(obs, dict):
        assert {k: v.shape for k, v in obs.items()} == {
            k: s.shape for k, s in env.observation_space.spaces.items()
        }
    else:
        assert obs.shape == env.observation_space.shape
    assert env.observation_space.contains(obs)


def test_a_bad_world_file_raises_world_error_naming_file_line_and_key(short_world):
    path = short_world("paper_case1", 1.0, {"k1 = [1.2, 1.2, 1.1]": "k1 = [1.2, -1.2, 1.1]"})
    line = next(
        i + 1 for i, l in enumerate(path.read_text().splitlines()) if l.startswith("k1 =")
    )
    with pytest.raises(quadsim.WorldError) as caught:
        quadsim.Scenario.load(path)
    e = caught.value
    assert e.file == str(path)
    assert e.line == line
    assert e.key == "controller.k1[1]"  # the element refused
    assert f"{path}:{line}:" in str(e)
    with pytest.raises(quadsim.WorldError) as missing:
        quadsim.Scenario.load(path.parent / "nowhere.toml")
    assert missing.value.line is None and "cannot read" in str(missing.value)
