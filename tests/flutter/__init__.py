"""Tests of ``whirlmb.flutter``: p-k, k, the periodic path, rotors on the Coleman system."""
