"""Shared fixtures of the Python package's tests."""
import os

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


@pytest.fixture
def repo():
    """The repository's root folder."""
    return REPO
