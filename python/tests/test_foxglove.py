"""quadsim's logs and live view read by third-party code: the ``mcap`` package with its protobuf
decoder (``mcap-protobuf-support``) for the file, the ``websockets`` client speaking
``foxglove.websocket.v1`` for the live view."""

from __future__ import annotations

import asyncio
import base64
import json
import socket
import struct
import subprocess
import time
from pathlib import Path

import pytest
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from conftest import REPO, quadsim_cli, run_cli
from test_runs import VOLATILE

STANDARD = {"/tf", "/log", "/scene/world", "/scene/vehicle", "/reference/pose", "/ranges/points"}
# The Foxglove WebSocket protocol v1, under its first name and the one the Foxglove SDK's server
# (0.30) negotiates: it refuses a client offering only `foxglove.websocket.v1` (HTTP 400). The
# messages are the same (JSON ops; binary message data: opcode 1, subscription id, log time).
SUBPROTOCOLS = ["foxglove.websocket.v1", "foxglove.sdk.v1"]


def test_every_message_of_a_run_decodes_into_its_declared_schema(short_world, tmp_path):
    world = short_world("forest", 1.0)
    out = tmp_path / "run"
    summary = json.loads(run_cli("run", str(world), "--out", str(out), "--no-plots", "--json"))
    assert summary["outcome"] == "completed"
    counts: dict[str, int] = {}
    first: dict[str, object] = {}
    with open(out / "run.mcap", "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        declared = {c.topic: reader.get_summary().schemas[c.schema_id].name
                    for c in reader.get_summary().channels.values()}
        for schema, channel, _message, decoded in reader.iter_decoded_messages():
            assert channel.message_encoding == "protobuf"
            assert schema.encoding == "protobuf"
            assert type(decoded).DESCRIPTOR.full_name == schema.name == declared[channel.topic]
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            first.setdefault(channel.topic, decoded)
        stats = reader.get_summary().statistics
    assert sum(counts.values()) == stats.message_count
    assert set(counts) == set(declared)
    for topic, name in declared.items():
        assert name.startswith("foxglove." if topic in STANDARD else "quadsim."), (topic, name)
    # forest.toml: 1 s at a 500 Hz data rate, a range finder, the world's start at (0, 0, 1.5).
    assert counts["/vehicle/state"] == 501
    assert counts["/ranges"] == counts["/ranges/points"] == 501
    cloud = first["/ranges/points"]
    assert cloud.frame_id == "base_link" and cloud.point_stride == 12
    assert len(cloud.data) == 12 * len(first["/ranges"].ranges_m)
    assert first["/vehicle/state"].position_world.z == pytest.approx(1.5)
    tf = first["/tf"].transforms
    assert (tf[0].parent_frame_id, tf[0].child_frame_id) == ("world", "base_link")
    assert [t.child_frame_id for t in tf[1:]] == ["rotor_0", "rotor_1", "rotor_2", "rotor_3"]
    assert len(first["/scene/world"].entities) == 61 + 1


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def message_class(channel: dict):
    """The protobuf class of an advertised channel, from its base64 FileDescriptorSet."""
    assert channel["encoding"] == "protobuf" and channel["schemaEncoding"] == "protobuf"
    files = descriptor_pb2.FileDescriptorSet.FromString(base64.b64decode(channel["schema"]))
    pool = descriptor_pool.DescriptorPool()
    for f in files.file:
        pool.Add(f)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(channel["schemaName"]))


async def watch(port: int, topics: list[str], wanted: int) -> dict[str, list]:
    import websockets

    deadline = time.monotonic() + 30.0
    while True:
        try:
            ws = await websockets.connect(
                f"ws://127.0.0.1:{port}", subprotocols=SUBPROTOCOLS,
                max_size=None, open_timeout=5,
            )
            break
        except OSError:
            if time.monotonic() > deadline:
                raise
            await asyncio.sleep(0.05)
    received: dict[str, list] = {t: [] for t in topics}
    async with ws:
        assert ws.subprotocol == "foxglove.sdk.v1"
        channels: dict[str, dict] = {}
        subscriptions: dict[int, tuple[str, object]] = {}
        while any(len(v) < wanted for v in received.values()):
            frame = await asyncio.wait_for(ws.recv(), timeout=30)
            if isinstance(frame, str):
                op = json.loads(frame)
                if op["op"] == "advertise":
                    for c in op["channels"]:
                        channels[c["topic"]] = c
                    fresh = [t for t in topics if t in channels and
                             all(s[0] != t for s in subscriptions.values())]
                    if fresh:
                        subs = []
                        for t in fresh:
                            sid = len(subscriptions) + 1
                            subscriptions[sid] = (t, message_class(channels[t]))
                            subs.append({"id": sid, "channelId": channels[t]["id"]})
                        await ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))
                continue
            opcode, sid, log_time = struct.unpack_from("<BIQ", frame)
            assert opcode == 1  # message data
            topic, cls = subscriptions[sid]
            received[topic].append((log_time, cls.FromString(frame[13:])))
    return received


def test_the_live_view_serves_tf_and_tracking_error_to_a_websocket_client(tmp_path):
    world = str(REPO / "tests" / "data" / "long_hover.toml")
    port = free_port()
    args = ["run", world, "--no-plots", "--json", "--quiet"]
    live = subprocess.Popen(
        [quadsim_cli(), *args, "--out", str(tmp_path / "live"),
         "--live", "--port", str(port), "--speed", "max"],
        cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    try:
        received = asyncio.run(watch(port, ["/tf", "/tracking_error"], 20))
    finally:
        stdout, stderr = live.communicate(timeout=120)
    assert live.returncode == 0, stderr
    assert f"ws://127.0.0.1:{port}" in stderr
    tf = received["/tf"]
    assert tf[0][1].transforms[0].child_frame_id == "base_link"
    times = [t for t, _ in tf]
    assert times == sorted(times)
    errors = [m for _, m in received["/tracking_error"]]
    # A hover from its reference: the error stays small and finite.
    assert all(abs(e.error_m.z) < 0.5 for e in errors)
    # The client changed nothing: the same run without it gives the same summary.
    with_client = {k: v for k, v in json.loads(stdout).items() if k not in VOLATILE}
    alone = json.loads(run_cli(*args, "--out", str(tmp_path / "alone")))
    assert with_client == {k: v for k, v in alone.items() if k not in VOLATILE}


def test_the_live_view_serves_a_swarm_with_every_vehicle_under_its_name(tmp_path):
    world = str(REPO / "worlds" / "swarms" / "formation.toml")
    port = free_port()
    live = subprocess.Popen(
        [quadsim_cli(), "run", world, "--json", "--quiet", "--out", str(tmp_path / "live"),
         "--live", "--port", str(port), "--speed", "10"],
        cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    try:
        received = asyncio.run(watch(port, ["/tf", "/q3/tracking_error"], 20))
    finally:
        stdout, stderr = live.communicate(timeout=120)
    assert live.returncode == 0, stderr
    frames = {t.child_frame_id for _, m in received["/tf"] for t in m.transforms}
    assert {f"q{i}/base_link" for i in range(4)} <= frames, frames
    assert all(abs(m.error_m.z) < 0.5 for _, m in received["/q3/tracking_error"])
    rows = json.loads(stdout)["vehicles"]
    assert [r["name"] for r in rows] == ["q0", "q1", "q2", "q3"]
