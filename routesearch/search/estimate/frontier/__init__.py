"""The frontier method: frontier dynamic programming over a vertex order, thinned to a budget.

:mod:`.kernel` holds the compiled passes and the thinning, :mod:`.plan` the vertex order and
per-step bookkeeping, :mod:`.guide` the fitted guess of each state's completions,
:mod:`.transitivity` the proof that a graph is vertex-transitive, and :mod:`.setup` what runs
once before the batches (the exact-count probe, the guide's pilot, the symmetry race).
"""
