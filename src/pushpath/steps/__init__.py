"""One module or package per notebook of the pipeline: everything a notebook computes and writes.

Each has ``run(config_or_family, out, ...)``, which does the step's computation,
writes its tables, data and metrics through ``out`` (:class:`pushpath.results.Results`) and
returns a small dataclass of what the notebook shows, and ``figures(out)``, which draws
every figure of the step only from the files ``run`` wrote under ``out.root``.

- :mod:`.parameters`: notebook 00, the study's parameter tables beside the composed config;
- :mod:`.evolution`: notebook 01, support models, push-and-roll, the hybrid model, objects;
- :mod:`.density`: notebook 02, the density push experiment;
- :mod:`.rbfn`: notebook 03, the RBFN simulator, its baselines and the reward scales;
- :mod:`.learning`: notebooks 04 (REINFORCE) and 05 (NAC), one module parameterised by agent;
- :mod:`.comparison`: notebook 06, episodes before learned, the claims' tests, transfer;
- :mod:`.robustness`: notebook 07, how far the conclusions carry.

The larger steps (:mod:`.evolution`, :mod:`.comparison`, :mod:`.robustness`) are packages
with the same parts, one module each: the compute-and-write (``step.py``: ``run``), the
tables it builds, the generated text (``text.py``), the figures (``plots.py``: ``figures``);
the package re-exports ``run``, ``figures`` and the names its notebook and tests use.

Import the step you need (``from pushpath.steps import density``); this package
imports none of them.
"""
