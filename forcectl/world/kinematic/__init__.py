"""The thesis' kinematic simulator: the plant (2.2–2.3), the scene (elastic contact,
disturbances the controller does not know) and the joint torque sensors (6.1), behind the
seam as ``KinematicWorld``."""
