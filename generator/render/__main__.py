"""`python3 generator/render ...`: running the folder puts it first on sys.path, so the package
beside this file imports without any path edits (the same holds for share/stvkc/render)."""
import sys

from stvkc_render.cli import main

sys.exit(main())
