"""Robot model (Pinocchio), the per-cycle kinematics snapshot, Euler XZX map, task-frame
kinematics, the nominal surface frame, rigid-body dynamics."""
