"""Task and robot files: pydantic models (``task``, ``robot``) and YAML loading with
locations (``load``). Import from the submodules: this package imports nothing, so that
constraint and disturbance modules can use ``forcectl.spec.base`` without a cycle."""
