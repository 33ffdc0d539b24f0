# SPDX-License-Identifier: MIT
"""Names of generated artefacts: the one identifier cleaner and the naming policy.

A spec's variable names become CSV columns (``octofuzz eval``, ``vectors.csv``, closed-loop
logs), SystemVerilog ports (``s_<input>``, ``m_<output>``, ``m_<input>_saturated``), C
macros (``OCTOFUZZ_VEC_IN_<NAME>``, registers ``IN_<NAME>``, ``OUT_<NAME>``, flag fields
``<NAME>_SATURATED``) and Python attributes (``core.m_<output>``). The names generated from
a variable are defined here (:func:`saturated_name`, :func:`raw_name`,
:func:`input_raw_name`, :data:`NO_RULE_FIRED`) and used by the code that generates them, so
:func:`check_variable_names` sees exactly what will be generated. It refuses, when the spec
is loaded (docs/spec-format.md, "Names"):

- a name equal to one generated from another variable (``a_saturated`` beside ``a``,
  ``y_raw`` beside output ``y``) or to a fixed generated name (``no_rule_fired``, the
  handshake ports ``valid`` / ``ready``, ``clk`` / ``rst``, the ``index`` and ``t_s`` columns);
- two names equal except for case (C macros are upper case: ``x`` and ``X`` would redefine
  each other);
- reserved words of SystemVerilog (IEEE 1800-2017 Annex B), C (C23) and Python.
"""

from __future__ import annotations

import keyword
from collections.abc import Sequence

from octofuzz.golden.errors import SpecError

__all__ = [
    "NO_RULE_FIRED",
    "FIXED_NAMES",
    "RESERVED_WORDS",
    "SV_KEYWORDS",
    "saturated_name",
    "raw_name",
    "input_raw_name",
    "generated_names",
    "clean_identifier",
    "check_variable_names",
]

#: CSV column / payload field / port suffix of the flag "no rule fired".
NO_RULE_FIRED = "no_rule_fired"

#: Names generated beside the variables' own, with what generates them.
FIXED_NAMES: dict[str, str] = {
    NO_RULE_FIRED: "the no-rule-fired flag (CSV column, port m_no_rule_fired)",
    "valid": "a stream handshake port (s_valid, m_valid)",
    "ready": "a stream handshake port (s_ready, m_ready)",
    "clk": "the clock port",
    "rst": "the reset port",
    "index": "the vector index column of vectors.csv",
    "t_s": "the time column of the closed-loop log",
}


def saturated_name(input_name: str) -> str:
    """Flag raised when ``input_name`` was clamped (CSV column, payload field, port suffix)."""
    return f"{input_name}_saturated"


def raw_name(name: str) -> str:
    """Raw integer word of a variable (``eval --fixed`` and ``vectors.csv`` column)."""
    return f"{name}_raw"


def input_raw_name(input_name: str) -> str:
    """Raw input word in the closed-loop log (beside the outputs' ``<output>_raw``)."""
    return f"{input_name}_in_raw"


def generated_names(name: str, kind: str) -> dict[str, str]:
    """Names generated from variable ``name`` (``kind`` ``"input"`` or ``"output"``), with
    what each one is."""
    if kind == "input":
        return {
            saturated_name(name): "its saturation flag",
            raw_name(name): "its raw-word column",
            input_raw_name(name): "its raw-word column in the closed-loop log",
        }
    return {raw_name(name): "its raw-word column"}


_SYSTEMVERILOG = """
accept_on alias always always_comb always_ff always_latch and assert assign assume automatic
before begin bind bins binsof bit break buf bufif0 bufif1 byte case casex casez cell chandle
checker class clocking cmos config const constraint context continue cover covergroup
coverpoint cross deassign default defparam design disable dist do edge else end endcase
endchecker endclass endclocking endconfig endfunction endgenerate endgroup endinterface
endmodule endpackage endprimitive endprogram endproperty endspecify endsequence endtable
endtask enum event eventually expect export extends extern final first_match for force
foreach forever fork forkjoin function generate genvar global highz0 highz1 if iff ifnone
ignore_bins illegal_bins implements implies import incdir include initial inout input inside
instance int integer interconnect interface intersect join join_any join_none large let
liblist library local localparam logic longint macromodule matches medium modport module
nand negedge nettype new nexttime nmos nor noshowcancelled not notif0 notif1 null or output
package packed parameter pmos posedge primitive priority program property protected pull0
pull1 pulldown pullup pulsestyle_ondetect pulsestyle_onevent pure rand randc randcase
randsequence rcmos real realtime ref reg reject_on release repeat restrict return rnmos
rpmos rtran rtranif0 rtranif1 s_always s_eventually s_nexttime s_until s_until_with
scalared sequence shortint shortreal showcancelled signed small soft solve specify specparam
static string strong strong0 strong1 struct super supply0 supply1 sync_accept_on
sync_reject_on table tagged task this throughout time timeprecision timeunit tran tranif0
tranif1 tri tri0 tri1 triand trior trireg type typedef union unique unique0 unsigned until
until_with untyped use uwire var vectored virtual void wait wait_order wand weak weak0 weak1
while wildcard wire with within wor xnor xor
"""
_C = """
alignas alignof auto bool break case char const constexpr continue default do double else
enum extern false float for goto if inline int long nullptr register restrict return short
signed sizeof static static_assert struct switch thread_local true typedef typeof
typeof_unqual union unsigned void volatile while _Alignas _Alignof _Atomic _BitInt _Bool
_Complex _Decimal128 _Decimal32 _Decimal64 _Generic _Imaginary _Noreturn _Static_assert
_Thread_local
"""

#: IEEE 1800-2017 Annex B reserved keywords (a port named like one cannot be used from SV).
SV_KEYWORDS = frozenset(_SYSTEMVERILOG.split())
#: Reserved word -> the languages that reserve it (exact case: all three are case-sensitive).
RESERVED_WORDS: dict[str, str] = {}
for _lang, _words in (
    ("SystemVerilog", sorted(SV_KEYWORDS)),
    ("C", _C.split()),
    ("Python", keyword.kwlist),
):
    for _word in _words:
        RESERVED_WORDS[_word] = (
            f"{RESERVED_WORDS[_word]}, {_lang}" if _word in RESERVED_WORDS else _lang
        )
del _lang, _words, _word


_IDENTIFIER_CHARS = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_")


def clean_identifier(text: str, *, keep: str = "", digit_first: bool = False) -> str:
    """``text`` as an ASCII identifier: every character other than ``A-Z a-z 0-9 _`` (and
    those in ``keep``) becomes ``_``; a leading digit gets a ``_`` before it (unless
    ``digit_first``: file and config names); ``""`` -> ``_``.

    The one cleaner for module names, C macros, file names and ``.fis`` names.
    """
    allowed = _IDENTIFIER_CHARS | set(keep)
    name = "".join(ch if ch in allowed else "_" for ch in text)
    if not name or (name[0].isdigit() and not digit_first):
        name = "_" + name
    return name


def check_variable_names(label: str, variables: Sequence[tuple[str, str, str]]) -> None:
    """Refuse names that break a generated artefact; ``variables`` are ``(field, name,
    kind)`` in spec order. :class:`SpecError` ``LABEL: FIELD: reason`` names both names."""
    # lower-case name -> (name, what it is, field of the variable it comes from or "")
    taken = {fixed.lower(): (fixed, what, "") for fixed, what in FIXED_NAMES.items()}
    for field, name, kind in variables:
        if name in RESERVED_WORDS:
            raise SpecError(
                f"{label}: {field}: {name!r} is a reserved word of {RESERVED_WORDS[name]}"
            )
        mine = {name: "", **generated_names(name, kind)}
        for gen, what in mine.items():
            if gen.lower() not in taken:
                continue
            other, other_what, owner = taken[gen.lower()]
            subject = repr(name) if gen == name else f"{name!r} generates {gen!r} ({what}), which"
            case = "" if other == gen else " (equal except for case: C macros are upper case)"
            if not owner:
                where = f"the generated name {other!r}{case}: {other_what}"
            elif not other_what:
                where = f"{owner} {other!r}{case}"
            else:
                where = f"{other!r}{case}, {other_what} of {owner}"
            raise SpecError(f"{label}: {field}: {subject} clashes with {where}")
        for gen, what in mine.items():
            taken[gen.lower()] = (gen, what, field if gen == name else f"{field} {name!r}")
