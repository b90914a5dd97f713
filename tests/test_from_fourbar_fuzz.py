"""``kinsym focal --from-fourbar -`` on piped JSON of random structure, depth
and values: the exit code is 0 or 2 (2: exactly one stderr line naming the
problem), never a traceback, and a good document's range is the four-bar's."""

from __future__ import annotations

import copy
import io
import json
import math
import re
import sys

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kinsym.cli import main

FAST = settings(deadline=None, derandomize=True, max_examples=60,
                suppress_health_check=[HealthCheck.too_slow,
                                       HealthCheck.function_scoped_fixture])


@pytest.fixture(scope="module")
def fourbar_doc():
    from kinsym.fourbar import synthesize

    return synthesize(0.46, phi1_deg=(-30.0, 20.0), n=12, digits=None).to_dict()


def _pipe(monkeypatch, capsys, data: bytes | str, *extra: str):
    raw = data.encode("utf-8", "surrogatepass") if isinstance(data, str) else data
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(raw)))
    code = main(["focal", "--from-fourbar", "-", "--json", *extra])
    out, err = capsys.readouterr()
    assert code in (0, 2), (code, err, raw[:300])
    assert "Traceback" not in err and "Traceback" not in out
    if code == 2:
        assert len(err.splitlines()) == 1 and out == "", err
        assert len(err) < 600, err  # a message, never the document
    return code, out, err


def test_good_document_uses_the_fourbar_range(monkeypatch, capsys, fourbar_doc):
    code, out, _ = _pipe(monkeypatch, capsys, json.dumps(fourbar_doc))
    assert code == 0
    res = json.loads(out)
    assert res["phi1_range_deg"] == [-30.0, 20.0]
    assert res["source"] == {"index": fourbar_doc["global_minimum"], "rho": 0.46,
                             "n": 12, "phi1_deg": [-30.0, 20.0]}
    # --phi1 given on the command line wins
    code, out, _ = _pipe(monkeypatch, capsys, json.dumps(fourbar_doc),
                         "--phi1", "-20", "10")
    assert code == 0 and json.loads(out)["phi1_range_deg"] == [-20.0, 10.0]


BAD_FIELDS = [
    (("critical_points", 0, "a1"), "abc", "critical_points[0].a1"),
    (("input", "rho"), "HUGE", "input.rho"),
    (("input", "phi1_deg"), [-30, 1, 20], "input.phi1_deg"),
    (("input", "phi1_deg", 0), None, "input.phi1_deg[0]"),
    (("input", "n"), 2.5, "input.n"),
    (("input", "n"), True, "input.n"),
    (("input",), [], "input"),
    (("critical_points",), [], "critical_points"),
    (("critical_points",), {}, "critical_points"),
    (("global_minimum",), 99, "global_minimum"),
    (("global_minimum",), "0", "global_minimum"),
    (("critical_points", 0, "beta_deg"), float("nan"), "critical_points[0].beta_deg"),
    (("critical_points", 0, "a2"), -1.0, "critical_points[0]"),
]


def _set(doc, path, value):
    node = doc
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = value


@pytest.mark.parametrize("path, value, field", BAD_FIELDS)
def test_each_malformed_field_is_named(monkeypatch, capsys, fourbar_doc, path,
                                       value, field):
    doc = copy.deepcopy(fourbar_doc)
    doc["global_minimum"] = 0
    _set(doc, path, value)
    text = json.dumps(doc)
    if value == "HUGE":  # a number literal of 5,000 digits
        text = text.replace('"HUGE"', "4" * 5000)
    code, _, err = _pipe(monkeypatch, capsys, text)
    assert code == 2 and field in err, err


@pytest.mark.parametrize("text", ["", " ", "null", "[]", '"x"', "{", "[1,", "{}",
                                  "NaN", '{"critical_points": 5}', "\ufeff{}",
                                  "[" * 5000 + "]" * 5000,
                                  '{"a":' * 5000 + "1" + "}" * 5000,
                                  "1" * 5000, "-" + "9" * 5000 + "e9"])
def test_garbage_documents(monkeypatch, capsys, text):
    assert _pipe(monkeypatch, capsys, text)[0] == 2


@pytest.mark.parametrize("raw", [b"\xff\xfe\x00", b"{\"input\": \"\xc3\x28\"}",
                                 b"\x00" * 10])
def test_bytes_that_are_not_utf8(monkeypatch, capsys, raw):
    code, _, err = _pipe(monkeypatch, capsys, raw)
    assert code == 2 and ("UTF-8" in err or "JSON" in err)


def test_index_and_messages(monkeypatch, capsys, fourbar_doc):
    text = json.dumps(fourbar_doc)
    k = len(fourbar_doc["critical_points"])
    code, _, err = _pipe(monkeypatch, capsys, text, "--index", str(k))
    assert code == 2 and f"[0, {k - 1}]" in err
    for i in range(k):  # every point: a result, or one readable line
        code, _, err = _pipe(monkeypatch, capsys, text, "--index", str(i))
        assert not re.search(r"\[\s*-?\d+\.\s", err), err  # no numpy array repr
    empty = {**fourbar_doc, "critical_points": []}
    code, _, err = _pipe(monkeypatch, capsys, json.dumps(empty), "--index", "0")
    assert code == 2 and "[0, -1]" not in err and "list indices" not in err


JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats()
    | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=4)
    | st.dictionaries(st.sampled_from(["input", "critical_points", "global_minimum",
                                       "a1", "a2", "a3", "a4", "beta_deg", "rho",
                                       "n", "phi1_deg", "x"]), inner, max_size=5),
    max_leaves=20)


@FAST
@given(doc=JSON)
def test_fuzz_random_structures(monkeypatch, capsys, doc):
    _pipe(monkeypatch, capsys, json.dumps(doc))


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, (*prefix, i))


@settings(deadline=None, derandomize=True, max_examples=40,
          suppress_health_check=[HealthCheck.too_slow,
                                 HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_fuzz_mutated_fourbar_documents(monkeypatch, capsys, fourbar_doc, data):
    doc = copy.deepcopy(fourbar_doc)
    wanted = ("input", "critical_points", "global_minimum", "a1", "a2", "a3", "a4",
              "beta_deg", "rho", "n", "phi1_deg")
    paths = [p for p in _paths(doc) if p and any(k in p for k in wanted)]
    for _ in range(data.draw(st.integers(1, 3))):
        path = data.draw(st.sampled_from(paths))
        try:
            node = doc
            for p in path[:-1]:
                node = node[p]
            action = data.draw(st.sampled_from(["value", "delete", "wrap", "number"]))
            if action == "delete":
                del node[path[-1]]
            elif action == "wrap":
                node[path[-1]] = [node[path[-1]]]
            elif action == "number":
                node[path[-1]] = data.draw(st.floats() | st.integers(-10**30, 10**30))
            else:
                node[path[-1]] = data.draw(JSON)
        except (KeyError, IndexError, TypeError):
            continue  # an earlier mutation removed this path
    _pipe(monkeypatch, capsys, json.dumps(doc))


@FAST
@given(depth=st.integers(1, 20_000), opener=st.sampled_from(["[", '{"a":']),
       digits=st.integers(1, 6000))
def test_fuzz_depths_and_number_sizes(monkeypatch, capsys, depth, opener, digits):
    closer = "]" if opener == "[" else "}"
    code, _, _ = _pipe(monkeypatch, capsys, opener * depth + "1" * digits
                       + closer * depth)
    assert code == 2


@FAST
@given(cut=st.integers(0, 10_000), junk=st.binary(max_size=4))
def test_fuzz_truncated_and_spliced_bytes(monkeypatch, capsys, fourbar_doc, cut,
                                          junk):
    raw = json.dumps(fourbar_doc).encode()
    cut = cut % (len(raw) + 1)
    _pipe(monkeypatch, capsys, raw[:cut] + junk + raw[cut + len(junk):])


def test_numbers_at_the_float_limits(monkeypatch, capsys, fourbar_doc):
    for v in (1e308, 5e-324, -0.0, 1e-300, 2**63, -(2**63)):
        doc = copy.deepcopy(fourbar_doc)
        for cp in doc["critical_points"]:
            cp["a2"] = cp["a4"] = v
        _pipe(monkeypatch, capsys, json.dumps(doc))
    doc = copy.deepcopy(fourbar_doc)
    doc["input"]["phi1_deg"] = [-89.999999, 89.999999]
    code, out, _ = _pipe(monkeypatch, capsys, json.dumps(doc))
    if code == 0:
        assert all(math.isfinite(v) for v in json.loads(out)["phi1_range_deg"])


def test_unreadable_sources(monkeypatch, capsys, tmp_path):
    for source in (str(tmp_path), str(tmp_path / "absent.json"), "a\x00b"):
        code = main(["focal", "--from-fourbar", source])
        err = capsys.readouterr().err
        assert code == 2 and len(err.splitlines()) == 1 and "--from-fourbar" in err
    monkeypatch.setattr(sys, "stdin", None)
    assert main(["focal", "--from-fourbar", "-"]) == 2
    err = capsys.readouterr().err
    assert err.count("allowed") == 1 and "stdin, which is closed" in err
