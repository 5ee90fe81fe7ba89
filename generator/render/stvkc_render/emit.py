"""The Jinja2 environment of the renderer and the filters the templates format code with.

StrictUndefined turns a template typo into an error; trim_blocks/lstrip_blocks keep tags off the
emitted lines; keep_trailing_newline keeps every file ending in a newline.
"""

WIDTH = 100  # the repository's clang-format column limit


def _import_jinja2():
    try:
        import jinja2
    except ImportError:
        import sys
        raise SystemExit(
            f"stvkc_render: error: Jinja2 is not installed for {sys.executable}; install it "
            f"(apt-get install python3-jinja2 or pip install jinja2) or configure CMake with "
            f"-DPython3_EXECUTABLE=<a python3 that has it>") from None
    return jinja2


def environment(templates_dir):
    jinja2 = _import_jinja2()
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(templates_dir),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        autoescape=False,
    )
    env.filters["sum_lines"] = sum_lines
    env.filters["array_lines"] = array_lines
    return env


def _signed(term, first):
    """' + 1.5 * x' / ' - 1.5 * x' (or '1.5 * x' / '-1.5 * x' first) for a Term."""
    coef = term.coef
    neg = coef.startswith("-")
    mag = coef[1:] if neg else coef
    body = f"{mag} * {term.var}"
    if first:
        return ("-" if neg else "") + body
    return (" - " if neg else " + ") + body


def sum_lines(terms, lead, indent, tail=";", empty="Scalar(0)", extra=()):
    """`lead` followed by the sum of `terms` (and of the plain strings in `extra`, added first),
    wrapped at WIDTH with continuation lines indented by indent + 4. Returns the text without the
    first line's indentation (the template puts it)."""
    pieces = []
    for e in extra:
        pieces.append(e if not pieces else " + " + e)
    for t in terms:
        pieces.append(_signed(t, not pieces))
    if not pieces:
        pieces = [empty]
    lines, line, bare = [], " " * indent + lead, True
    for piece in pieces:
        if not bare and len(line) + len(piece) + len(tail) > WIDTH:
            lines.append(line)
            line = " " * (indent + 4) + piece.lstrip(" ")  # the operator starts the new line
        else:
            line += piece
        bare = False
    lines.append(line + tail)
    return "\n".join(lines)[indent:]


def array_lines(values, indent):
    """Comma-separated literals, as many per line as fit, every line indented. A list of lists is
    a table: each of its rows starts on a new line."""
    rows = values if values and isinstance(values[0], list) else [values]
    lines = []
    for row in rows:
        line = ""
        for v in row:
            piece = v + ","
            if line and len(line) + 1 + len(piece) > WIDTH - indent:
                lines.append(line)
                line = piece
            else:
                line = piece if not line else line + " " + piece
        if line:
            lines.append(line)
    return "\n".join(" " * indent + l for l in lines)
