"""JSON Schemas of the log's channels (documented in docs/log-format.md)."""

from __future__ import annotations

from typing import Any

_NUM = {"type": "number"}
_NUM_OR_NULL = {"type": ["number", "null"]}
_ARR = {"type": "array", "items": {"type": "number"}}
_STR = {"type": "string"}


def _obj(title: str, props: dict[str, Any]) -> dict[str, Any]:
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": title,
        "type": "object",
        "properties": {"t": {**_NUM, "description": "simulated time [s]"}, "phase": _STR, **props},
        "required": ["t", "phase", *props],
    }


TOPICS: dict[str, dict[str, Any]] = {
    "/joint_state": _obj(
        "forcectl.JointState",
        {
            "name": {"type": "array", "items": _STR},
            "position": {**_ARR, "description": "[rad]"},
            "velocity": {**_ARR, "description": "[rad/s]"},
            "acceleration": {**_ARR, "description": "applied qdd over the cycle [rad/s²]"},
            "effort": {
                "type": ["array", "null"],
                "items": _NUM,
                "description": "measured joint torques [N·m] (sensing: observer), which "
                "reflect the previous cycle's acceleration; null otherwise",
            },
            "torque": {
                "type": ["array", "null"],
                "items": _NUM,
                "description": "the joint torques the cycle's acceleration asks of the motors "
                "[N·m]: B q̈ + C q̇ + g − J_toolᵀ f with the true contact force (6.1); null "
                "while braking",
            },
        },
    ),
    "/path": _obj(
        "forcectl.PathState",
        {
            "s": _NUM,
            "sd": _NUM,
            "sdd": _NUM,
            "s_ref": {**_NUM, "description": "planner's s[k+1]"},
            "sd_ref": {**_NUM, "description": "planner's ṡ[k+1]"},
            "sd_max": _NUM,
            "s_end": _NUM,
        },
    ),
    "/tool": _obj(
        "forcectl.ToolPose",
        {
            "position": {**_ARR, "description": "tool position in the surface frame [m]"},
            "orientation_xzx": {
                **_ARR,
                "description": "XZX Euler angles in the surface frame [rad]",
            },
            "position_ref": {
                "type": ["array", "null"],
                "items": _NUM,
                "description": "path reference g(s) in the surface frame [m]",
            },
            "path_error": {**_NUM_OR_NULL, "description": "‖g(s) − p‖ over the CLIK rows [m]"},
        },
    ),
    "/force": _obj(
        "forcectl.NormalForce",
        {
            "measured": {**_NUM, "description": "f_mis used by the controller [N]"},
            "true": {**_NUM, "description": "contact model force (5.6) [N]"},
            "reference": _NUM_OR_NULL,
            "lower": _NUM_OR_NULL,
            "upper": _NUM_OR_NULL,
            "depth": {**_NUM, "description": "tool position along the normal, > 0 inside [m]"},
            "penetration": {
                **_NUM_OR_NULL,
                "description": "the tool's true depth in the true surface where it touches "
                "it [m] (the simulator's truth); null from a robot",
            },
            "surface_height": {
                **_NUM_OR_NULL,
                "description": "the true surface's height over its plane under the tool "
                "[m] (5.25, waviness; the simulator's truth); null from a robot",
            },
            "tangential": {
                "type": ["array", "null"],
                "items": _NUM,
                "description": "estimated force along the surface's y and z [N] "
                "(sensing: observer); null otherwise",
            },
        },
    ),
    "/tracking": _obj(
        "forcectl.JointTracking",
        {
            "error": {
                **_ARR,
                "description": "q − q_ref [rad], the robot's joints against the command "
                "integrated exactly (2.2–2.3), robot-file order",
            },
            "peak": {**_NUM, "description": "max |q − q_ref| over the joints [rad]"},
        },
    ),
    "/contact_estimate": _obj(
        "forcectl.ContactEstimate",
        {
            "stiffness": {**_NUM, "description": "K̂, the force rows' stiffness [N/m]"},
            "low": {**_NUM, "description": "the confidence interval's low end [N/m]"},
            "high": {**_NUM, "description": "the confidence interval's high end [N/m]"},
            "delta1": {
                **_NUM,
                "description": "δ1 [s] (scheduled or fixed) of the phase's force reference "
                "row, else of its force bounds",
            },
            "pole_radius": {
                **_NUM_OR_NULL,
                "description": "the largest pole radius of the force loop (4.27) over the "
                "interval at this δ1",
            },
            "sample": {
                **_STR,
                "description": "what the cycle's sample did: learnt, no_contact, no_motion "
                "or inconsistent (constraints.stiffness)",
            },
        },
    ),
    "/solver": _obj(
        "forcectl.SolverStats",
        {
            "status": _STR,
            "levels": {"type": "array", "items": _STR},
            "residuals": _ARR,
            "model_time": {**_NUM, "description": "[s]"},
            "constraints_time": {**_NUM, "description": "[s]"},
            "solve_time": {**_NUM, "description": "[s]"},
            "cycle_time": {**_NUM, "description": "model + planner + constraints + solve [s]"},
            "qp_solves": _NUM,
        },
    ),
    "/problem": _obj(
        "forcectl.HierarchicalProblem",
        {
            "n_variables": {"type": "integer"},
            "levels": {
                "type": "array",
                "description": "highest priority first; rows lower <= A u <= upper",
                "items": {
                    "type": "object",
                    "properties": {
                        "name": _STR,
                        "rows": {"type": "integer"},
                        "A": {**_STR, "description": "base64 of row-major little-endian float64"},
                        "lower": {**_STR, "description": "base64 of little-endian float64"},
                        "upper": {**_STR, "description": "base64 of little-endian float64"},
                    },
                    "required": ["name", "rows", "A", "lower", "upper"],
                },
            },
        },
    ),
    "/events": _obj(
        "forcectl.Event",
        {"kind": _STR, "message": _STR},
    ),
}
