"""Reading a scene file safely into plain Python data.

This module owns the step from a path to plain data (dict, list, str, int, float, bool, None)
and nothing after it: it knows nothing of the scene's keys or of Taichi. Whatever the file
holds, ``read`` returns quickly with bounded memory or raises a SceneError whose message is
one short line naming the file, the dotted key where there is one, and what was expected:

- at most ``MAX_BYTES`` are read (never more than that plus one byte, so ``/dev/zero`` or a
  pipe cannot exhaust memory); a directory or an unreadable path is an error;
- the text must be UTF-8 (a UTF-8 byte-order mark is allowed) with no NUL byte and none of the
  control characters YAML forbids;
- YAML anchors and aliases (``&`` and ``*``) are rejected outright, which rules out the
  "billion laughs" expansion;
- a key may appear only once in a mapping;
- collections may nest at most ``MAX_DEPTH`` deep and the document may have at most
  ``MAX_NODES`` nodes; the document is built from the parser's events with an explicit stack,
  so deep nesting is rejected without recursion;
- only the standard tags (``!!str``, ``!!int``, ``!!float``, ``!!bool``, ``!!null``,
  ``!!seq``, ``!!map``) are allowed; timestamps, merge keys (``<<``) and ``=`` are plain text;
- numbers and booleans are read as in YAML 1.2: a plain (unquoted) ``1e-3``, ``1E5``,
  ``1.0e5`` or ``-.5`` is a float (YAML 1.1, which PyYAML implements, reads these as
  strings), and only ``true`` and ``false`` (also ``True``, ``TRUE``, ``False``, ``FALSE``)
  are booleans: ``yes``, ``no``, ``on`` and ``off`` are text, which a key that wants a
  boolean refuses. Integers stay ints and quoted scalars stay strings.
"""
from __future__ import annotations

import os
import re
import reprlib
import stat
from pathlib import Path
from typing import Any

import yaml
from yaml.events import (AliasEvent, MappingEndEvent, MappingStartEvent, ScalarEvent,
                         SequenceEndEvent, SequenceStartEvent, StreamEndEvent)
from yaml.nodes import ScalarNode

from ..core.errors import SceneError

MAX_BYTES = 1 << 20          # 1 MiB; the shipped scenes are about 1 kB
MAX_DEPTH = 32               # nested collections; the shipped scenes nest 5 deep
MAX_NODES = 100_000          # scalars and collections in the whole document

_TAG = "tag:yaml.org,2002:"
_MAX_INT_BITS = 14_284       # 10**4300, Python's limit for decimal integers, in any base
_ANCHORS = "YAML anchors and aliases (& and *) are not allowed in scene files"

# YAML 1.2 floats that YAML 1.1 reads as strings: an exponent without a dot or without a
# sign (1e-3, 1E5, 1.0e5), or a sign before a leading dot. Pure integers never match.
_FLOAT_12 = re.compile(r"""^[-+]?(?:(?:[0-9]+\.[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?
                                  |[0-9]+[eE][-+]?[0-9]+)$""", re.X)
# YAML 1.2's booleans (the core schema): yes, no, on and off are text, as in YAML 1.2, not
# booleans as in YAML 1.1, so that one version reads the whole file
_BOOL_12 = re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$")
_BOMS = ((b"\x00\x00\xfe\xff", "UTF-32"), (b"\xff\xfe\x00\x00", "UTF-32"),
         (b"\xfe\xff", "UTF-16"), (b"\xff\xfe", "UTF-16"))


def read(path, *, max_bytes: int = MAX_BYTES, max_depth: int = MAX_DEPTH,
         max_nodes: int = MAX_NODES) -> Any:
    """The plain data in the YAML file at ``path`` (None for an empty document); SceneError
    for anything that is not a small, plain, UTF-8 YAML document (see the module docstring)."""
    file = str(path)
    text = decode(read_bytes(path, max_bytes=max_bytes), file)
    return loads(text, file, max_depth=max_depth, max_nodes=max_nodes)


def read_bytes(path, *, max_bytes: int = MAX_BYTES) -> bytes:
    """At most ``max_bytes`` of the file; SceneError if it is longer, missing, a directory or
    unreadable. Opening does not wait for a writer on a named pipe."""
    file = str(path)
    limit = f"a scene file may be at most {_size(max_bytes)}"
    try:
        fd = os.open(Path(path), os.O_RDONLY | getattr(os, "O_NONBLOCK", 0)
                     | getattr(os, "O_BINARY", 0))
    except FileNotFoundError:
        raise SceneError(file, "", "file not found") from None
    except IsADirectoryError:
        raise SceneError(file, "", "is a directory, not a file") from None
    except OSError as exc:
        raise SceneError(file, "", f"cannot read the file ({exc.strerror or exc})") from None
    except ValueError:                             # a NUL character in the path
        raise SceneError(file, "", "cannot read the file (not a valid path)") from None
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise SceneError(file, "", "is a directory, not a file")
        if stat.S_ISREG(st.st_mode) and st.st_size > max_bytes:
            raise SceneError(file, "", f"the file is {_size(st.st_size)}; {limit}")
        if hasattr(os, "O_NONBLOCK"):
            os.set_blocking(fd, True)       # only the open was not to wait
        chunks, left = [], max_bytes + 1
        while left > 0:
            chunk = os.read(fd, min(left, 1 << 16))
            if not chunk:
                break
            chunks.append(chunk)
            left -= len(chunk)
    except OSError as exc:
        raise SceneError(file, "", f"cannot read the file ({exc.strerror or exc})") from None
    finally:
        os.close(fd)
    if left <= 0:
        raise SceneError(file, "", f"the file is larger than {_size(max_bytes)}; {limit}")
    return b"".join(chunks)


def decode(data: bytes, file: str) -> str:
    """The text in ``data``: UTF-8 (a UTF-8 byte-order mark is fine), no NUL byte."""
    for bom, name in _BOMS:
        if data.startswith(bom):
            raise SceneError(file, "", f"the file is {name} text (it starts with a {name} "
                                       "byte-order mark); save it as UTF-8")
    nul = data.find(b"\x00")
    if nul >= 0:
        raise SceneError(file, "", f"the file has a NUL byte at byte offset {nul}; expected "
                                   "UTF-8 text, not a binary file")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise SceneError(file, "", f"the file is not UTF-8 text (byte 0x{data[exc.start]:02x} "
                                   f"at byte offset {exc.start})") from None
    return text


def loads(text: str, file: str = "<scene>", *, max_depth: int = MAX_DEPTH,
          max_nodes: int = MAX_NODES, loader=None) -> Any:
    """The plain data in YAML ``text`` (already decoded; see ``decode``). ``loader`` picks
    the loader class (default: the libyaml one where PyYAML has it, else the pure-Python
    one; both behave the same)."""
    bad = yaml.reader.Reader.NON_PRINTABLE.search(text)
    if bad:
        raise SceneError(file, "", f"control character U+{ord(bad.group()):04X} at "
                                   f"{_where_offset(text, bad.start())} is not allowed in YAML")
    ld = (loader or _DEFAULT_LOADER)(text)
    try:
        return ld.build(file, max_depth, max_nodes)
    except yaml.MarkedYAMLError as exc:
        problem = " ".join(str(exc.problem or exc.context or "").split())
        if "maximum nesting depth" in problem:     # libyaml's own limit, 1000 levels
            raise SceneError(file, "", f"collections nest deeper than {max_depth} levels"
                                       f"{_where(exc.problem_mark)}") from None
        mark = exc.problem_mark or exc.context_mark
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise SceneError(file, "", f"YAML syntax error{where}"
                                   + (f": {_cut(problem, 100)}" if problem else "")) from None
    except yaml.YAMLError as exc:
        raise SceneError(file, "", f"YAML error: {_cut(' '.join(str(exc).split()), 100)}") \
            from None
    finally:
        ld.dispose()


def key_text(key) -> str:
    """One mapping key as it appears in a dotted key: short, on one line."""
    s = key if isinstance(key, str) and key.isprintable() else short_repr(key)
    return _cut(s, 40)


def dotted(parts) -> str:
    """('wing', 'panels', 'chordwise') -> 'wing.panels.chordwise'; ints are list indices
    ('cos', 2) -> 'cos[2]'; long paths keep their two ends."""
    out = ""
    for p in parts:
        if isinstance(p, _Index):
            out += f"[{int(p)}]"
        else:
            out += ("." if out else "") + key_text(p)
    return out if len(out) <= 160 else out[:70] + "..." + out[-70:]


def short_repr(v, width: int = 40) -> str:
    """repr(v) cut to ``width`` characters, built without ever making a long string, whatever
    the size or depth of v (huge integers included)."""
    return _cut(_REPR.repr(v), width)


# --- internals -------------------------------------------------------------------------

class _Index(int):
    """A list index in a key path (a mapping key that is an int stays an int)."""


def _size(n: int) -> str:
    return f"{n / (1 << 20):.3g} MiB ({n} bytes)" if n >= 1 << 20 else f"{n} bytes"


def _cut(s: str, width: int) -> str:
    return s if len(s) <= width else s[:width - 3] + "..."


def _where(mark) -> str:
    return f" (line {mark.line + 1}, column {mark.column + 1})" if mark is not None else ""


def _where_offset(text: str, i: int) -> str:
    line = text.count("\n", 0, i)
    return f"line {line + 1}, column {i - (text.rfind(chr(10), 0, i) + 1) + 1}"


class _ShortRepr(reprlib.Repr):
    def __init__(self):
        super().__init__()
        self.maxlevel, self.maxstring, self.maxother, self.maxlong = 3, 40, 40, 40
        self.maxlist = self.maxtuple = self.maxdict = self.maxset = 4

    def repr_int(self, x, level):
        if x.bit_length() > 128:      # str() of a huge int is slow, or refused past 4300 digits
            return f"<an integer of about {int(x.bit_length() * 0.30103) + 1} digits>"
        return super().repr_int(x, level)

    def repr_dict(self, x, level):    # in file order (reprlib sorts, which costs n log n)
        if not x:
            return "{}"
        if level <= 0:
            return "{...}"
        items = [f"{self.repr1(k, level - 1)}: {self.repr1(x[k], level - 1)}"
                 for _, k in zip(range(self.maxdict), x)]
        return "{" + ", ".join(items) + (", ..." if len(x) > self.maxdict else "") + "}"


_REPR = _ShortRepr()


class _Frame:
    """A collection being built: its value, its key path, the key awaiting its value (for a
    mapping) and the line of each key seen."""

    __slots__ = ("value", "path", "key", "lines")
    NO_KEY = object()

    def __init__(self, value, path):
        self.value, self.path, self.key, self.lines = value, path, _Frame.NO_KEY, {}

    def child_path(self):
        if isinstance(self.value, list):
            return self.path + (_Index(len(self.value)),)
        return self.path if self.key is _Frame.NO_KEY else self.path + (self.key,)


class _Build:
    """Builds plain data from a PyYAML parser's events, iteratively, enforcing the rules in
    the module docstring. Mixed into a loader class that supplies the parser (get_event,
    check_event, peek_event), the resolver and SafeConstructor's scalar constructors."""

    _SCALARS = {_TAG + t: getattr(yaml.constructor.SafeConstructor, f"construct_yaml_{t}")
                for t in ("null", "bool", "int", "float", "str")}
    _COLLECTIONS = {_TAG + "seq", _TAG + "map"}

    def build(self, file: str, max_depth: int, max_nodes: int):
        def fail(path, what):
            raise SceneError(file, dotted(path), what)

        self.get_event()                                   # stream start
        if self.check_event(StreamEndEvent):
            return None                                    # empty file, or comments only
        self.get_event()                                   # document start
        stack: list[_Frame] = []
        nodes = 0
        while True:
            ev = self.get_event()
            if isinstance(ev, (MappingEndEvent, SequenceEndEvent)):
                value = stack.pop().value
            else:
                path = stack[-1].child_path() if stack else ()
                if isinstance(ev, AliasEvent) or getattr(ev, "anchor", None) is not None:
                    fail(path, f"{_ANCHORS}{_where(ev.start_mark)}")
                nodes += 1
                if nodes > max_nodes:
                    fail((), f"more than {max_nodes} values in the file{_where(ev.start_mark)}")
                if isinstance(ev, ScalarEvent):
                    value = self._scalar(ev, path, fail)
                elif isinstance(ev, (MappingStartEvent, SequenceStartEvent)):
                    if stack and isinstance(stack[-1].value, dict) \
                            and stack[-1].key is _Frame.NO_KEY:
                        fail(path, "a mapping key must be a plain value, not a list or mapping"
                                   f"{_where(ev.start_mark)}")
                    if ev.tag not in (None, "!") and ev.tag not in self._COLLECTIONS:
                        fail(path, f"YAML tag {_cut(ev.tag, 40)} is not allowed in scene files"
                                   f"{_where(ev.start_mark)}")
                    if len(stack) >= max_depth:
                        fail(path[:max_depth], f"collections nest deeper than {max_depth} "
                                               f"levels{_where(ev.start_mark)}")
                    stack.append(_Frame({} if isinstance(ev, MappingStartEvent) else [], path))
                    continue
                else:                                      # the parser never gives others here
                    fail(path, f"unexpected YAML {type(ev).__name__}{_where(ev.start_mark)}")
            if not stack:
                break
            top = stack[-1]
            if isinstance(top.value, list):
                top.value.append(value)
            elif top.key is _Frame.NO_KEY:
                line = ev.start_mark.line + 1
                if value in top.lines:
                    fail(top.path + (value,), f"duplicate key (first at line {top.lines[value]}, "
                                              f"again at line {line}); a key may appear once")
                top.lines[value] = line
                top.key = value
            else:
                top.value[top.key] = value
                top.key = _Frame.NO_KEY
        self.get_event()                                   # document end
        if not self.check_event(StreamEndEvent):
            ev = self.peek_event()
            fail((), f"expected a single YAML document, found another{_where(ev.start_mark)}")
        return value

    def _scalar(self, ev, path, fail):
        tag = ev.tag
        if tag is None or tag == "!":
            tag = self.resolve(ScalarNode, ev.value, ev.implicit)
        make = self._SCALARS.get(tag)
        if make is None:
            fail(path, f"YAML tag {_cut(tag, 40)} is not allowed in scene files"
                       f"{_where(ev.start_mark)}")
        try:
            value = make(self, ScalarNode(tag, ev.value, ev.start_mark, ev.end_mark, ev.style))
        except (ArithmeticError, LookupError, ValueError, TypeError):
            # e.g. `!!int abc`, or a decimal integer of more than 4300 digits
            fail(path, f"cannot read {short_repr(ev.value)} as {tag[len(_TAG):]}"
                       f"{_where(ev.start_mark)}")
        if isinstance(value, int) and value.bit_length() > _MAX_INT_BITS:
            fail(path, f"an integer of more than 4300 digits{_where(ev.start_mark)}")
        return value


def _resolvers() -> dict:
    """SafeLoader's implicit resolvers without timestamps, merge keys and '=', with YAML
    1.2's booleans instead of YAML 1.1's, plus the YAML 1.2 floats (checked after YAML
    1.1's own int and float patterns)."""
    drop = {_TAG + "timestamp", _TAG + "merge", _TAG + "value", _TAG + "bool"}
    table = {c: [(t, rx) for t, rx in rs if t not in drop]
             for c, rs in yaml.SafeLoader.yaml_implicit_resolvers.items()}
    for c in "tTfF":
        table.setdefault(c, []).insert(0, (_TAG + "bool", _BOOL_12))
    for c in "-+0123456789.":
        table.setdefault(c, []).append((_TAG + "float", _FLOAT_12))
    return {c: rs for c, rs in table.items() if rs}


class PythonSceneLoader(_Build, yaml.SafeLoader):
    """The scene loader on PyYAML's pure-Python parser."""

    yaml_implicit_resolvers = _resolvers()


_DEFAULT_LOADER = PythonSceneLoader
if getattr(yaml, "__with_libyaml__", False):
    class CSceneLoader(_Build, yaml.CSafeLoader):
        """The scene loader on libyaml's parser (the same rules, much faster)."""

        yaml_implicit_resolvers = PythonSceneLoader.yaml_implicit_resolvers

    _DEFAULT_LOADER = CSceneLoader
