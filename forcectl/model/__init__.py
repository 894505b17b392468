"""Robot model (Pinocchio), Euler XZX map, task-frame kinematics, surface frame."""
