"""Identification: steady-state forces, error measures, the spline error surface, the optimum."""
