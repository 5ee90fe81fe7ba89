"""The stvkc renderer: model file (docs/model_format.md) in, generated C++ out.

Run it as `python3 generator/render MODEL.json -o DIR` (the folder's __main__.py) or as
`python3 -m stvkc_render` with generator/render on PYTHONPATH; scripts and tests import
`stvkc_render.cli` (render, write_outputs, plan, main) and `stvkc_render.model_file`.
"""
