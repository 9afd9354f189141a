"""Matplotlib figures (imported lazily: ``import vdyn`` does not load matplotlib)."""


def pyplot():
    """matplotlib.pyplot on the non-interactive Agg backend (files only, no display needed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
