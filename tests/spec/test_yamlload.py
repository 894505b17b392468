"""load_yaml: the same data as PyYAML, plus the 1-based line of every key and item."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from forcectl.errors import SpecError
from forcectl.spec.yamlload import load_yaml
from tests.locations import CORPUS, ROBOTS, TASKS, line_of

SHIPPED = sorted(TASKS.glob("*.yaml")) + sorted(ROBOTS.glob("*.yaml"))

DOC = """\
# a comment on line 1

top: 1
outer:
  middle:
    inner:
      leaf: 2
      other: 3
  flow_map: {a: 1, b: {c: 2}}
  flow_map_multi: {a: 1,
                   b: 2}
flow_seq: [10, 20, 30]
flow_seq_multi: [10,
                 20,
                   30]
block_seq:
  - 1
  - - 2
    - 3
  - name: x
    value: 4
  -
    late: 5
nested: [[1, 2], [3,
                  4]]
text: |
  line a
  line b
after_text: 6
"""


@pytest.fixture
def doc(tmp_path: Path):
    path = tmp_path / "doc.yaml"
    path.write_text(DOC, encoding="utf-8")
    return load_yaml(path)


def test_data_is_what_pyyaml_reads(doc):
    assert doc.data == yaml.safe_load(DOC)


@pytest.mark.parametrize(
    ("loc", "line"),
    [
        ((), 3),
        (("top",), 3),
        (("outer",), 4),
        (("outer", "middle"), 5),
        (("outer", "middle", "inner"), 6),
        (("outer", "middle", "inner", "leaf"), 7),
        (("outer", "middle", "inner", "other"), 8),
        (("outer", "flow_map"), 9),
        (("outer", "flow_map", "b"), 9),
        (("outer", "flow_map", "b", "c"), 9),
        (("outer", "flow_map_multi", "a"), 10),
        (("outer", "flow_map_multi", "b"), 11),
        (("flow_seq",), 12),
        (("flow_seq", 2), 12),
        (("flow_seq_multi", 0), 13),
        (("flow_seq_multi", 1), 14),
        (("flow_seq_multi", 2), 15),
        (("block_seq", 0), 17),
        (("block_seq", 1), 18),
        (("block_seq", 1, 1), 19),
        (("block_seq", 2), 20),
        (("block_seq", 2, "value"), 21),
        (("block_seq", 3, "late"), 23),
        (("nested", 0, 1), 24),
        (("nested", 1, 0), 24),
        (("nested", 1, 1), 25),
        (("text",), 26),
        (("after_text",), 29),
    ],
)
def test_line_of_keys_and_items(doc, loc, line):
    assert doc.lines[loc] == line
    assert doc.line_of(loc) == line


def test_line_of_falls_back_to_the_deepest_known_prefix(doc):
    assert doc.line_of(("outer", "middle", "inner", "missing")) == 6
    assert doc.line_of(("flow_seq_multi", 7)) == 13
    assert doc.line_of(("block_seq", 2, "value", "deeper", 0)) == 21
    assert doc.line_of(("nope",)) == 3


def test_a_mapping_key_is_on_the_line_of_the_key_not_the_value(tmp_path: Path):
    path = tmp_path / "k.yaml"
    path.write_text("a:\n\n\n  b: 1\nc:\n  - 2\n", encoding="utf-8")
    doc = load_yaml(path)
    assert doc.lines[("a",)] == 1
    assert doc.lines[("a", "b")] == 4
    assert doc.lines[("c",)] == 5
    assert doc.lines[("c", 0)] == 6


def test_line_numbers_of_the_shipped_wipe_task():
    path = TASKS / "wipe_circle.yaml"
    doc = load_yaml(path)
    # the lines, found by their text (the file's comments may change)
    bounds = line_of(path, "[force_bounds: {lower: 1")
    assert doc.lines[("robot",)] == line_of(path, "robot:")
    assert doc.lines[("scene", "surface", "stiffness")] == line_of(path, "surface: {held_by")
    assert doc.lines[("phases", 0, "joint_move", "right", 6)] == line_of(path, "right: [")
    assert doc.lines[("phases", 2, "stack", 1, 0, "force_bounds", "delta1")] == bounds
    assert doc.lines[("phases", 2, "stack", 1, 1, "clik", "rows", 4)] == bounds
    assert doc.lines[("phases", 2, "stack", 3, 0, "force", "delta1")] == line_of(
        path, "[force: {reference: 3"
    )
    lines = path.read_text().splitlines()
    assert lines[doc.lines[("phases", 3, "until")] - 1].strip() == "until: path_done"
    assert doc.lines[("phases", 3, "until")] > line_of(path, "name: retract")


@pytest.mark.parametrize("path", SHIPPED, ids=[p.name for p in SHIPPED])
def test_shipped_files_read_as_pyyaml_reads_them(path: Path):
    doc = load_yaml(path)
    assert doc.data == yaml.safe_load(path.read_text(encoding="utf-8"))
    assert doc.path == path


def test_anchors_and_aliases(tmp_path: Path):
    path = tmp_path / "a.yaml"
    path.write_text("base: &b [1, 2]\ncopy: *b\n", encoding="utf-8")
    doc = load_yaml(path)
    assert doc.data == {"base": [1, 2], "copy": [1, 2]}
    assert doc.lines[("copy",)] == 2


def test_crlf_and_bom_keep_the_lines(tmp_path: Path):
    path = tmp_path / "w.yaml"
    path.write_bytes("\ufeff# c\r\na: 1\r\nb:\r\n  c: [1,\r\n      2]\r\n".encode())
    doc = load_yaml(path)
    assert doc.data == {"a": 1, "b": {"c": [1, 2]}}
    assert doc.lines[("b", "c", 1)] == 5


def test_a_list_key_becomes_a_tuple(tmp_path: Path):
    path = tmp_path / "t.yaml"
    path.write_text("[a, b]: 1\n", encoding="utf-8")
    assert load_yaml(path).data == {("a", "b"): 1}


# --- errors: one line, naming the file (and the line where there is one) ----------------


def _error(path: Path) -> str:
    with pytest.raises(SpecError) as info:
        load_yaml(path)
    message = str(info.value)
    assert "\n" not in message, message
    assert message.startswith(str(path)), message
    return message


def test_missing_file(tmp_path: Path):
    assert _error(tmp_path / "none.yaml").endswith(": file not found")


def test_directory(tmp_path: Path):
    assert ": cannot read (" in _error(tmp_path)


def test_not_utf8(tmp_path: Path):
    path = tmp_path / "b.yaml"
    path.write_bytes(b"a: \xff\xfe\n")
    assert _error(path).endswith(": not a UTF-8 text file")


@pytest.mark.parametrize("text", ["", "\n", "# comment only\n"])
def test_empty(tmp_path: Path, text: str):
    path = tmp_path / "e.yaml"
    path.write_text(text, encoding="utf-8")
    assert _error(path) == f"{path}:1: the file is empty"


@pytest.mark.parametrize(
    ("text", "line"),
    [
        ("a: 1\nb:\n  c: 1\n d: 2\n", 4),  # bad indentation
        ("a: 1\n\tb: 2\n", 2),  # tab
        ("a: 1\n- b\n", 2),  # a sequence item in a mapping
        ("a: *nosuchanchor\n", 1),
    ],
)
def test_malformed_yaml_names_the_line(tmp_path: Path, text: str, line: int):
    path = tmp_path / "m.yaml"
    path.write_text(text, encoding="utf-8")
    assert _error(path).startswith(f"{path}:{line}: malformed YAML: ")


@pytest.mark.parametrize("text", ["a: 1\nb: [1, 2\n", "a: 1\nb: 'unclosed\n"], ids=["[", "'"])
def test_unclosed_bracket_or_quote_names_the_line_it_opens_on(tmp_path: Path, text: str):
    path = tmp_path / "u.yaml"
    path.write_text(text, encoding="utf-8")
    assert _error(path).startswith(f"{path}:2: malformed YAML: ")


@pytest.mark.parametrize(
    "text",
    ["a: 1\nb: !metric 1000\n", "a: 1\nb: !!python/name:os.system\n"],
    ids=["!metric", "python"],
)
def test_unknown_tag_is_one_line_with_its_line(tmp_path: Path, text: str):
    path = tmp_path / "t.yaml"
    path.write_text(text, encoding="utf-8")
    assert _error(path).startswith(f"{path}:2: malformed YAML: ")


def test_control_character_is_one_line(tmp_path: Path):
    path = tmp_path / "n.yaml"
    path.write_text("a: 1\nb: 1\x000\n", encoding="utf-8")
    assert _error(path).startswith(f"{path}:2: ")


def test_merge_keys(tmp_path: Path):
    path = tmp_path / "m.yaml"
    path.write_text("base: &b {x: 1}\nderived:\n  <<: *b\n  y: 2\n", encoding="utf-8")
    assert load_yaml(path).data == yaml.safe_load(path.read_text())


def test_mapping_key_is_a_spec_error(tmp_path: Path):
    path = tmp_path / "k.yaml"
    path.write_text("? {a: 1}\n: 2\n", encoding="utf-8")
    assert _error(path).startswith(f"{path}:1: ")


def test_duplicate_keys_are_rejected_at_the_second(tmp_path: Path):
    path = tmp_path / "d.yaml"
    path.write_text("a: 1\nb: 2\na: 3\n", encoding="utf-8")
    message = _error(path)
    assert message.startswith(f"{path}:3: ") and "a" in message


def test_corpus_files_that_parse_read_as_pyyaml_reads_them():
    for path in sorted(CORPUS.glob("**/*.yaml")):
        if "duplicate" in path.name:  # PyYAML lets the last key win; forcectl rejects it
            continue
        text = path.read_text(encoding="utf-8")
        try:
            expected = yaml.safe_load(text)
        except yaml.YAMLError:
            continue
        if expected is None or path.stem in ("bad_yaml_mapping_key",):
            continue
        assert load_yaml(path).data == expected, path.name
