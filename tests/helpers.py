"""Shared helpers for the tests: shipped models, edited copies, mode classification."""

from __future__ import annotations

import copy
import tomllib
from pathlib import Path

import numpy as np
from scipy.optimize import linear_sum_assignment

from whirlmb.model import parse_model

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "studies" / "models"


def model_data(name: str) -> dict:
    """The parsed TOML of a shipped model, as a fresh dict to edit."""
    with open(MODELS / name, "rb") as handle:
        return copy.deepcopy(tomllib.load(handle))


def model_from(data: dict, name: str = "<test>"):
    return parse_model(data, name)


def offset_tilted_blade():
    """The rotating blade with its root off the axis (like a hinge offset) and a tilted spin
    axis: every harmonic of the coupled terms present (full coupling)."""
    data = model_data("rotating-blade.toml")
    rotor = data["rotors"][0]
    rotor["nodes"]["root"] = [0.2, 0.0, 0.0]
    rotor["axis"] = [0.2, 0.1, 1.0]
    return model_from(data)


def direction_fraction(shape: np.ndarray, labels, dofs) -> float:
    """Share of |shape|² on the reduced DOFs whose label ends in one of ``dofs``."""
    weights = np.abs(shape) ** 2
    mask = np.array([label.rsplit(".", 1)[1] in dofs for label in labels])
    return float(weights[mask].sum() / weights.sum())


def random_rotation(seed: int) -> np.ndarray:
    q, r = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    return q if np.linalg.det(q) > 0 else -q


def matched_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Largest distance after optimal one-to-one matching of two sets of complex values."""
    cost = np.abs(a[:, None] - b[None, :])
    rows, cols = linear_sum_assignment(cost)
    return float(cost[rows, cols].max())
