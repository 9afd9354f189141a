"""Nonlinear vehicle models; each defines its states, inputs, outputs and compiled right-hand side."""
