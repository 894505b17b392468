"""Task and robot file models (pydantic) and their YAML loading."""

from forcectl.spec.load import LoadedTask, load_robot, load_task
from forcectl.spec.robot import RobotSpec
from forcectl.spec.task import TaskSpec

__all__ = ["LoadedTask", "RobotSpec", "TaskSpec", "load_robot", "load_task"]
