# SPDX-License-Identifier: MIT
"""The embedded energy harvester (paper section 5): model and plots."""
