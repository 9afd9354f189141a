"""Matplotlib figures (imported lazily: ``import vdyn`` does not load matplotlib)."""
