"""routesearch.errors.spelled: a message is one readable line whatever characters it carries.

Messages quote what the user gave (a file's bytes, a value, another library's error): a raw NUL
(the mark :func:`routesearch.errors.mention` uses), a line break or any other control character
must neither break the spelling of the mentions nor reach the terminal raw.
"""

from __future__ import annotations

import unicodedata

from hypothesis import given
from hypothesis import strategies as st

from routesearch.cli.parser import cli_spelling
from routesearch.errors import InvalidInputError, mention, python_spelling, spelled

#: Text dense in control characters (C0, DEL, C1, line and paragraph separators, surrogates).
CONTROLS = st.characters(
    codec=None, categories=("Cc", "Cs", "Zl", "Zp", "L", "N", "P", "Zs"), exclude_characters=""
)
TEXT = st.text(st.one_of(st.sampled_from("\x00\n\r\t\x07\x1b\x7f\x85\u2028"), CONTROLS))


def _raw(ch: str) -> bool:
    """A character no line of a message may hold as itself."""
    return unicodedata.category(ch) in ("Cc", "Cs", "Zl", "Zp")


def _readable(text: str) -> str:
    return "".join(ch for ch in text if not _raw(ch))


def _is_subsequence(part: str, whole: str) -> bool:
    chars = iter(whole)
    return all(ch in chars for ch in part)


def _one_clean_line(text: str) -> bool:
    return len(text.splitlines()) <= 1 and not any(_raw(ch) for ch in text)


def _spell_with_controls(param: str, value: object) -> str:
    """A reader whose spelling itself carries control characters."""
    return f"\n--{param}\x00{value}\t"


@given(TEXT, st.sampled_from([python_spelling, cli_spelling, _spell_with_controls]))
def test_any_text_spells_as_one_clean_line(text, spell):
    out = spelled(text, spell)
    assert _one_clean_line(out)


@given(TEXT.filter(lambda t: t.count("\x00") <= 2))
def test_the_readable_text_is_kept_in_order(text):
    # fewer than the three marks a mention takes: nothing in it is a mention, all is text
    assert _is_subsequence(_readable(text), spelled(text))


@given(st.lists(st.tuples(TEXT.filter(lambda t: "\x00" not in t), st.text(max_size=5))))
def test_mentions_among_control_characters_are_spelled(pieces):
    text = "".join(f"{before}{mention('unique', value)}" for before, value in pieces)
    out = spelled(text)
    assert _one_clean_line(out)
    expected = "".join(f"{_readable(before)}unique={value!r}" for before, value in pieces)
    assert _is_subsequence(expected, out)
    assert out.count("unique=") >= len(pieces)


def test_an_error_quoting_a_nul_says_so_in_one_line():
    err = InvalidInputError("could not convert 'a\x00b'\nto float", param="times")
    assert str(err) == "times: could not convert 'a\\x00b' to float"


def test_a_mention_whose_value_is_no_literal_is_spelled_as_written():
    assert spelled(f"at most {mention('time_limit', float('inf'))}") == "at most time_limit=inf"
    assert spelled(f"at most {mention('time_limit', float('inf'))}", cli_spelling) == (
        "at most --time-limit inf"
    )
