"""Simulation: fixed-step integrators, reference trajectories and closed-loop runners."""
