"""Running the command line in-process, for the tests of its commands."""

from __future__ import annotations

from mount_env.cli import main


def run(argv, capsys):
    """``main(argv)`` in-process; (exit status, stdout, stderr). argparse exits are caught."""
    try:
        code = main([str(a) for a in argv])
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err
