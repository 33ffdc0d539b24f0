# SPDX-License-Identifier: MIT
"""A ``pynq`` driver class for an octofuzz core, used only where pynq is importable.

``bind(regmap)`` defines a ``pynq.DefaultIP`` subclass whose ``bindto`` is the VLNV Vivado gives
the core's AXI4-Lite top as a block-design module reference
(``xilinx.com:module_ref:<core>_axil:1.0``, as ``vivado/project.tcl`` adds it), so
``pynq.Overlay("octofuzz.bit")`` hands back an object with ``infer(...)``::

    from octofuzz.driver import register_map_for
    from octofuzz.driver.pynq_binding import bind

    bind(register_map_for("paper", "paper-q"))
    ol = pynq.Overlay("octofuzz.bit")
    ol.u_octofuzz_paper_q_axil.infer(dtheta=1.0, dphi=0.5)

``DefaultIP`` already has ``read(offset)`` / ``write(offset, value)``, so it is the driver's
MMIO object itself. pynq 4.0 needs numpy < 2: it lives on the board (or a side venv,
``make pynq-venv``), never in octofuzz's own venv.
"""

from __future__ import annotations

import importlib.util

from octofuzz.driver import FuzzyDriver

__all__ = ["available", "bind", "module_ref_vlnv"]


def available() -> bool:
    """True when ``pynq`` can be imported here."""
    return importlib.util.find_spec("pynq") is not None


def module_ref_vlnv(top: str) -> str:
    """The VLNV of a block-design module reference to ``top``."""
    return f"xilinx.com:module_ref:{top}:1.0"


def bind(regmap, *, vlnv: str | None = None, timeout: float = 1.0):
    """Define and register (pynq does it on class creation) the ``DefaultIP`` subclass of the
    core described by ``regmap``; returns the class."""
    from pynq import DefaultIP

    def __init__(self, description):
        DefaultIP.__init__(self, description)
        self.driver = FuzzyDriver(self, regmap, timeout=timeout)
        self.identity = self.driver.check_identity()

    def infer(self, **inputs):
        return self.driver.infer(**inputs)

    def infer_batch(self, rows):
        return self.driver.infer_batch(rows)

    name = "".join(part.capitalize() for part in regmap.core.split("_")) + "IP"
    return type(
        name,
        (DefaultIP,),
        {
            "bindto": [vlnv or module_ref_vlnv(f"{regmap.core}_axil")],
            "__init__": __init__,
            "infer": infer,
            "infer_batch": infer_batch,
            "__doc__": f"pynq driver of {regmap.core} (octofuzz.driver.FuzzyDriver).",
        },
    )
