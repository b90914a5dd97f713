"""The report's sections, one module per paper section (and per extension).

Each module exposes ``TITLE``, ``comparisons()``, ``errata()``,
``assumptions()`` and ``figures()`` (and optionally ``tables()``, for
kinsym-only results):

- :mod:`.fourbar`: Sec. 2, the steering four-bar (Table 1, Fahey & Huston);
- :mod:`.focal`: Sec. 3, the focal six-bar;
- :mod:`.spherical`: Sec. 4, the spherical drive (Tables 2 and 3);
- :mod:`.refine`: beyond the paper, structural optima and convergence;
- :mod:`.charts`: beyond the paper, design charts;
- :mod:`.design`: beyond the paper, ``kinsym design`` for a stated vehicle.

The sections present; the numbers they set beside the paper's are computed
by the domain (the audits of :mod:`kinsym.paper`, the section packages).
They import the domain packages and plotting; no domain module imports
them.
"""
