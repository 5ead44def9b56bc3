"""Benchmarks: scripts that print their numbers and keep the last results in ``results/`` (committed).

``python -m validation.benchmarks`` runs them all (``make bench``); each also runs alone:
``python -m validation.benchmarks.bench_qdomain``, ``.bench_sim``, ``.bench_montecarlo``.
"""
