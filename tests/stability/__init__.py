"""Tests of ``whirlmb.stability``: Floquet, the monodromy integrators, Hill, Coleman."""
