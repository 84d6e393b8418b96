"""``python -m secplan`` runs the CLI."""

from secplan.cli.main import main

raise SystemExit(main())
