"""The smc method: sequential Monte Carlo over growing routes with pruning and resampling.

:mod:`.population` runs one population, :mod:`.pruning` and :mod:`.forcing` decide which
moves can still be completed (compiled with numba), :mod:`.proofs` proves dead ends by search.
"""
