import numpy as np
import pytest

import quadcopter as qc


@pytest.fixture
def model():
    return qc.NewtonEuler(qc.Params())


@pytest.fixture
def generic_state():
    return np.array([0.3, -0.2, 1.5, 0.4, -0.7, 0.2, 0.15, -0.25, 0.6, 0.8, -0.5, 1.2])
