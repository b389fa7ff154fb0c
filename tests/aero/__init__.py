"""Tests of ``whirlmb.aero``: Theodorsen, strips, propeller derivatives, rigid-propeller whirl."""
