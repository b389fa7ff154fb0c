"""Tests of the finite-element core ``fem`` (one file per module)."""
