"""Builders every test directory may use."""

from __future__ import annotations

import copy

import pytest

from corrugation.study.load import load_study
from corrugation.study.spec import StudySpec


@pytest.fixture
def study_spec():
    """`build(config) -> StudySpec`: a config dict, as a YAML file would give it,
    through `load_study` (schema, checks, construction); the dict itself is left as
    it was."""

    def build(config: dict) -> StudySpec:
        return load_study(copy.deepcopy(config))

    return build
