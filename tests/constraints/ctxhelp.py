"""Hand-built CycleContexts for the constraint tests: random kinematics, no robot."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from forcectl.constraints import CycleContext, JointTarget, PathState
from forcectl.model.frames import NormalKinematics, ToolState
from forcectl.run.paths import Circle, Path

TS = 0.004
N = 7


def random_tool(rng: np.random.Generator, qd: np.ndarray) -> ToolState:
    """Random J_A and J̇_A q̇; ``xd = J_A qd``, orientation away from sin θ = 0."""
    J = rng.normal(size=(6, qd.size))
    x = np.concatenate([rng.normal(size=3), [0.3, 1.2, -0.5]])
    return ToolState(x=x, xd=J @ qd, J=J, bias=rng.normal(size=6), rotation=np.eye(3))


def random_context(
    rng: np.random.Generator,
    n: int = N,
    n_paths: int = 1,
    path: Path | None = None,
    **changes: object,
) -> CycleContext:
    """A mid-range joint state, a random tool, a circle path and a normal row."""
    q_lower = -rng.uniform(1.0, 3.0, n)
    q_upper = rng.uniform(1.0, 3.0, n)
    path = path or Circle(start=np.array([0.0, 0.1, 0.2]), radius=0.01, k=2.0, turns=1.0)
    state = PathState(
        path=path,
        s=float(rng.uniform(0.0, 1.0)),
        sd=float(rng.uniform(0.0, 0.1)),
        s_ref=0.0,
        sd_ref=0.0,
        orientation_ref=np.array([0.25, 1.3, -0.4]),
    )
    state = replace(state, s_ref=state.s + 0.001, sd_ref=state.sd + 0.002)
    qd = rng.uniform(-0.5, 0.5, n)
    ctx = CycleContext(
        Ts=TS,
        q=rng.uniform(-0.5, 0.5, n),
        qd=qd,
        q_lower=q_lower,
        q_upper=q_upper,
        qd_max=rng.uniform(1.0, 2.5, n),
        qdd_max=rng.uniform(3.0, 15.0, n),
        n_paths=n_paths,
        path=state if n_paths else None,
        tool=random_tool(rng, qd),
        normal=NormalKinematics(
            depth=float(rng.uniform(0.0, 0.005)),
            J=rng.normal(size=n),
            bias=float(rng.normal()),
        ),
        force=float(rng.uniform(0.0, 6.0)),
        joint_target=JointTarget(q_ref=rng.normal(size=n), qd_ref=rng.normal(size=n)),
    )
    return replace(ctx, **changes) if changes else ctx
