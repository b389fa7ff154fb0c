"""The centrifugal study (studies/centrifugal.py) against Code_Aster SSLV104, the analytic axial displacement and thesis Fig. 2.3."""

import numpy as np


def test_centrifugal_study():
    from studies import centrifugal

    result = centrifugal.compute()
    np.testing.assert_allclose(result.tip_components, 8.4439e-3, rtol=1e-3)  # Code_Aster SSLV104
    np.testing.assert_allclose(result.axial, result.analytic, rtol=1e-3)
    assert np.all(result.axial_geometric < result.axial)  # thesis Fig. 2.3
