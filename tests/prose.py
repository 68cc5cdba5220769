"""The numbers a page's prose quotes, and whether the page prints each one (tests/test_prose.py).

A page's prose may quote a number only if the page itself shows where it comes from:

* a number printed by one of its cells (text output, a stream, or an HTML table, as the executed notebook holds
  them), which rounds to the quoted one at the quoted digits (143.048 for "143.05"), or equals it in the other
  unit that the quoted unit names (``UNIT_SCALES``: a number quoted in mm printed in m, in per cent printed as a
  fraction);
* a literal of its code cells (an input the reader can see and change: a step of 0.05 km/h, a kick of 4 mm), in
  the same way;
* a number the paper prints, quoted with all the digits the paper prints (the registry's ``printed``, and the
  paper's inputs of ``test_registry.INPUTS``): "143.04812" is the paper's, "143.05" is ours and must be printed;
* a constant of the field (``CONSTANTS``), quoted as written there.

What counts as a quoted number: every numeral with a decimal point or an exponent (1.3, 2·10⁻⁴, 1e-5), in the
text and in its math; and every whole number that counts computed things (``COUNTED``: "59 of 67 steps",
"4961 points"), in the text and in the bodies of directives (exercises, solutions, admonitions, the glossary).
Not quoted: numbers in code spans and code blocks, in the targets of roles and links, in labels
and directive options, references (eq.(27), §5.1, Fig. 6, Table 2, chapter 5, section 7, Exercise 2), years
and indices.
"""
from __future__ import annotations

import html
import io
import math
import re
import tokenize
from dataclasses import dataclass

UNIT_SCALES = (
    (re.compile(r"\s?(%|per cent)"), (1.0, 1e2)),            # a fraction printed, quoted in per cent
    (re.compile(r"\s?µm\b"), (1.0, 1e3, 1e6)),               # printed in mm or m
    (re.compile(r"\s?mm\b"), (1.0, 1e3)),                    # printed in m
    (re.compile(r"\s?MN\b"), (1.0, 1e-6)),                   # printed in N
    (re.compile(r"\s?m\b(?!/)"), (1.0, 1e-3)),               # printed in mm
)
"""The unit changes under which a quoted number may equal a printed one, by the unit that follows the quoted
number: a number quoted with no unit, or with any other, must be printed as it is quoted."""

CONSTANTS = {
    "4.669": "Feigenbaum's δ, the limit ratio of a period-doubling cascade's intervals",
    "2.503": "Feigenbaum's α",
    "3.14": "π",
    "13.9266": "Sparrow's homoclinic value of Lorenz's r",
    "0.9056": "Lorenz's largest Lyapunov exponent (Sprott 2003)",
    "14.5723": "Lorenz's smallest Lyapunov exponent (Sprott 2003)",
    "9.81": "the acceleration of gravity, m/s²",
}
"""Numbers of nature or of the field that a page may quote without computing them."""

COUNTED = ("cycles", "cycle", "points", "point", "steps", "step", "maxima", "values", "flips", "folds", "pitchforks",
           "special points", "starts", "crossings", "speeds", "branches", "exercises", "rows", "solutions",
           "intervals", "members", "pages", "tests", "hits", "iterations", "evaluations", "integrations")
"""Nouns after which a whole number counts computed things (so must be printed like a decimal)."""

_SUPERSCRIPTS = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺", "0123456789-+")
_NUMBER = re.compile(
    r"(?<![\w.·])"                                  # not inside a word, an identifier or a longer number
    r"(?P<sign>[−-])?"
    r"(?:10(?P<power>[⁻⁺]?[⁰¹²³⁴⁵⁶⁷⁸⁹]+)|"         # 10⁻⁵
    r"(?P<mantissa>\d+(?:\.\d+)?)"
    r"(?:(?P<e>[eE][−+-]?\d+)|\s?[·×]\s?10(?P<sup>[⁻⁺]?[⁰¹²³⁴⁵⁶⁷⁸⁹]+))?)"
    r"(?![\w.]*\d)(?!\.\d)")
_REFERENCE = re.compile(r"(?:eqs?\.\s?\(?|§\s?|Fig(?:ure|s)?\.?\s|Table\s|[Cc]hapters?\s|[Ss]ections?\s|"
                        r"Exercises?\s|[Ss]tops?\s|[Ii]ssues?\s|#|Proposition\s|[Pp]art\s|[Cc]ase\s|ref\.\s?\[)$")
_ROLE = re.compile(r"\{(?P<name>[\w:-]+)\}`(?P<body>[^`]*)`")
_SHOWN_ROLES = ("term",)


@dataclass(frozen=True)
class Quoted:
    """A number quoted in prose: its text, value and half a unit of its last digit."""

    text: str
    value: float
    tolerance: float
    in_math: bool
    context: str
    scales: tuple = (1.0,)
    """The unit changes it may be printed under (``UNIT_SCALES``)."""

    def matches(self, number: float) -> bool:
        return any(abs(abs(number) * scale - abs(self.value)) <= self.tolerance * (1 + 1e-9)
                   and (number == 0 or self.value == 0 or math.copysign(1, number) == math.copysign(1, self.value))
                   for scale in self.scales)


def _scales(after: str) -> tuple:
    return next((scales for unit, scales in UNIT_SCALES if unit.match(after)), (1.0,))


def _value(match) -> tuple[float, float]:
    sign = -1.0 if match.group("sign") else 1.0
    if match.group("power"):
        exponent = int(match.group("power").translate(_SUPERSCRIPTS))
        return sign * 10.0 ** exponent, 0.05 * 10.0 ** exponent
    mantissa = match.group("mantissa")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    exponent = 0
    if match.group("e"):
        exponent = int(match.group("e")[1:].replace("−", "-"))
    elif match.group("sup"):
        exponent = int(match.group("sup").translate(_SUPERSCRIPTS))
    return sign * float(mantissa) * 10.0 ** exponent, 0.5 * 10.0 ** (exponent - decimals)


_FENCE = re.compile(r"^(?P<fence>`{3,}|~{3,})(?P<info>[^\n]*)\n(?P<body>.*?)^(?P=fence)[ \t]*$", flags=re.S | re.M)
_CODE_DIRECTIVES = ("code-block", "code", "code-cell", "literalinclude", "eval-rst", "raw")


def _fences(markdown: str) -> str:
    """``markdown`` without its code blocks, but with the bodies of its directives (exercises, solutions,
    admonitions, the glossary): those are prose, and their titles too, where a title is words (not a label)."""
    def kept(match) -> str:
        info = match.group("info").strip()
        directive = re.match(r"\{(?P<name>[\w:-]+)\}", info)
        if directive is None or directive.group("name") in _CODE_DIRECTIVES:
            return " "
        title = info[directive.end():].strip()
        return (title if " " in title else "") + "\n" + _fences(match.group("body"))
    return _FENCE.sub(kept, markdown)


def _strip(markdown: str) -> str:
    """The prose of a Markdown cell without what is not prose: code, role targets, links' targets, labels,
    directive lines and HTML tags."""
    text = _fences(markdown)
    text = re.sub(r"^\s*:[\w-]+:.*$", " ", text, flags=re.M)               # directive options
    text = re.sub(r"^\s*\(.*\)=\s*$", " ", text, flags=re.M)                # labels
    text = re.sub(r"^(#+\s*)[\d.]+[a-z]?\b", r"\1", text, flags=re.M)          # a heading's section number
    text = re.sub(r"`[^`]*`", lambda m: m.group(0) if m.start() and text[m.start() - 1] == "}" else " ", text)
    text = _ROLE.sub(lambda m: (re.sub(r"\s*<[^>]*>$", "", m.group("body")) if m.group("name") in _SHOWN_ROLES
                                else " "), text)
    text = re.sub(r"\]\([^)]*\)", "]", text)                                 # link targets
    text = re.sub(r"<[^>]+>", " ", text)
    return text


def _math_spans(text: str) -> list[tuple[int, int]]:
    return [m.span() for m in re.finditer(r"\$\$.*?\$\$|\$[^$]+\$", text, flags=re.S)]


def _counts(text: str, end: int) -> bool:
    after = text[end:end + 40].lstrip()
    after = re.sub(r"^(of \d+ |distinct |different |stable |unstable |settled |special |located )+", "", after)
    return any(re.match(rf"{noun}\b", after) for noun in COUNTED)


def quoted_numbers(markdown: str) -> list[Quoted]:
    """The numbers the prose of a Markdown cell quotes (module docstring)."""
    text = _strip(markdown)
    spans = _math_spans(text)
    found = []
    for match in _NUMBER.finditer(text):
        start, end = match.span()
        in_math = any(a <= start < b for a, b in spans)
        before = text[max(0, start - 20):start]
        decimal = match.group("power") or "." in match.group("mantissa") or match.group("e") or match.group("sup")
        if _REFERENCE.search(before) or re.search(r"[_^]\{?$|\\[a-z]+\{?$", before):
            continue
        if in_math and not decimal:
            continue
        if not decimal:
            whole = int(match.group("mantissa"))
            if (1800 <= whole <= 2030) or not _counts(text, end):
                continue
        value, tolerance = _value(match)
        found.append(Quoted(match.group(0), value, tolerance, in_math,
                            text[max(0, start - 40):end + 20].replace("\n", " "), _scales(text[end:end + 12])))
    return found


PRINTED = re.compile(r"-?\d+(?:\.\d+)?(?:[eE][+-]?\d+)?")
"""A number as ``plain_numerals`` writes it."""


def plain_numerals(text: str) -> str:
    """``text`` with its numbers written as Python writes them (2·10⁻⁴ as 2e-4, 10⁶ as 1e6, − as -)."""
    text = text.replace("−", "-")
    text = re.sub(r"(\d)\s?[·×]\s?10(?=[⁻⁺]?[⁰¹²³⁴⁵⁶⁷⁸⁹])", r"\1e", text)
    text = re.sub(r"(?<![\d.])10(?=[⁻⁺]?[⁰¹²³⁴⁵⁶⁷⁸⁹])", "1e", text)
    return text.translate(_SUPERSCRIPTS)


def printed_numbers(text: str) -> list[float]:
    """Every number in a text output, an HTML table or a code cell's printout."""
    return [float(t) for t in PRINTED.findall(plain_numerals(text))]


def output_text(output: dict) -> str:
    """The text a reader sees of one output of an executed cell (HTML tables without their tags, no scripts)."""
    if output.get("output_type") == "stream":
        return "" if output.get("name") == "stderr" else "".join(output.get("text", ""))
    data = output.get("data", {})
    if "text/html" in data:
        page = "".join(data["text/html"])
        page = re.sub(r"<(script|style)\b.*?</\1>", " ", page, flags=re.S)
        page = re.sub(r"data:[\w/+;,=-]+", " ", page)
        return html.unescape(re.sub(r"<[^>]+>", " ", page))
    if "text/markdown" in data:
        return "".join(data["text/markdown"])
    return "".join(data.get("text/plain", ""))


def code_literals(source: str) -> list[float]:
    """The numeric literals of a code cell (inputs the reader sees), without those of ``assert`` statements (an
    assert's number is an expectation: it binds nothing, and its own source must be a printout or the regression
    table)."""
    found = []
    try:
        tokens = list(tokenize.generate_tokens(io.StringIO(source).readline))
    except (tokenize.TokenError, IndentationError, SyntaxError):
        return printed_numbers(source)
    asserting = False
    for previous, token in zip([None] + tokens, tokens):
        if token.type == tokenize.NAME and (previous is None or previous.type in (tokenize.NEWLINE, tokenize.NL,
                                                                                   tokenize.INDENT, tokenize.DEDENT)):
            asserting = token.string == "assert"
        elif token.type == tokenize.NEWLINE:
            asserting = False
        elif token.type == tokenize.NUMBER and not asserting:
            try:
                found.append(float(token.string.replace("_", "")))
            except ValueError:
                continue
    return found + [-v for v in found]


def _normalised(text: str) -> str:
    return text.replace("−", "-").lstrip("+")


def verbatim(number: Quoted, allowed) -> bool:
    """Whether ``number`` is quoted exactly as one of ``allowed`` is written."""
    return _normalised(number.text) in {_normalised(a) for a in allowed}


def unbound(notebook: dict, allowed) -> list[Quoted]:
    """The numbers of an executed notebook's prose that nothing of the page accounts for, nor ``allowed`` (numbers
    quoted verbatim: the paper's printed strings and the constants)."""
    printed = []
    for cell in notebook["cells"]:
        if cell["cell_type"] != "code":
            continue
        printed += code_literals("".join(cell["source"]))
        for output in cell.get("outputs", []):
            printed += printed_numbers(output_text(output))
    missing = []
    for cell in notebook["cells"]:
        if cell["cell_type"] != "markdown":
            continue
        for number in quoted_numbers("".join(cell["source"])):
            if not verbatim(number, allowed) and not any(number.matches(p) for p in printed):
                missing.append(number)
    return missing
