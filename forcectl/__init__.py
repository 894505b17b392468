"""forcectl: declared force-controlled robot tasks, solved as a hierarchical QP every cycle."""

__version__ = "0.1.0"
