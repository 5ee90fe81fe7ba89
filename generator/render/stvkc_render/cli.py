"""stvkc_render: turns an stvkc model file into C++ (a header, and a .cpp for large tables).

    python3 generator/render MODEL.json -o DIR [--form FORM] [--scalar SCALAR] [--name NAME]
    python3 generator/render --plan SCENE [--form ...]   (for build systems)

(or `python3 -m stvkc_render ...` with generator/render on PYTHONPATH).

Form and scalar default to the model's codegen settings; their choices are schema/settings.toml's
codegen.form and codegen.scalar (--help lists them). The output depends only on the model
file, the options and the templates: same input, same bytes.
"""
import argparse
import fcntl
import json
import os
import subprocess
import sys
import tempfile
import tomllib

from . import context, emit, forms, input_file, laid_out, literals, model_file, schema


def default_templates_dir():
    """share/stvkc/templates of an install (this file is share/stvkc/render/stvkc_render/cli.py),
    else templates/ of the source tree (generator/render/stvkc_render/cli.py)."""
    here = os.path.dirname(os.path.abspath(__file__))
    installed = os.path.normpath(os.path.join(here, "..", "..", "templates"))
    if os.path.isfile(os.path.join(installed, "model.hpp.j2")):
        return installed
    return os.path.normpath(os.path.join(here, "..", "..", "..", "templates"))


# What a scene that says nothing means (basis.size, codegen.form, ...): schema/settings.toml's.
SCENE_DEFAULTS = schema.defaults("scene")
FORMS = schema.get("codegen.form", "model").values
SCALARS = schema.get("codegen.scalar", "model").values


def render(model, form=None, scalar=None, name=None, templates_dir=None, c4_layout=None,
           stvkc=None):
    """{file name: text} for one model; form and scalar default to the model's; stvkc lays out
    its tables (laid_out.find_stvkc)."""
    env = emit.environment(templates_dir or default_templates_dir())
    ctx = context.build(model, form or model.form, scalar or model.scalar, name or model.name,
                        c4_layout, stvkc)
    files = {}
    for fname in forms.output_files(ctx["name"], ctx["form"], model.embed_mesh,
                                    model.U_render is not None):
        files[fname] = env.get_template(context.template_of(fname, ctx["name"])).render(ctx)
    return files, ctx


class OutputError(Exception):
    """An output folder or file that cannot be written; the message names it."""


def write_outputs(files, out_dir, name):
    """Every file to a uniquely named temporary in out_dir first, then all renamed into place
    under a lock on the folder: a failure leaves the earlier files untouched, and two renders
    into one folder never leave a mix of both (the second one's files win, all of them)."""
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as e:
        raise OutputError(f"{out_dir}: cannot create the output folder ({e.strerror}); pass -o "
                          f"a folder you can write") from None
    if not os.path.isdir(out_dir):
        raise OutputError(f"{out_dir}: is a file, not a folder; pass -o a folder")
    mask = os.umask(0)
    os.umask(mask)
    temps = {}
    try:
        for fname in sorted(files):
            path = os.path.join(out_dir, fname)
            if os.path.isdir(path):
                raise OutputError(f"{path}: is a directory where the output file goes; remove "
                                  f"it or pass another -o")
            fd, tmp = tempfile.mkstemp(prefix=f".{fname}.", suffix=".tmp", dir=out_dir)
            temps[fname] = tmp
            with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
                f.write(files[fname])
            os.chmod(tmp, 0o666 & ~mask)
        lock = os.open(out_dir, os.O_RDONLY)
        try:
            fcntl.flock(lock, fcntl.LOCK_EX)
            for fname in sorted(files):
                os.replace(temps.pop(fname), os.path.join(out_dir, fname))
            # A .cpp left from an earlier render in another form would be compiled stale.
            for stale in (name + ".cpp", name + ".hpp", name + "_model.hpp"):
                if stale not in files and os.path.exists(os.path.join(out_dir, stale)):
                    os.remove(os.path.join(out_dir, stale))
        finally:
            os.close(lock)
    except OSError as e:
        raise OutputError(f"{e.filename or out_dir}: cannot write the generated source "
                          f"({e.strerror}); pass -o a folder you can write") from None
    finally:
        for tmp in temps.values():
            try:
                os.remove(tmp)
            except OSError:
                pass


def scene_inputs(path, stvkc):
    """Every file a model of scene `path` is built from (absolute), as `stvkc inputs` lists them:
    the C++ readers note what they read, so this side keeps no rule of which files a scene, a
    mesh or a constraint names (docs/model_format.md, "Inputs")."""
    try:
        done = subprocess.run([stvkc, "inputs", path], capture_output=True, text=True)
    except OSError as e:
        raise model_file.ModelFileError(f"{stvkc}: cannot run it ({e.strerror}); pass --stvkc "
                                        f"PATH or set STVKC to the stvkc binary") from None
    if done.returncode != 0:
        message = done.stderr.strip() or f"exit code {done.returncode}"
        raise model_file.ModelFileError(f"`stvkc inputs` failed: {message}")
    return [line for line in done.stdout.splitlines() if line]


def plan(path, form_requested, size=None, stvkc=None):
    """What a build system needs to know before the precompute: the model's name, the files the
    input depends on, the form and the output files. `path` is a scene (.toml; only the keys
    needed here are read, the precompute checks the whole scene) or a model header (.json).
    A scene's files are listed by `stvkc inputs` when an stvkc is given (`stvkc`, $STVKC, or
    the installed one); without one only the scene is, and a build system learns the rest from
    `stvkc precompute --depfile` (stvk_add_model does)."""
    if path.endswith(".json"):
        return _plan_model(path, form_requested, size)
    try:
        scene = tomllib.loads(input_file.read(path, "scene file", "pass the path of a scene.toml",
                                              input_file.MAX_SCENE_BYTES).decode("utf-8-sig"))
    except input_file.InputFileError as e:
        raise model_file.ModelFileError(str(e)) from None
    except UnicodeDecodeError as e:
        raise model_file.ModelFileError(f"{path}: not UTF-8 at byte {e.start}") from None
    except tomllib.TOMLDecodeError as e:
        raise model_file.ModelFileError(f"{path}: not valid TOML ({e})") from None

    def get(table, key, default, types):
        value = scene.get(table, {}).get(key, default) if table else scene.get(key, default)
        if not isinstance(value, types) or (isinstance(value, bool) and bool not in types):
            where = f"{table}.{key}" if table else key
            raise model_file.ModelFileError(f"{path}: key '{where}' is missing or of the "
                                            f"wrong type")
        return value

    name = get(None, "name", None, (str,))
    if not model_file.is_identifier(name):
        raise model_file.ModelFileError(f"{path}: name '{name}' is not a C++ identifier")
    try:
        exe = laid_out.find_stvkc(stvkc, search_path=False)
    except laid_out.LayoutError:
        exe = None
    deps = scene_inputs(path, exe) if exe else [os.path.abspath(path)]
    basis_file = scene.get("basis", {}).get("file")
    embed = get("codegen", "embed_mesh", SCENE_DEFAULTS["codegen.embed_mesh"], (bool,))
    requested = form_requested or get("codegen", "form", SCENE_DEFAULTS["codegen.form"],
                                      (str,))
    if requested == "auto" and isinstance(basis_file, str):
        raise model_file.ModelFileError(
            f"{path}: with basis.file the reduced size r is not known before the precompute, "
            f"so form 'auto' cannot be resolved here; set codegen.form or pass FORM "
            f"unrolled|table to stvk_add_model")
    r = size or get("basis", "size", SCENE_DEFAULTS["basis.size"], (int,))
    form, _ = forms.choose_form(requested, r)
    emit._import_jinja2()  # fail at configure time, not in the middle of the build
    return {"name": name, "form": form, "depends": deps,
            "outputs": forms.output_files(name, form, embed, "render" in scene)}


def _plan_model(path, form_requested, size):
    """The plan of an existing model file (header only; the payload is checked when rendering)."""
    try:
        h = json.loads(input_file.read(path, "model file", "run `stvkc precompute` first",
                                       input_file.MAX_MODEL_HEADER_BYTES).decode("utf-8-sig"))
        name, r, codegen = h["name"], h["r"], h["codegen"]
        payload = os.path.join(os.path.dirname(path), h["payload"]["file"])
    except input_file.InputFileError as e:
        raise model_file.ModelFileError(str(e)) from None
    except (OSError, ValueError, KeyError, TypeError, RecursionError) as e:
        raise model_file.ModelFileError(f"{path}: not a readable model header ({e})") from None
    r = min(size, r) if size else r
    form, _ = forms.choose_form(form_requested or codegen["form"], r)
    emit._import_jinja2()
    return {"name": name, "form": form, "depends": [os.path.abspath(payload)],
            "outputs": forms.output_files(name, form, bool(codegen["embed_mesh"]),
                                          "render" in h)}


class _Parser(argparse.ArgumentParser):
    """Usage errors in the one error style: `PROG: error: ...` and exit 2, without argparse's
    usage block (stvkc generate runs this with --program "stvkc generate")."""

    program = "stvkc_render"

    def error(self, message):
        print(f"{self.program}: error: {message}; see --help for the options", file=sys.stderr)
        sys.exit(2)


def _program(argv):
    """The name messages start with: --program's value, else stvkc_render."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if "--program" in argv[:-1]:
        return argv[argv.index("--program") + 1]
    return "stvkc_render"


def main(argv=None):
    """Every failure is one line, `PROG: error: ...` naming the file and what to do (exit 1;
    2 for usage); anything else that escapes is a bug, reported as an internal error (exit 3)
    instead of a traceback."""
    program = _program(argv)
    try:
        return _main(argv, program)
    except (RecursionError, MemoryError) as e:
        print(f"{program}: error: the input is too large or too deeply nested to render "
              f"({type(e).__name__}); check the model file", file=sys.stderr)
        return 1
    except Exception as e:  # noqa: BLE001 - the one place a bug becomes a message
        print(f"{program}: internal error: {type(e).__name__}: {e}; please report it with the "
              f"model file", file=sys.stderr)
        return 3


def _main(argv, program):
    _Parser.program = program
    ap = _Parser(prog=program, description=__doc__.splitlines()[0])
    ap.add_argument("model", nargs="?", help="the model header NAME.json (NAME.bin beside it)")
    ap.add_argument("-o", "--output", help="the folder to write NAME.hpp (and NAME.cpp) into")
    ap.add_argument("--form", choices=FORMS,
                    help="default: the model's codegen.form")
    ap.add_argument("--scalar", choices=SCALARS,
                    help="default: the model's codegen.scalar")
    ap.add_argument("--c4-layout", choices=forms.C4_LAYOUT.values, default=forms.C4_LAYOUT.default,
                    help="the table form's C4 layout (default auto: by r and scalar, where each is "
                         "measured fastest; the others are for comparing them)")
    ap.add_argument("--stvkc", help="the stvkc binary that lays out the tables (`stvkc layout`; "
                                    "default: $STVKC, the installed one, or stvkc on PATH)")
    ap.add_argument("--name", help="namespace stvk::models::NAME and file names (default: the "
                                   "model's name); lets two variants of one model share a program")
    ap.add_argument("--templates", help="the templates folder (default: beside the generator)")
    ap.add_argument("--plan", metavar="SCENE_OR_MODEL",
                    help="print name, form, depends and outputs for a scene (.toml) or model "
                         "(.json), one 'key=value' line each (lists ';'-separated), and write "
                         "nothing; with --name the outputs are named by it")
    ap.add_argument("--size", type=int, help="with --plan: r after a cut (precompute --size)")
    ap.add_argument("--expect-form", choices=[f for f in FORMS if f != "auto"],
                    help="fail unless the form resolves to this one (a build system that planned "
                         "its output files with --plan passes the planned form)")
    ap.add_argument("--quiet", action="store_true", help="no summary on stderr")
    ap.add_argument("--program", default="stvkc_render", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    try:
        if args.plan:
            if args.model or args.output:
                ap.error("--plan takes a scene and no model or -o")
            p = plan(args.plan, args.form, args.size, args.stvkc)
            if args.name:
                p["outputs"] = [args.name + o[len(p["name"]):] for o in p["outputs"]]
                p["name"] = args.name
            for key in ("name", "form", "depends", "outputs"):
                value = p[key]
                print(f"{key}={';'.join(value) if isinstance(value, list) else value}")
            return 0
        if not args.model or not args.output:
            ap.error("need MODEL.json and -o DIR")
        if args.name is not None and not model_file.is_identifier(args.name):
            raise model_file.ModelFileError(f"--name '{args.name}' "
                                            f"{model_file.name_problem(args.name)}; pass another "
                                            f"name")
        model = model_file.load(args.model)
        for warning in model.warnings:
            print(f"{program}: warning: {warning}", file=sys.stderr)
        files, ctx = render(model, args.form or model.form, args.scalar or model.scalar,
                            args.name, args.templates, args.c4_layout, args.stvkc)
    except (model_file.ModelFileError, input_file.InputFileError, laid_out.LayoutError) as e:
        print(f"{program}: error: {e}", file=sys.stderr)
        return 1
    except literals.LiteralError as e:
        print(f"{program}: error: {args.model}: {e}", file=sys.stderr)
        return 1
    if args.expect_form and ctx["form"] != args.expect_form:
        print(f"{program}: error: {args.model}: the form resolves to {ctx['form']} (r = "
              f"{model.r}), but the build planned {args.expect_form} at configure time; re-run "
              f"cmake", file=sys.stderr)
        return 1
    kernel = ctx["kernel"]
    if ctx["form"] == "unrolled" and kernel["terms"] > forms.UNROLLED_TERM_WARNING:
        print(f"{program}: warning: the unrolled kernel has {kernel['terms']} terms (r = "
              f"{model.r}); compilers slow down sharply past about "
              f"{forms.UNROLLED_TERM_WARNING}: use --form table", file=sys.stderr)
    try:
        write_outputs(files, args.output, ctx["name"])
    except OutputError as e:
        print(f"{program}: error: {e}", file=sys.stderr)
        return 1
    if not args.quiet:
        print(f"{program}: {ctx['name']}: r = {model.r}, {ctx['form']}, {ctx['scalar']} -> "
              f"{', '.join(sorted(files))}", file=sys.stderr)
    return 0
