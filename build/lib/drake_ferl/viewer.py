"""Meshcat, bound to this machine only.

Drake's Meshcat listens on every interface by default (``MeshcatParams.host == "*"``), so a
replay being recorded, or a live view, would be open to the whole network. Every command here
starts it through ``start_meshcat``, on ``localhost`` unless asked for another host.
"""

from __future__ import annotations

DEFAULT_MESHCAT_HOST = "localhost"


def start_meshcat(host: str = DEFAULT_MESHCAT_HOST):
    """A Meshcat server listening on ``host`` (default: loopback only)."""
    from pydrake.geometry import Meshcat, MeshcatParams

    return Meshcat(MeshcatParams(host=host))
