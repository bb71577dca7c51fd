"""Loaders of the leg and the quadruped for other simulators (PyBullet, MuJoCo).

Each loader reads the generated description files (URDF + loop sidecar, or MJCF) and closes the
loops in the simulator's own way. Import the submodule you need (``leg_pin.loaders.pybullet``,
``leg_pin.loaders.mujoco``): this package imports no simulator by itself.
"""
