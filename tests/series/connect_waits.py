"""What the Ray address checks wait for, without a wall clock."""

from __future__ import annotations

import socket

import pytest

from forcectl.series import ray_cluster


def record_connect_waits(monkeypatch: pytest.MonkeyPatch) -> list[float]:
    """The timeout [s] of every connection the Ray check opens, in order, as the test
    goes (the connections are still made)."""
    waits: list[float] = []
    connect = socket.create_connection

    def recorded(address, timeout, *rest):  # type: ignore[no-untyped-def]
        waits.append(timeout)
        return connect(address, timeout, *rest)

    monkeypatch.setattr(ray_cluster.socket, "create_connection", recorded)
    return waits
