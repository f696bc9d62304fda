"""Meshcat listens on this machine only, unless asked otherwise."""

from __future__ import annotations

import socket
from pathlib import Path

from drake_ferl import play
from drake_ferl.viewer import start_meshcat


def listening_addresses(port: int) -> set[str]:
    """The local addresses of the sockets listening on ``port``, read from /proc/net/tcp*."""
    found = set()
    for table, family in (("/proc/net/tcp", socket.AF_INET), ("/proc/net/tcp6", socket.AF_INET6)):
        path = Path(table)
        if not path.exists():
            continue
        for line in path.read_text().splitlines()[1:]:
            local, state = line.split()[1], line.split()[3]
            address, port_hex = local.split(":")
            if state == "0A" and int(port_hex, 16) == port:  # 0A: LISTEN
                raw = bytes.fromhex(address)
                # the kernel writes each 32-bit word in host (little-endian) order
                raw = b"".join(raw[i:i + 4][::-1] for i in range(0, len(raw), 4))
                found.add(socket.inet_ntop(family, raw))
    return found


def test_meshcat_binds_to_loopback_by_default():
    meshcat = start_meshcat()
    assert listening_addresses(meshcat.port()) == {"127.0.0.1"}


def test_play_live_view_listens_on_loopback_and_runs_at_real_time(monkeypatch, capsys):
    seen = {}

    def look(meshcat):
        seen["addresses"] = listening_addresses(meshcat.port())

    monkeypatch.setattr(play, "_wait_for_a_browser", look)
    import time

    start = time.perf_counter()
    assert play.main(["--meshcat", "--seconds", "1.0"]) == 0
    assert seen["addresses"] == {"127.0.0.1"}
    assert time.perf_counter() - start >= 1.0  # real time: not faster than the clock


def test_play_meshcat_host_can_open_it(monkeypatch):
    seen = {}
    monkeypatch.setattr(play, "_wait_for_a_browser",
                        lambda meshcat: seen.update(a=listening_addresses(meshcat.port())))
    assert play.main(["--meshcat", "--meshcat-host", "0.0.0.0", "--seconds", "0.1"]) == 0
    assert seen["a"] == {"0.0.0.0"}


def _meshcat_messages(html: str) -> list[dict]:
    """The commands a static Meshcat page replays (base64 msgpack, as Drake embeds them)."""
    import base64
    import re

    import msgpack

    return [msgpack.unpackb(base64.b64decode(blob), strict_map_key=False) for blob in
            re.findall(r'"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)"', html)]


def test_the_replay_camera_follows_the_trunk(tmp_path, capsys):
    import json

    html, summary = tmp_path / "walk.html", tmp_path / "walk.json"
    assert play.main(["--seconds", "4", "--html", str(html), "--json", str(summary)]) == 0
    walked = json.loads(summary.read_text())["distance_x"]
    assert walked > 0.2  # the reference alone walks (about 0.1 m/s)
    tracks = [track for message in _meshcat_messages(html.read_text())
              if message.get("type") == "set_animation"
              for animation in message["animations"] if animation["path"] == "/Cameras/default"
              for track in animation["clip"]["tracks"] if track["name"] == ".position"]
    assert len(tracks) == 1, "the replay has no camera track"
    keys = tracks[0]["keys"]
    times = [key["time"] for key in keys]
    x = [key["value"][0] for key in keys]
    assert times == sorted(times) and len(keys) > 50  # 30 frames a second for 4 s
    assert x[0] < 0.02 and abs(x[-1] - walked) < 0.05  # from the start to where it got
    assert all(key["value"][2] == 0.0 for key in keys)  # it keeps its height
