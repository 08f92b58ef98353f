"""Measured data and tables with their provenance (files only, read through importlib.resources):
Harrington's TN 2318 measurements and planform (used by :mod:`coaxrotor.cases.harrington`), airfoil
tables and propeller data."""
