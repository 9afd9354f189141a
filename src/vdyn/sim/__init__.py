"""Simulation core: running vehicle models in time, results with units and events."""

from vdyn.sim.result import Event, Result
from vdyn.sim.simulate import simulate

__all__ = ["Event", "Result", "simulate"]
