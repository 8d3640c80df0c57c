"""The ``crosswind`` command line: thin wiring over :mod:`pipeline.study`.

Exit codes: 0 ok, 2 bad input (config, design, run directory), 1 failure.
"""

from __future__ import annotations

import sys

from pipeline import import_names

try:  # before the other stages are imported: a shadowed name is named, not met as a stray ImportError
    import_names.check()
except import_names.ImportNameClash as exc:
    sys.stderr.write(f"error: {exc}\n")
    sys.exit(2)

from pipeline.cli import speed, study  # noqa: E402, F401  (registers their commands)
from pipeline.cli.analytic import analytic_app  # noqa: E402
from pipeline.cli.common import app, err  # noqa: E402
from pipeline.cli.contact import HELP as CONTACT_HELP  # noqa: E402
from pipeline.cli.contact import conicity_command, contact_command  # noqa: E402
from pipeline.errors import is_domain_error  # noqa: E402

app.add_typer(analytic_app, name="analytic")
app.command("contact", help=CONTACT_HELP)(contact_command)
app.command("conicity")(conicity_command)


INTERRUPTED = "interrupted: finished simulations are stored; run the same command to resume"


def main() -> None:
    """Entry point: a domain error prints its message and exits 2 (bad input); anything else is a
    failure of the tool and exits 1 with its traceback."""
    try:
        app()
    except KeyboardInterrupt:
        err.print(INTERRUPTED)
        sys.exit(130)
    except SystemExit as exc:  # typer turns Ctrl-C into exit code 130 and says nothing
        if exc.code == 130:
            err.print(INTERRUPTED)
        raise
    except Exception as exc:  # noqa: BLE001
        if not is_domain_error(exc):
            raise
        err.print(f"[red]error:[/red] {exc}", highlight=False)
        sys.exit(getattr(exc, "exit_code", 2))
