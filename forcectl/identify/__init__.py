"""``forcectl identify-friction``: friction parameters and deadzones from logged motions."""
