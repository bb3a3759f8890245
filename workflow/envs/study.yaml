# Rules design, simulate, gather, history, sobol, morris, robust, surrogate and
# critical_speed: the simulator,
# the study tables and SALib. The project itself is installed by study.post-deploy.sh
# (see there why not here).
# Every rule's environment carries the simulator's stack, because `import corrugation`
# loads it; the lower bounds are pyproject.toml's.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python >=3.11
  - pip
  - setuptools >=68
  - wheel
  - numpy >=1.26
  - scipy >=1.11
  - numba >=0.59
  - pandas >=2.1
  - pyarrow >=14
  - salib >=1.5
  - openturns >=1.24
  - pyyaml >=6.0
  - jsonschema >=4.20  # load_study validates the config in the scripts
