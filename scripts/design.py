"""Multi-objective design of the leg (NSGA-II) on this machine or a Dask cluster: Pareto set, front, report."""

from leg_pin.cli.design import main

if __name__ == "__main__":
    raise SystemExit(main())
