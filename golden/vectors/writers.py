# SPDX-License-Identifier: MIT
"""File formats of a vector set, each rendered to bytes (deterministic: no time, no path).

- ``inputs.mem`` / ``expected.mem``: ``$readmemh`` text, one hex word per line (fixed width,
  ``hex_digits`` of the layout), after ONE ``//`` header line; line L+1 holds vector L.
- ``inputs.coe`` / ``expected.coe``: Vivado Block Memory Generator ``.coe`` (radix 16),
  a ``;`` header line, then one word per line, ``,`` after each but the last (``;``).
- ``vectors.h``: C header: counts, field index macros, hashes, and two ``const`` arrays of
  field values (raw, sign-extended) for the PS test program.
- ``vectors.csv``: ``index``, then every field; fixed-point fields as real value and
  ``<name>_raw`` (DESIGN.md's CSV contract), codes and flags as integers.
- ``vectors.npz``: ``inputs`` / ``expected`` int64 arrays of field values, ``input_fields`` /
  ``expected_fields`` names (written with a fixed zip timestamp, so its hash is stable).

The header line of the text files carries the set's identity (spec and config SHA-256)
so that ``verify`` can tell a manifest that belongs to another config.
"""

from __future__ import annotations

import hashlib
import io
import zipfile

import numpy as np

from octofuzz.golden.names import clean_identifier, raw_name
from octofuzz.golden.vectors.layout import Field, WordLayout
from octofuzz.golden.vectors.sets import VectorSet

__all__ = [
    "FORMAT_VERSION",
    "FILE_NAMES",
    "FILE_FORMATS",
    "identity_line",
    "render_mem",
    "render_coe",
    "render_c_header",
    "render_csv",
    "render_npz",
    "render_all",
]

FORMAT_VERSION = 1
#: What each file is for (recorded in the manifest).
FILE_FORMATS = {
    "inputs.mem": "$readmemh hex words, one per line after one // header line",
    "expected.mem": "$readmemh hex words, one per line after one // header line",
    "inputs.coe": "Vivado Block Memory Generator .coe, radix 16",
    "expected.coe": "Vivado Block Memory Generator .coe, radix 16",
    "vectors.h": "C header: field values per vector (raw integers)",
    "vectors.csv": "CSV: index, fields (fixed point: real value and <name>_raw)",
    "vectors.npz": "numpy .npz: inputs, expected (int64), input_fields, expected_fields",
}
FILE_NAMES = (
    "inputs.mem",
    "expected.mem",
    "inputs.coe",
    "expected.coe",
    "vectors.h",
    "vectors.csv",
    "vectors.npz",
)


def identity_line(vs: VectorSet) -> str:
    """``octofuzz vectors 1 | set S | kind K | spec N sha256 H | config N sha256 H``."""
    spec = f"spec {vs.spec['name']} sha256 {vs.spec['sha256']}"
    config = (
        f"config {vs.config['name']} sha256 {vs.config['sha256']}" if vs.config else "config none"
    )
    head = f"octofuzz vectors {FORMAT_VERSION} | set {vs.name} | kind {vs.params.kind}"
    return f"{head} | {spec} | {config}"


def _words_hex(layout: WordLayout, values: np.ndarray) -> list[str]:
    digits = layout.hex_digits
    return [format(w, f"0{digits}x") for w in layout.pack(values)]


def _which(vs: VectorSet, stream: str) -> tuple[WordLayout, np.ndarray]:
    if stream == "inputs":
        return vs.input_layout, vs.inputs_raw
    return vs.expected_layout, vs.expected_raw


def render_mem(vs: VectorSet, stream: str) -> bytes:
    """``inputs.mem`` or ``expected.mem`` (``stream`` = ``inputs`` | ``expected``)."""
    layout, values = _which(vs, stream)
    head = (
        f"// {identity_line(vs)} | {stream}: {vs.count} words x {layout.width} bits,"
        f" LSB first: {layout.describe()}\n"
    )
    return (head + "".join(w + "\n" for w in _words_hex(layout, values))).encode()


def render_coe(vs: VectorSet, stream: str) -> bytes:
    """``inputs.coe`` or ``expected.coe`` for the Block Memory Generator (width = layout)."""
    layout, values = _which(vs, stream)
    words = _words_hex(layout, values)
    lines = [
        f"; {identity_line(vs)} | {stream}: {vs.count} words x {layout.width} bits,"
        f" LSB first: {layout.describe()}",
        "memory_initialization_radix=16;",
        "memory_initialization_vector=",
    ]
    lines += [w + ("," if i + 1 < len(words) else ";") for i, w in enumerate(words)]
    return ("\n".join(lines) + "\n").encode()


def _c_ident(name: str) -> str:
    """``name`` as an upper-case C macro part (a leading digit kept: it follows a prefix)."""
    return clean_identifier(name, digit_first=True).upper()


def _c_type(layouts: tuple[WordLayout, ...]) -> str:
    fits32 = all(
        (f.width <= 32 if f.signed else f.width <= 31) for lay in layouts for f in lay.fields
    )
    return "int32_t" if fits32 else "int64_t"


def _c_rows(values: np.ndarray, suffix: str) -> list[str]:
    return ["    {" + ", ".join(f"{int(v)}{suffix}" for v in row) + "}," for row in values.tolist()]


def render_c_header(vs: VectorSet, expected_mem_sha256: str) -> bytes:
    """``vectors.h``: ``octofuzz_vec_input[COUNT][N_INPUTS]``, ``octofuzz_vec_expected[...]``."""
    ctype = _c_type((vs.input_layout, vs.expected_layout))
    suffix = "" if ctype == "int32_t" else "LL"
    n_in, n_exp = len(vs.input_layout.fields), len(vs.expected_layout.fields)
    lines = [
        f"/* {identity_line(vs)} */",
        "/* Generated by octofuzz vectors; do not edit. Field values are raw integers",
        "   (fixed-point words in their Q format, sign-extended; codes and flags as is). */",
        "#ifndef OCTOFUZZ_VECTORS_H",
        "#define OCTOFUZZ_VECTORS_H",
        "",
        "#include <stdint.h>",
        "",
        "#if defined(__GNUC__)",
        "#define OCTOFUZZ_VEC_UNUSED __attribute__((unused))",
        "#else",
        "#define OCTOFUZZ_VEC_UNUSED",
        "#endif",
        "",
        f"#define OCTOFUZZ_VEC_KIND_{_c_ident(vs.params.kind)} 1",
        f'#define OCTOFUZZ_VEC_SET_NAME "{vs.name}"',
        f'#define OCTOFUZZ_VEC_SPEC_SHA256 "{vs.spec["sha256"]}"',
        f'#define OCTOFUZZ_VEC_CONFIG_SHA256 "{vs.config["sha256"] if vs.config else ""}"',
        "/* First 32 bits of SHA-256(expected.mem): the self-test's VECTORS_ID register. */",
        f"#define OCTOFUZZ_VEC_EXPECTED_ID 0x{expected_mem_sha256[:8]}u",
        f"#define OCTOFUZZ_VEC_COUNT {vs.count}u",
        f"#define OCTOFUZZ_VEC_N_INPUTS {n_in}u",
        f"#define OCTOFUZZ_VEC_N_EXPECTED {n_exp}u",
        "",
    ]
    for prefix, layout in (("IN", vs.input_layout), ("EXP", vs.expected_layout)):
        for k, f in enumerate(layout.fields):
            note = f" /* {f.width} bits{', ' + f.q if f.q else ''} */"
            lines.append(f"#define OCTOFUZZ_VEC_{prefix}_{_c_ident(f.name)} {k}u{note}")
        lines.append("")
    lines.append(f"typedef {ctype} octofuzz_vec_value_t;")
    lines.append("")
    for cname, layout in (("input", vs.input_layout), ("expected", vs.expected_layout)):
        names = ", ".join(f'"{f.name}"' for f in layout.fields)
        size = len(layout.fields)
        lines.append(
            f"static const char *const octofuzz_vec_{cname}_names[{size}] OCTOFUZZ_VEC_UNUSED"
            f" = {{{names}}};"
        )
    lines.append("")
    lines.append(
        "static const octofuzz_vec_value_t "
        "octofuzz_vec_input[OCTOFUZZ_VEC_COUNT][OCTOFUZZ_VEC_N_INPUTS] OCTOFUZZ_VEC_UNUSED = {"
    )
    lines += _c_rows(vs.inputs_raw, suffix)
    lines.append("};")
    lines.append("")
    lines.append(
        "static const octofuzz_vec_value_t "
        "octofuzz_vec_expected[OCTOFUZZ_VEC_COUNT][OCTOFUZZ_VEC_N_EXPECTED]"
        " OCTOFUZZ_VEC_UNUSED = {"
    )
    lines += _c_rows(vs.expected_raw, suffix)
    lines.append("};")
    lines.append("")
    lines.append("#endif /* OCTOFUZZ_VECTORS_H */")
    return ("\n".join(lines) + "\n").encode()


def _csv_columns(
    fields: tuple[Field, ...], values: np.ndarray
) -> tuple[list[str], list[list[str]]]:
    names, cols = [], []
    for k, f in enumerate(fields):
        raw = values[:, k].tolist()
        if f.q:
            scale = float(1 << f.frac_bits)
            names += [f.name, raw_name(f.name)]
            cols += [[repr(v / scale) for v in raw], [str(v) for v in raw]]
        else:
            names.append(f.name)
            cols.append([str(v) for v in raw])
    return names, cols


def _ternary_columns(vs: VectorSet) -> tuple[list[str], list[list[str]]]:
    """Hopfield: the packed 2-bit codes of ``vector`` and ``state`` as -1/0/1 columns."""
    from octofuzz.golden.hopfield import decode_ternary_codes

    n = vs.input_layout.fields[0].width // 2
    x, _ = decode_ternary_codes(vs.inputs_raw[:, 0].tolist(), n)
    s, _ = decode_ternary_codes(vs.expected_raw[:, 0].tolist(), n)
    names = [f"x{i}" for i in range(n)] + [f"s{i}" for i in range(n)]
    cols = [[str(v) for v in x[:, i]] for i in range(n)]
    cols += [[str(v) for v in s[:, i]] for i in range(n)]
    return names, cols


def render_csv(vs: VectorSet) -> bytes:
    """``vectors.csv``: one header row, one row per vector."""
    names_in, cols_in = _csv_columns(vs.input_layout.fields, vs.inputs_raw)
    names_exp, cols_exp = _csv_columns(vs.expected_layout.fields, vs.expected_raw)
    names = ["index", *names_in, *names_exp]
    cols = [[str(i) for i in range(vs.count)], *cols_in, *cols_exp]
    if vs.params.kind == "hopfield":
        extra_names, extra_cols = _ternary_columns(vs)
        names += extra_names
        cols += extra_cols
    rows = [",".join(names)] + [",".join(row) for row in zip(*cols, strict=True)]
    return ("\n".join(rows) + "\n").encode()


def _npy_bytes(array: np.ndarray) -> bytes:
    buf = io.BytesIO()
    np.lib.format.write_array(buf, np.ascontiguousarray(array), allow_pickle=False)
    return buf.getvalue()


def render_npz(vs: VectorSet) -> bytes:
    """``vectors.npz`` (loadable with ``numpy.load``), byte-identical between runs."""
    arrays = {
        "inputs": vs.inputs_raw.astype(np.int64),
        "expected": vs.expected_raw.astype(np.int64),
        "input_fields": np.array(vs.input_layout.names, dtype=str),
        "expected_fields": np.array(vs.expected_layout.names, dtype=str),
    }
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for key, arr in arrays.items():
            info = zipfile.ZipInfo(f"{key}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            zf.writestr(info, _npy_bytes(arr))
    return buf.getvalue()


def render_all(vs: VectorSet) -> dict[str, bytes]:
    """Every file of the set (without the manifest), by file name."""
    files = {
        "inputs.mem": render_mem(vs, "inputs"),
        "expected.mem": render_mem(vs, "expected"),
        "inputs.coe": render_coe(vs, "inputs"),
        "expected.coe": render_coe(vs, "expected"),
    }
    files["vectors.h"] = render_c_header(vs, hashlib.sha256(files["expected.mem"]).hexdigest())
    files["vectors.csv"] = render_csv(vs)
    files["vectors.npz"] = render_npz(vs)
    assert tuple(files) == FILE_NAMES
    return files
