"""Derivations shipped with the package: expression tables (``*.json``) and
the kernels' generated numeric code (``fourbar_kernels.py`` for Sec. 2,
``design_kernels.py`` for the steering range), all
written by ``scripts/derive_shipped.py``."""
