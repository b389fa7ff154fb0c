"""Exudyn models of whirlmb structures, nonlinear time simulation and identification.

Nothing imports this package except the studies and the ``whirlmb crosscheck`` command,
lazily, so the core runs without Exudyn loaded.
"""
