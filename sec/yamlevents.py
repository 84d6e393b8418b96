"""Plain YAML data straight from libyaml's events: no node tree, no marks.

Why: composing builds a Python node and two marks per scalar; for a dense 5 MiB scene
(about a million scalars) that alone took most of the load time and about 450 MB, while
the marks are only needed when a message must name a line. (What is left is mostly
PyYAML's own event objects - an object and two marks per event, made by its Cython
binding - which this cannot avoid: benchmarks/reliability.py measures the events alone
beside the load.) :func:`build` reads libyaml's event stream
(``yaml._yaml.CParser``) and builds the lists, dicts, strings and plain scalars
directly, checking the rules of :mod:`secplan.sec.yamlio` on the way; where it cannot be
sure it gives exactly what the node-based loaders give, it *declines* (raises
:class:`Declined`) and the caller takes the node path, which decides and reports.

What it builds itself, and what it declines:

* untagged scalars (and the non-specific ``!``) resolved by PyYAML's own resolver and
  built by PyYAML's own constructors, only for ``str``, ``int``, ``float``, ``bool`` and
  ``null`` (memoised per text: a scene repeats the same words); a YAML-1.1 bool *key*
  stays its text, as :class:`secplan.sec.yamlio._StrKeys` keeps it. Any other resolved
  tag (a timestamp, a merge key ``<<``) or any explicit tag: declined;
* anchors and aliases: declined (the node path counts the expanded size);
* a key that is a list or mapping: declined; nesting at ``max_depth`` levels: declined;
* a key that collides with an earlier key of the same mapping: declined. That covers every
  duplicate key :func:`secplan.sec.yamlio.duplicate_key` reports (same tag and text means
  the same constructed key; each text's value is memoised, so even ``.nan`` twice is one
  object and collides), and the node path then reports it with both lines; a collision it
  does not report (``1`` and ``1.0``) is read by the node path as before;
* more than one document, or libyaml refusing the text: declined (any exception).
"""

from __future__ import annotations

from typing import Any

import yaml
from yaml import events as ev
from yaml.constructor import SafeConstructor

_STR = "tag:yaml.org,2002:str"
_BOOL = "tag:yaml.org,2002:bool"
_PLAIN = {"tag:yaml.org,2002:int", "tag:yaml.org,2002:float", _BOOL, "tag:yaml.org,2002:null"}

_CParser = getattr(getattr(yaml, "_yaml", None), "CParser", None)
available = _CParser is not None and yaml.__with_libyaml__


class Declined(Exception):
    """The document needs the node-based loader (module docstring says when)."""


class _Helper(SafeConstructor, yaml.resolver.Resolver):
    """PyYAML's safe resolver and constructor rules, without a reader or parser."""

    def __init__(self) -> None:
        SafeConstructor.__init__(self)
        yaml.resolver.Resolver.__init__(self)


_NOKEY = object()


def build(text: str, max_depth: int) -> Any:
    """The data of the single YAML document ``text`` (None for an empty stream), as the
    safe loaders of :mod:`secplan.sec.yamlio` build it; :class:`Declined` where this cannot
    be sure (module docstring), or where libyaml refuses the text."""
    if _CParser is None:
        raise Declined
    try:
        return _build(_CParser(text).get_event, max_depth, "&" in text or "!" in text)
    except Declined:
        raise
    except Exception:  # libyaml refused the text: the node path reports it
        raise Declined from None


def _build(get: Any, max_depth: int, marked: bool) -> Any:
    """:func:`build` on the event source ``get``; ``marked``: the text holds ``&`` or ``!``,
    so a node may carry an anchor or a tag (without either character none can)."""
    helper = _Helper()
    resolve, constructors = helper.resolve, helper.yaml_constructors
    scalar_t, map_t, seq_t = ev.ScalarEvent, ev.MappingStartEvent, ev.SequenceStartEvent
    map_end, seq_end = ev.MappingEndEvent, ev.SequenceEndEvent
    plain: dict[str, tuple[Any, Any]] = {}  # plain scalar text -> (as a value, as a key)
    get()  # StreamStart
    if type(get()) is ev.StreamEndEvent:
        return None
    stack: list[tuple[Any, Any, bool]] = []
    root: Any = None
    cur: Any = None  # the open list or dict (None at the top)
    key: Any = _NOKEY  # the open dict's key awaiting its value
    is_map = False
    while True:
        e = get()
        t = type(e)
        if t is scalar_t:
            if marked and (e.anchor is not None or (e.tag is not None and e.tag != "!")):
                raise Declined
            value = e.value
            if e.implicit[0]:  # a plain scalar: resolved like the composer does
                pv = plain.get(value)
                if pv is None:
                    tag = resolve(yaml.ScalarNode, value, e.implicit)
                    if tag == _STR:
                        pv = (value, value)
                    elif tag in _PLAIN:
                        built = constructors[tag](helper, yaml.ScalarNode(tag, value))
                        pv = (built, value if tag == _BOOL else built)
                    else:
                        raise Declined
                    plain[value] = pv
                value = pv[1] if is_map and key is _NOKEY else pv[0]
            if is_map:
                if key is _NOKEY:
                    if value in cur:
                        raise Declined
                    key = value
                else:
                    cur[key] = value
                    key = _NOKEY
            elif cur is not None:
                cur.append(value)
            else:
                root = value
        elif t is map_t or t is seq_t:
            if marked and (e.anchor is not None or e.tag is not None):
                raise Declined
            new: Any = {} if t is map_t else []
            if is_map:
                if key is _NOKEY:  # a key that is a collection
                    raise Declined
                cur[key] = new
            elif cur is not None:
                cur.append(new)
            else:
                root = new
            stack.append((cur, key, is_map))
            if len(stack) >= max_depth:
                raise Declined
            cur, key, is_map = new, _NOKEY, t is map_t
        elif t is map_end or t is seq_end:
            cur, _, is_map = stack.pop()
            key = _NOKEY
        elif t is ev.DocumentEndEvent:
            break
        else:  # an alias, a second document
            raise Declined
    if type(get()) is not ev.StreamEndEvent:
        raise Declined
    return root
