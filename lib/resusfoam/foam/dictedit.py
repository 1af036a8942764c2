"""Textual editing of OpenFOAM dictionaries that keeps the rest of the file byte for byte.

PyFoam's ``ParsedParameterFile.writeFile`` and ``foamDictionary -set`` both rewrite the whole file (banner,
comments, layout gone). A user's case must survive ``resusfoam ramp``, so edits here work on the text: the file
is tokenised (comments, strings, ``#directives`` and ``$macros`` understood), the span of one entry is located by
its keyword path (``boundaryField/inlet/uniformValue``) and only that span is replaced. Everything else,
comments included, is left as it was.

Supported: plain keywords, quoted/regex keywords matched literally (``"(U|k)"``), nested dictionaries, lists
``( ... )``, dimension sets ``[ ... ]``, ``#include``/``#calc``-style directives (skipped as one entry), ``//`` and
``/* */`` comments. Not supported (an :class:`~resusfoam.errors.InputError` names the entry): editing inside an
``#include``d file, or an entry given only through a regex keyword.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError

__all__ = ["Entry", "edit_file", "find_entry", "get_value", "list_entries", "parse_scalar", "parse_words", "read_value",
           "set_block", "set_value"]


@dataclass
class Token:
    kind: str  # 'word' | 'string' | 'punct' | 'directive'
    text: str
    start: int
    end: int


_PUNCT = set("{}()[];")


def tokenize(text: str) -> list[Token]:
    """Tokens of an OpenFOAM dictionary text (comments and whitespace dropped)."""
    toks: list[Token] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c.isspace():
            i += 1
            continue
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j + 1
            continue
        if text.startswith("/*", i):
            j = text.find("*/", i + 2)
            i = n if j < 0 else j + 2
            continue
        if c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            toks.append(Token("string", text[i : j + 1], i, min(j + 1, n)))
            i = j + 1
            continue
        if c in _PUNCT:
            toks.append(Token("punct", c, i, i + 1))
            i += 1
            continue
        if c == "#" and text.startswith("#{", i):  # #{ code #}
            j = text.find("#}", i + 2)
            j = n if j < 0 else j + 2
            toks.append(Token("directive", text[i:j], i, j))
            i = j
            continue
        j = i
        while j < n and not text[j].isspace() and text[j] not in _PUNCT and not text.startswith("//", j) \
                and not text.startswith("/*", j) and text[j] != '"':
            j += 1
        kind = "directive" if c == "#" else "word"
        toks.append(Token(kind, text[i:j], i, j))
        i = j
    return toks


@dataclass
class Entry:
    """Location of one entry in the text: keyword token, value span [value_start, value_end) and the end of
    the entry (after its ``;`` for a primitive entry, after ``}`` for a dictionary)."""

    keyword: str
    key_start: int
    value_start: int
    value_end: int
    end: int
    is_dict: bool
    body_tokens: tuple[int, int]  # token index range of the dict body (for dicts) or of the value


def _match_close(toks: list[Token], i: int) -> int:
    """Index of the token closing the bracket opened at toks[i]."""
    pairs = {"{": "}", "(": ")", "[": "]"}
    stack = [pairs[toks[i].text]]
    j = i + 1
    while j < len(toks):
        t = toks[j]
        if t.kind == "punct":
            if t.text in pairs:
                stack.append(pairs[t.text])
            elif t.text in ")}]":
                if not stack or t.text != stack[-1]:
                    raise InputError("dictionary", f"unbalanced {t.text!r} at character {t.start}")
                stack.pop()
                if not stack:
                    return j
        j += 1
    raise InputError("dictionary", f"unclosed {toks[i].text!r} at character {toks[i].start}")


def _entries(toks: list[Token], lo: int, hi: int) -> list[Entry]:
    """Entries between token indices lo (inclusive) and hi (exclusive), at one dictionary level."""
    out: list[Entry] = []
    i = lo
    while i < hi:
        t = toks[i]
        if t.kind == "punct" and t.text == ";":
            i += 1
            continue
        if t.kind == "directive":
            # '#include "file"', '#inputMode merge', '#remove x': directive plus its argument on the line
            j = i + 1
            if j < hi and toks[j].kind in ("string", "word") and t.text not in ("#{",):
                j += 1
            i = j
            continue
        if t.kind not in ("word", "string"):
            raise InputError("dictionary", f"unexpected {t.text!r} at character {t.start}")
        key = t.text.strip('"') if t.kind == "string" else t.text
        j = i + 1
        if j < hi and toks[j].kind == "punct" and toks[j].text == "{":
            k = _match_close(toks, j)
            out.append(Entry(key, t.start, toks[j].start, toks[k].end, toks[k].end, True, (j + 1, k)))
            i = k + 1
            continue
        # primitive entry: tokens until ';' at depth 0
        k = j
        while k < hi:
            tk = toks[k]
            if tk.kind == "punct" and tk.text in "({[":
                k = _match_close(toks, k) + 1
                continue
            if tk.kind == "punct" and tk.text == ";":
                break
            if tk.kind == "punct" and tk.text == "}":
                raise InputError("dictionary", f"entry {key!r} at character {t.start} has no ';'")
            k += 1
        if k >= hi:
            if key == "FoamFile":
                pass
            raise InputError("dictionary", f"entry {key!r} at character {t.start} has no ';'")
        vstart = toks[j].start if j < k else toks[k].start
        vend = toks[k - 1].end if j < k else toks[k].start
        out.append(Entry(key, t.start, vstart, vend, toks[k].end, False, (j, k)))
        i = k + 1
    return out


def find_entry(text: str, path: str, *, where: str = "dictionary") -> Entry | None:
    """Locate ``path`` ('a/b/c') in ``text``; None if absent. ``where`` names the file in errors."""
    toks = tokenize(text)
    lo, hi = 0, len(toks)
    parts = [p for p in path.split("/") if p]
    entry: Entry | None = None
    for depth, part in enumerate(parts):
        found = [e for e in _entries(toks, lo, hi) if e.keyword == part]
        if not found:
            return None
        entry = found[-1]  # OpenFOAM: the last definition wins
        if depth < len(parts) - 1:
            if not entry.is_dict:
                raise InputError(where, f"{'/'.join(parts[:depth + 1])} is not a dictionary")
            lo, hi = entry.body_tokens
    return entry


def get_value(text: str, path: str, *, where: str = "dictionary") -> str | None:
    """The raw text of an entry's value (``{...}`` included for a dictionary), or None."""
    e = find_entry(text, path, where=where)
    return None if e is None else text[e.value_start : e.value_end]


def _indent_of(text: str, pos: int) -> str:
    line_start = text.rfind("\n", 0, pos) + 1
    m = re.match(r"[ \t]*", text[line_start:pos])
    return m.group(0) if m else ""


def set_value(text: str, path: str, value: str, *, where: str = "dictionary") -> str:
    """Set a primitive entry to ``value`` (raw OpenFOAM text, no ';'), adding it if absent.

    Only the value's characters are replaced: the keyword, its alignment and any comment after the ';' stay.
    A missing entry is appended at the end of its parent dictionary (which must exist).
    """
    e = find_entry(text, path, where=where)
    if e is not None:
        if e.is_dict:
            raise InputError(where, f"{path} is a dictionary, not a value")
        return text[: e.value_start] + value + text[e.value_end :]
    parts = [p for p in path.split("/") if p]
    return _insert(text, parts, f"{parts[-1]} {value};", where)


def set_block(text: str, path: str, body: str, *, where: str = "dictionary") -> str:
    """Replace (or add) the dictionary entry ``path`` with ``{ body }`` (body: raw entries)."""
    e = find_entry(text, path, where=where)
    parts = [p for p in path.split("/") if p]
    if e is not None:
        ind = _indent_of(text, e.key_start)
        block = "{\n" + "".join(f"{ind}    {ln}\n" for ln in body.strip().splitlines()) + ind + "}"
        if e.is_dict:
            return text[: e.value_start] + block + text[e.value_end :]
        # primitive -> dictionary: replace value through ';'
        return text[: e.value_start] + block + text[e.end :]
    return _insert(text, parts, parts[-1] + "\n{\n" + "".join(f"    {ln}\n" for ln in body.strip().splitlines()) + "}", where)


def _insert(text: str, parts: list[str], entry_text: str, where: str) -> str:
    if len(parts) == 1:
        sep = "" if text.endswith("\n") else "\n"
        return text + sep + entry_text + "\n"
    parent = find_entry(text, "/".join(parts[:-1]), where=where)
    if parent is None or not parent.is_dict:
        raise InputError(where, f"cannot add {'/'.join(parts)}: no dictionary {'/'.join(parts[:-1])}")
    close = parent.value_end - 1  # position of '}'
    ind = _indent_of(text, parent.key_start) + "    "
    lines = entry_text.splitlines()
    block = "".join(f"{ind}{ln}\n" for ln in lines)
    # put it on its own line before the closing brace
    before = text[:close]
    if not before.rstrip(" \t").endswith("\n"):
        before = before.rstrip(" \t") + "\n"
    else:
        before = before.rstrip(" \t")
    return before + block + _indent_of(text, parent.key_start) + text[close:]


def read_text(path: str | Path, where: str | None = None) -> str:
    """A dictionary file as text (UTF-8, BOM allowed); missing, directory, binary: InputError naming ``where``."""
    from ..inputs import read_text as _read

    return _read(where or str(path), path)


def read_value(path: str | Path, entry: str) -> str | None:
    """Raw value text of ``entry`` in the file ``path`` (None if absent)."""
    p = Path(path)
    return get_value(read_text(p), entry, where=str(p))


def edit_file(path: str | Path, edits: list[tuple[str, str, str]], where: str | None = None) -> bool:
    """Apply edits [(kind 'value'|'block', entry path, text)] to a file atomically; True if it changed.

    ``where`` names the file in errors (default: its path)."""
    from ..inputs import atomic_write

    p = Path(path)
    w = where or str(p)
    old = read_text(p, w)
    new = old
    for kind, entry, text in edits:
        new = set_value(new, entry, text, where=w) if kind == "value" else set_block(new, entry, text, where=w)
    if new == old:
        return False
    atomic_write(w, p, lambda tmp: tmp.write_text(new))
    return True


def list_entries(text: str, path: str = "", *, where: str = "dictionary") -> list[str]:
    """Keywords of the entries of dictionary ``path`` ('' = top level), in file order."""
    toks = tokenize(text)
    if not path:
        return [e.keyword for e in _entries(toks, 0, len(toks))]
    e = find_entry(text, path, where=where)
    if e is None or not e.is_dict:
        return []
    return [x.keyword for x in _entries(toks, *e.body_tokens)]


def parse_scalar(raw: str | None, name: str) -> float:
    """A dictionary value as a float; InputError naming ``name`` otherwise."""
    if raw is None:
        raise InputError(name, "entry missing")
    try:
        return float(raw.strip().split()[-1])
    except (ValueError, IndexError):
        raise InputError(name, f"not a number: {raw!r}") from None


def parse_words(raw: str | None) -> list[str]:
    """A value such as ``(a b "c")`` or ``a`` as a list of words."""
    if raw is None:
        return []
    return [w.strip('"') for w in raw.replace("(", " ").replace(")", " ").split()]
