# SPDX-License-Identifier: MIT
"""Design-space exploration: config sweeps, budget search, quantisation reports."""
