"""Shared fixtures: the CLI and the shipped configs (from ctest's environment), a work folder."""
import os

import pytest


@pytest.fixture(scope="session")
def cli():
    return os.environ["PASSIVEARM_CLI"]


@pytest.fixture(scope="session")
def configs():
    return os.environ["PASSIVEARM_CONFIGS"]


@pytest.fixture(scope="session")
def source_dir():
    return os.environ["PASSIVEARM_SOURCE_DIR"]
