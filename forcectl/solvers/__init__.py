"""Public solver API: ``get_solver(name).solve(HierarchicalProblem([...]))``."""

from forcectl.solvers.problem import (
    HierarchicalProblem,
    InvalidLevel,
    Level,
    Solution,
    SolveStats,
    SolveStatus,
)
from forcectl.solvers.registry import (
    Backend,
    BackendInfo,
    available_solvers,
    backend_info,
    get_solver,
    unavailable_solvers,
)

__all__ = [
    "Backend",
    "BackendInfo",
    "HierarchicalProblem",
    "InvalidLevel",
    "Level",
    "Solution",
    "SolveStats",
    "SolveStatus",
    "available_solvers",
    "backend_info",
    "get_solver",
    "unavailable_solvers",
]
