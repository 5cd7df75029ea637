"""sheardem-plot: the paper's figures and the figure-data checks from sheardem's HDF5 outputs.

Reads only the documented layouts (docs/output-format.md, docs/spectrum.md, docs/theory.md, the
sweep description in docs/plots.md) and the `deck` attribute (TOML). Modules:
  h5io      readers (snapshot, spectrum, theory, sweep), deck parsing
  analysis  verdicts on the stage's anisotropy, theory validity, velocity profiles
  stage     `sheardem anisotropy` (the C++ estimator) for theory maps
  figures   one function per figure: PNG + JSON + verdict paragraph
  checks    the CI check of figure data
  cli       the command line (sheardem-plot SUBCOMMAND ...)
"""
