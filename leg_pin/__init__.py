"""leg_pin: Pinocchio model and analytic model of a serial-parallel hybrid hydraulic leg."""
