"""Hostile input to the commands: each case is one line on stderr naming the input and what was
expected, exit status 2, and no file written or changed (no traceback, no RuntimeWarning before
the line, no result of inf or nan)."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from cli_run import run

ROOT = Path(__file__).resolve().parent.parent
NOMINAL = (ROOT / "configs" / "mount" / "nominal.yaml").read_text(encoding="utf-8")
KNOWN = ROOT / "configs" / "identify" / "known.yaml"


def _snapshot(folder: Path) -> dict[str, tuple[int, int, int]]:
    """Every file and folder below ``folder``: (size, inode, mtime), to see any change."""
    out = {}
    for p in sorted(folder.rglob("*")):
        st = p.stat()
        out[str(p.relative_to(folder))] = (st.st_size, st.st_ino, st.st_mtime_ns)
    return out


def refused(argv: list, folder: Path, capsys, *fragments: str) -> str:
    """Run the command; assert exit status 2, one error line (the last on stderr: only progress
    lines ``[command] ...`` may come before it) holding every fragment, and nothing in ``folder``
    written or changed. Returns the line."""
    before = _snapshot(folder)
    code, out, err = run(argv, capsys)
    lines = err.splitlines()
    errors = [line for line in lines if not line.startswith(f"[{argv[0]}] ")]
    assert code == 2, err
    assert len(errors) == 1 and lines[-1] == errors[0], err
    assert errors[0].startswith(f"mount-env {argv[0]}: error: "), err
    for fragment in fragments:
        assert fragment in errors[0], (fragment, errors[0])
    assert "nan" not in out and "inf" not in out
    assert _snapshot(folder) == before
    return errors[0]


# --------------------------------------------------------------------------- YAML files


def _known(**changes) -> str:
    data = yaml.safe_load(KNOWN.read_text(encoding="utf-8")) | changes
    return yaml.safe_dump(data)


# nine levels of nine aliases each: 9^9 = 387 million strings if they were expanded
ALIAS_BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{b}: &{b} [{', '.join([f'*{a}'] * 9)}]\n" for a, b in zip("abcdefgh", "bcdefghi", strict=True))

# (id, file content (text, or bytes as they are), fragments of the message)
YAML_CASES = [
    ("duplicate-key", NOMINAL + "k_r: 2.0e+5\n", ["'k_r' given twice"]),
    ("deep-nesting", "a: " + "[" * 100_000 + "]" * 100_000 + "\n", ["nested deeper than 20"]),
    ("deep-mapping", "".join(" " * i + f"k{i}:\n" for i in range(100)) + " " * 100 + "v: 1\n", ["nested deeper"]),
    ("alias-bomb", ALIAS_BOMB, ["aliases (*name) are not allowed"]),
    ("python-object", "k_r: !!python/object/apply:os.system ['echo hi']\n", ["could not determine a constructor"]),
    ("python-name", "!!python/name:os.system\n", ["could not determine a constructor"]),
    ("top-level-list", "- 1\n- 2\n", ["expected a mapping", "got list"]),
    ("top-level-scalar", "42\n", ["expected a mapping", "got int"]),
    ("top-level-string", "k_r 1.0e+5\n", ["expected a mapping", "got str"]),
    ("int-key", NOMINAL + "1: 5\n", ["unknown key 1 (value 5)"]),
    ("null-key", NOMINAL + "null: 5\n", ["unknown key None (value 5)"]),
    ("list-key", NOMINAL + "? [a, b]\n: 5\n", ["unhashable key"]),
    ("bad-float-tag", NOMINAL.replace("k_r: 1.0e+5", "k_r: !!float abc"), ["line 5", "cannot read 'abc' as float"]),
    ("bad-bool-tag", NOMINAL.replace("k_r: 1.0e+5", "k_r: !!bool maybe"), ["cannot read 'maybe' as bool"]),
    ("bad-date", NOMINAL.replace("k_r: 1.0e+5", "k_r: 2001-02-30"), ["cannot read '2001-02-30' as timestamp"]),
    ("5000-digit-int", NOMINAL.replace("k_r: 1.0e+5", "k_r: " + "1" * 5000), ["(5,000 characters) as int"]),
    ("5000-digit-hex", NOMINAL.replace("k_r: 1.0e+5", "k_r: 0x" + "f" * 5000), ["'k_r'", "an integer of 6,021 digits"]),
    ("long-string", NOMINAL.replace("k_r: 1.0e+5", "k_r: " + "a" * 500_000), ["'k_r'", "(500,000 characters)"]),
    ("long-unknown-key", NOMINAL + "'" + "q" * 300 + "': 1\n", ["unknown key", "(300 characters)"]),
    ("date-value", NOMINAL.replace("k_r: 1.0e+5", "k_r: 2001-12-14"), ["'k_r'", "datetime.date(2001, 12, 14)"]),
    ("two-documents", NOMINAL + "---\nk_r: 1\n", ["another document"]),
    ("nul-character", "k_r: 1\x00\n", ["special characters are not allowed"]),
    ("empty", "", ["got nothing (an empty file"]),
    ("only-comments", "# nothing here\n", ["got nothing (an empty file"]),
    ("latin-1", NOMINAL.encode() + b"# caf\xe9\n", ["not UTF-8 text (byte 0xe9", "expected a UTF-8 text file"]),
    ("utf-16", NOMINAL.encode("utf-16"), ["not UTF-8 text (byte 0xff at offset 0)"]),
]
# the commands that load a YAML file by one loader: which option takes it
YAML_COMMANDS = {
    "stiffness": lambda f, d: ["stiffness", "--params", f, "--n", "3", "--plot", d / "out.png"],
    "rig": lambda f, d: ["rig", "--params", f, "--duration", "0.05", "--out", d / "out.csv"],
    "identify": lambda f, d: ["identify", d / "rec.csv", "--known", f, "--out", d / "out.yaml"],
}


@pytest.mark.parametrize("command", list(YAML_COMMANDS))
@pytest.mark.parametrize("content, fragments", [c[1:] for c in YAML_CASES], ids=[c[0] for c in YAML_CASES])
def test_hostile_yaml_is_one_line(tmp_path, capsys, command, content, fragments):
    path = tmp_path / "in.yaml"
    (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
    line = refused(YAML_COMMANDS[command](path, tmp_path), tmp_path, capsys, str(path), *fragments)
    assert len(line) < 400, line  # a value is echoed by its start and its length


@pytest.mark.parametrize("command", list(YAML_COMMANDS))
def test_a_50_mb_yaml_file_is_refused_unread(tmp_path, capsys, command):
    path = tmp_path / "big.yaml"
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(NOMINAL)
        fh.truncate(50_000_000)  # sparse: the size is what is refused, before any byte is read
    refused(YAML_COMMANDS[command](path, tmp_path), tmp_path, capsys, str(path), "50,000,000 bytes",
            "at most 1,000,000")
