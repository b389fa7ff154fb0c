"""The rotating-shaft study (studies/rotating_shaft.py, thesis §3.4.2): its convergence rows
show Floquet (Newmark) converging to Coleman's exact eigenpairs at second order, with zero
growth (the model is undamped and conservative). The model itself:
tests/validation/test_rotating_shaft.py."""

from studies import rotating_shaft
from whirlmb.model import load_model


def test_rotating_shaft_convergence_is_second_order():
    """One row at 250 rad/s, 200 and 400 steps per period: the residual against Coleman's
    eigenpairs falls 3–5× (Newmark: 4×) to below 0.02, and the growth is zero (1e-6 1/s)."""
    ((speed, steps, growth, fine_growth, residual, fine_residual),) = rotating_shaft.convergence(
        load_model(rotating_shaft.MODEL), speeds=(250.0,)
    )
    assert (speed, steps) == (250.0, rotating_shaft.STEPS)
    assert fine_residual < 0.02 and 3.0 < residual / fine_residual < 5.0
    assert abs(growth) < 1e-6 and abs(fine_growth) < 1e-6
