"""`python3 -m stvkc_render` (with generator/render, or share/stvkc/render, on PYTHONPATH)."""
import sys

from .cli import main

sys.exit(main())
