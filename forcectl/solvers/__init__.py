"""Public solver API: ``get_solver(name).solve(HierarchicalProblem([...]))``."""

from forcectl.solvers.problem import HierarchicalProblem, Level, Solution, SolveStatus
from forcectl.solvers.registry import Backend, available_solvers, get_solver, unavailable_solvers

__all__ = [
    "Backend",
    "HierarchicalProblem",
    "Level",
    "Solution",
    "SolveStatus",
    "available_solvers",
    "get_solver",
    "unavailable_solvers",
]
