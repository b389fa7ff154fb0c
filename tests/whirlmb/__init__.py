"""Tests of the top-level ``whirlmb`` modules: model, reader, analysis, Campbell, sweeps, plots, CLI."""
