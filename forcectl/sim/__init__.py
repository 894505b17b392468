"""The simulator: the plant (2.2–2.3), the scene (elastic contact, disturbances the
controller does not know) and the joint torque sensor (6.1)."""
