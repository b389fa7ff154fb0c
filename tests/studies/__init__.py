"""Tests of the studies: each pins its headline numbers against its reference."""
