"""Tests of the Exudyn cross-check package ``crosscheck`` (skipped without Exudyn)."""
