"""The run loop: phases and their end conditions, the planner (Ruckig), paths, monitors."""
