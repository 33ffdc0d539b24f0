# SPDX-License-Identifier: MIT
"""Flight simulation: the octocopter plant and the closed loop around the cores."""
