"""The data files the renderer shares with the C++ side (the C++ keyword lists, the settings
schema): a copy beside this package in an install, else the source tree's folder that owns them
(this file is generator/render/stvkc_render/data_files.py)."""
import os


def find(name, folder):
    """The path of data file `name`, owned by `folder` (relative to the source tree's root)."""
    here = os.path.dirname(os.path.abspath(__file__))
    for candidate in (os.path.join(here, name), os.path.join(here, "..", "..", "..", folder, name)):
        if os.path.isfile(candidate):
            return os.path.normpath(candidate)
    raise SystemExit(f"stvkc_render: error: {name} is neither in {here} nor in the source "
                     f"tree's {folder}; reinstall stvkc")
