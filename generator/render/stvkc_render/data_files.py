"""The data files the renderer shares with the C++ side (the C++ keyword list, the scene
defaults): a copy beside this package in an install, else the generator stage folder of the
source tree that owns them (this file is generator/render/stvkc_render/data_files.py)."""
import os


def find(name, stage):
    """The path of data file `name`, owned by generator/<stage>/ in the source tree."""
    here = os.path.dirname(os.path.abspath(__file__))
    for candidate in (os.path.join(here, name), os.path.join(here, "..", "..", stage, name)):
        if os.path.isfile(candidate):
            return os.path.normpath(candidate)
    raise SystemExit(f"stvkc_render: error: {name} is neither in {here} nor in the source "
                     f"tree's generator/{stage}; reinstall stvkc")
