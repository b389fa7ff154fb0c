"""Whole-model reference cases that cut across modules: analytic and published values."""
