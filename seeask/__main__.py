"""`python -m seeask` is the `seeask` command, for environments whose scripts folder is not on PATH."""

from seeask.app.cli import main

main()
