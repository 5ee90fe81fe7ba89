#!/usr/bin/env python3
"""Unit tests of the renderer (generator/render): literals, model-file checks, determinism, the
leave-out rules and the build-system plan. No compiler needed; check_generated.py compiles."""
import io
import json
import os
import random
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest
from contextlib import redirect_stderr, redirect_stdout
from fractions import Fraction

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "generator", "render"))
sys.path.insert(0, os.path.join(ROOT, "tests", "golden"))

import make_synthetic_model  # noqa: E402
from stvkc_render import cli, forms, literals, model_file, solve  # noqa: E402


def nearest_float32(x: Fraction):
    """The float32 nearest to the exact rational x (ties to even), by exhaustive neighbours."""
    guess = literals.to_float32(float(x))
    bits = struct.unpack("<I", struct.pack("<f", guess))[0]
    cands = [struct.unpack("<f", struct.pack("<I", b))[0] for b in (bits - 1, bits, bits + 1)
             if 0 <= b < 0x7F800000 or 0x80000000 <= b < 0xFF800000]
    best = min(cands, key=lambda c: (abs(Fraction(c) - x),
                                     struct.unpack("<I", struct.pack("<f", c))[0] & 1))
    return best


class Literals(unittest.TestCase):
    def test_double_round_trips(self):
        rng = random.Random(1)
        for _ in range(2000):
            x = rng.uniform(-1, 1) * 10.0 ** rng.randint(-300, 300)
            s = literals.double_literal(x)
            self.assertEqual(float(s), x)
            self.assertTrue("." in s or "e" in s, s)

    def test_float_reads_back_exactly_and_is_shortest(self):
        rng = random.Random(2)
        values = [rng.uniform(-1, 1) * 10.0 ** rng.randint(-44, 38) for _ in range(2000)]
        values += [0.1, 1.0, -2.5, 16777217.0, 3.4e38, 1e-45, 1.17549435e-38, 123456789.0]
        for x in values:
            s = literals.float_literal(x)
            self.assertTrue(s.endswith("f"), s)
            body = s[:-1]
            target = literals.to_float32(x)
            # What a compiler reads: the exact decimal rounded once to float32.
            self.assertEqual(nearest_float32(Fraction(body)), target, (x, s))
            digits = len(body.lstrip("-").split("e")[0].replace(".", "").lstrip("0")
                         .rstrip("0")) or 1
            if digits > 1:
                shorter = "%.*g" % (digits - 1, target)
                self.assertNotEqual(nearest_float32(Fraction(shorter)), target, (x, s, shorter))

    def test_float_examples(self):
        self.assertEqual(literals.float_literal(0.1), "0.1f")
        self.assertEqual(literals.float_literal(1.0), "1.0f")
        self.assertEqual(literals.float_literal(-0.0), "-0.0f")
        self.assertEqual(literals.float_literal(1e-50), "0.0f")  # underflows to zero
        self.assertEqual(literals.float_literal(16777217.0), "16777216.0f")

    def test_float_overflow_and_nonfinite_are_errors(self):
        with self.assertRaises(literals.LiteralError):
            literals.float_literal(1e300)
        with self.assertRaises(literals.LiteralError):
            literals.double_literal(float("nan"))


class Fixture(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="stvkc_render_test_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def make(self, *options, name="synthetic"):
        path = os.path.join(self.tmp, name + ".json")
        make_synthetic_model.main(["-o", path, "--name", name] + list(options))
        return path

    def render_text(self, path, form="auto", scalar="double"):
        model = model_file.load(path)
        files, ctx = cli.render(model, form, scalar)
        return "".join(files[k] for k in sorted(files)), files, ctx


class ModelFileChecks(Fixture):
    def edit_header(self, path, fn):
        """A deliberate hand edit: header_sha256 is re-sealed, so the checks behind it run."""
        with open(path) as f:
            h = json.load(f)
        fn(h)
        with open(path, "wb") as f:
            f.write(model_file.seal_header(json.dumps(h, indent=2).encode()))

    def test_edit_without_resealing_is_refused(self):
        p = self.make()
        with open(p) as f:
            h = json.load(f)
        h["integrator"]["dt"] *= 2
        with open(p, "w") as f:
            json.dump(h, f, indent=2)
        self.assertRefused(p, "does not match its header_sha256")

    def assertRefused(self, path, *words):
        with self.assertRaises(model_file.ModelFileError) as e:
            model_file.load(path)
        msg = str(e.exception)
        self.assertIn(os.path.basename(path).split(".")[0], msg)
        for w in words:
            self.assertIn(w, msg)
        return msg

    def test_valid_fixture_loads(self):
        m = model_file.load(self.make())
        self.assertEqual((m.r, len(m.C3), len(m.C4)), (4, 40, 55))

    def test_other_format_version(self):
        p = self.make()
        self.edit_header(p, lambda h: h.update(format_version=4))
        self.assertRefused(p, "format_version 4", "reads format_version 1, 2 and 3")

    def test_edited_payload(self):
        p = self.make()
        with open(p[:-5] + ".bin", "r+b") as f:
            f.seek(100)
            f.write(b"\x01")
        self.assertRefused(p, "SHA-256", "stvkc precompute")

    def edit_payload(self, path, array, index, fmt, value):
        """A payload edited and re-sealed (its SHA-256 and header_sha256 updated): entry index
        of array set to value, so the checks of the model's physics run."""
        import hashlib
        with open(path) as f:
            h = json.load(f)
        a = h["payload"]["arrays"][array]
        binary = path[:-5] + ".bin"
        with open(binary, "r+b") as f:
            f.seek(a["offset"] + index * struct.calcsize(fmt))
            f.write(struct.pack(fmt, value))
        with open(binary, "rb") as f:
            h["payload"]["sha256"] = hashlib.sha256(f.read()).hexdigest()
        with open(path, "wb") as f:
            f.write(model_file.seal_header(json.dumps(h, indent=2).encode()))
        return h

    def test_resealed_payload_with_wrong_physics(self):
        """The three checks the C++ reader makes too (generator/model/model_physics_check.cpp):
        they passed every digest once the payload was re-sealed."""
        p = self.make()
        h = self.edit_payload(p, "U", 0, "<d", 0.5)  # DOF 0 is fixed: the strip's corner
        self.assertRefused(p, "array 'U' has the non-zero entry 0.5 at fixed DOF 0",
                           "a clamped vertex would move")
        p = self.make()
        r = h["r"]
        for i in range(r * r):
            self.edit_payload(p, "K0", i, "<d", 0.0)
        self.assertRefused(p, "K0(0, 0) = 0.0 is not positive", "all-zero")
        p = self.make()
        with open(p) as f:
            h = json.load(f)
        with open(p[:-5] + ".bin", "rb") as f:
            f.seek(h["payload"]["arrays"]["elements"]["offset"])
            first = struct.unpack("<3i", f.read(12))
        for k, v in enumerate(first):
            self.edit_payload(p, "elements", 3 + k, "<i", v)
        self.assertRefused(p, "elements 0 and 1 have the same vertices")

    def test_truncated_payload(self):
        p = self.make()
        with open(p[:-5] + ".bin", "r+b") as f:
            f.truncate(200)
        self.assertRefused(p, "truncated")

    def test_missing_key_and_bad_shape(self):
        p = self.make()
        self.edit_header(p, lambda h: h["integrator"].pop("gamma"))
        self.assertRefused(p, "integrator.gamma")
        p = self.make()
        self.edit_header(p, lambda h: h.update(r=5))
        self.assertRefused(p, "K0", "5 x 5")

    def test_bad_name_and_json(self):
        p = self.make()
        self.edit_header(p, lambda h: h.update(name="class"))
        self.assertRefused(p, "identifier")
        with open(p, "w") as f:
            f.write("{\n  \"format\": \n")
        self.assertRefused(p, "not valid JSON")

    def test_cli_reports_error_and_exit_code(self):
        p = self.make()
        os.remove(p[:-5] + ".bin")
        err = io.StringIO()
        with redirect_stderr(err):
            rc = cli.main([p, "-o", os.path.join(self.tmp, "out")])
        self.assertEqual(rc, 1)
        self.assertIn("stvkc_render: error:", err.getvalue())
        self.assertIn("payload", err.getvalue())


    def test_one_error_style_without_usage_or_traceback(self):
        """As `stvkc generate` runs it: every failure starts with the program's name, a bad
        --name is a message (not argparse's usage block), and an unexpected exception is an
        internal error with exit 3, not a traceback."""
        p = self.make()
        out = os.path.join(self.tmp, "out")
        for args, rc, needle in (
                (["--name", "std"], 1, "stvkc generate: error: --name 'std' is already used"),
                (["--name", "a-b"], 1, "stvkc generate: error: --name 'a-b' is not a C++"),
                (["--form", "fast"], 2, "stvkc generate: error: argument --form")):
            err = io.StringIO()
            with redirect_stderr(err):
                with self.assertRaises(SystemExit) if rc == 2 else _nothing() as exit_:
                    self.assertEqual(cli.main([p, "-o", out, "--program", "stvkc generate"]
                                              + args), rc)
            if rc == 2:
                self.assertEqual(exit_.exception.code, 2)
            self.assertIn(needle, err.getvalue())
            self.assertNotIn("usage:", err.getvalue())
        real_render = cli.render
        cli.render = lambda *a, **k: 1 / 0
        try:
            err = io.StringIO()
            with redirect_stderr(err):
                self.assertEqual(cli.main([p, "-o", out, "--program", "stvkc generate"]), 3)
        finally:
            cli.render = real_render
        self.assertIn("stvkc generate: internal error: ZeroDivisionError", err.getvalue())
        self.assertNotIn("Traceback", err.getvalue())


class _nothing:
    def __enter__(self):
        return None

    def __exit__(self, *exc):
        return False


class Rendering(Fixture):
    def test_deterministic_and_no_absolute_paths(self):
        p = self.make("--loads", "2", "--embed-mesh", "--mass-nonidentity")
        for form in ("unrolled", "table"):
            for scalar in ("double", "float"):
                a, _, _ = self.render_text(p, form, scalar)
                b, _, _ = self.render_text(p, form, scalar)
                self.assertEqual(a, b)
                self.assertNotIn(self.tmp, a)
                self.assertNotIn(ROOT, a)
                self.assertIn("// Generated by stvkc from tests/golden/synthetic.toml with "
                              "templates/model.hpp.j2 — do not edit", a)

    def test_cli_writes_same_bytes_twice(self):
        p = self.make("--loads", "2")
        outs = []
        for k in range(2):
            out = os.path.join(self.tmp, f"out{k}")
            with redirect_stderr(io.StringIO()):
                self.assertEqual(cli.main([p, "-o", out, "--form", "table"]), 0)
            files = {}
            for fname in os.listdir(out):
                with open(os.path.join(out, fname), "rb") as f:
                    files[fname] = f.read()
            outs.append(files)
        self.assertEqual(outs[0], outs[1])
        self.assertEqual(sorted(outs[0]), ["synthetic.cpp", "synthetic.hpp", "synthetic_model.hpp"])

    def test_failed_write_leaves_earlier_outputs_and_no_temporaries(self):
        """A render that cannot write one of its files (here a folder is where synthetic.hpp
        goes) writes none of them: the earlier outputs stay byte for byte, no temporary is left,
        and the message names the file instead of a traceback."""
        p = self.make("--loads", "2")
        out = os.path.join(self.tmp, "out")
        with redirect_stderr(io.StringIO()):
            self.assertEqual(cli.main([p, "-o", out, "--form", "table"]), 0)
        before = {f: open(os.path.join(out, f), "rb").read() for f in os.listdir(out)}
        os.remove(os.path.join(out, "synthetic.hpp"))
        os.mkdir(os.path.join(out, "synthetic.hpp"))
        err = io.StringIO()
        with redirect_stderr(err):
            self.assertEqual(cli.main([p, "-o", out, "--form", "unrolled"]), 1)
        self.assertIn("synthetic.hpp: is a directory where the output file goes", err.getvalue())
        self.assertNotIn("Traceback", err.getvalue())
        self.assertEqual(sorted(os.listdir(out)), sorted(before))
        for f in ("synthetic.cpp", "synthetic_model.hpp"):
            self.assertEqual(open(os.path.join(out, f), "rb").read(), before[f])
        # -o naming an existing file: a message, not a traceback.
        err = io.StringIO()
        with redirect_stderr(err):
            self.assertEqual(cli.main([p, "-o", p, "--form", "table"]), 1)
        self.assertIn("cannot create the output folder", err.getvalue())

    def test_auto_form_threshold(self):
        small = model_file.load(self.make("--r", str(forms.AUTO_UNROLLED_MAX_R), name="small"))
        big = model_file.load(self.make("--r", str(forms.AUTO_UNROLLED_MAX_R + 1), name="big"))
        self.assertEqual(cli.render(small, "auto", "double")[1]["form"], "unrolled")
        self.assertEqual(cli.render(big, "auto", "double")[1]["form"], "table")

    def test_table_c4_layout_threshold(self):
        # The full C4 table up to forms.DENSE_C4_MAX_R, its packed triangle above.
        r = forms.DENSE_C4_MAX_R
        small = model_file.load(self.make("--r", str(r), name="small"))
        big = model_file.load(self.make("--r", str(r + 1), name="big"))
        small_cpp = cli.render(small, "table", "double")[0]["small.cpp"]
        big_cpp = cli.render(big, "table", "double")[0]["big.cpp"]
        P, padded = r * (r + 1) // 2, -(-(r * (r + 1) // 2) // 8) * 8
        self.assertIn(f"Kernel::kC4Size == {P * padded},", small_cpp)
        self.assertIn("stvk::C4Layout::full,", small_cpp)
        self.assertIn("kC4Full[Kernel::kC4Size]", small_cpp)
        self.assertNotIn("kC4Packed", small_cpp)
        self.assertIn("stvk::C4Layout::packed_triangle,", big_cpp)
        self.assertIn("kC4Packed[Kernel::kC4Size]", big_cpp)
        self.assertNotIn("kC4Full", big_cpp)

    def test_symmetric_c4_layout(self):
        # The distinct entries from forms.SYMMETRIC_C4_MIN_R on (per scalar), or on request; rows
        # (b, c, d) over a <= b, each padded to whole cache lines, in order of c, then d, then b.
        r = 5
        m = model_file.load(self.make("--r", str(r), name="sym"))
        files, ctx = cli.render(m, "table", "double", c4_layout="symmetric")
        cpp, hpp = files["sym.cpp"], files["sym_model.hpp"]
        rows = [(b, c, d) for c in range(r) for d in range(c, r) for b in range(c + 1)]
        self.assertIn(f"Kernel::kC4Size == {8 * len(rows)},", cpp)
        self.assertIn("stvk::C4Layout::symmetric,", cpp)
        self.assertIn("kC4Symmetric[Kernel::kC4Size]", cpp)
        self.assertIn("stvk::SymmetricTerms<Scalar, r>", hpp)
        pair = lambda i, j: j * (j + 1) // 2 + i
        c4 = ctx["kernel"]["c4"]
        for (b, c, d), row in zip(rows, c4):
            expect = [literals.literal(m.C4[forms.packed_index(pair(a, b), pair(c, d))], "double")
                      for a in range(b + 1)]
            self.assertEqual(row, expect + ["0.0"] * (8 - b - 1))
        for scalar, r_min in forms.SYMMETRIC_C4_MIN_R.items():
            self.assertEqual(forms.choose_c4_layout("auto", r_min, scalar), "symmetric")
            self.assertEqual(forms.choose_c4_layout("auto", r_min - 1, scalar), "packed_triangle")
        self.assertEqual(forms.choose_c4_layout("packed_triangle", 60, "double"), "packed_triangle")

    def test_table_rows_carry_their_tags(self):
        # Each row of C3ᵀ and C4 as `stvkc layout` wrote it, with its tag, which the .cpp
        # static_asserts (render_compile shows that two swapped rows do not compile).
        m = model_file.load(self.make("--r", "3", name="tags"))
        cpp = cli.render(m, "table", "double", c4_layout="packed_triangle")[0]["tags.cpp"]
        self.assertIn("constexpr stvk::RowTag kC3TRows[Model::r] = {\n    {0}, {1}, {2},\n};",
                      cpp)
        self.assertIn("constexpr stvk::RowTag kC4Rows[] = {\n    {0, 0}, {0, 1}, {1, 1}, {0, 2}, "
                      "{1, 2}, {2, 2},\n};", cpp)
        self.assertIn("rows_are(Kernel::kLayout, kC3TRows, kC4Rows)", cpp)

    def test_no_stvkc_to_lay_out_is_an_error(self):
        p = self.make("--r", "6")
        err = io.StringIO()
        with redirect_stderr(err):
            rc = cli.main([p, "-o", os.path.join(self.tmp, "o"), "--form", "table", "--stvkc",
                           os.path.join(self.tmp, "no_such_stvkc")])
        self.assertEqual(rc, 1)
        self.assertIn("no_such_stvkc: cannot run it", err.getvalue())
        self.assertIn("--stvkc", err.getvalue())

    def test_written_solve_threshold(self):
        # solve_spd up to solve.WRITTEN_OUT_SOLVE_MAX_R, in the .cpp of the table form and inline
        # in the header of the unrolled one (which may have no .cpp); none above it.
        r = solve.WRITTEN_OUT_SOLVE_MAX_R
        small = model_file.load(self.make("--r", str(r), name="small"))
        big = model_file.load(self.make("--r", str(r + 1), name="big"))
        files = cli.render(small, "table", "double")[0]
        self.assertIn("bool Model::solve_spd(const Scalar* A, Scalar* b) {", files["small.cpp"])
        self.assertIn(f"(d{r - 1} <= kMaxPivot)", files["small.cpp"])
        self.assertIn("static bool solve_spd(const Scalar* A, Scalar* b);",
                      files["small_model.hpp"])
        self.assertNotIn("solve_spd", "".join(cli.render(big, "table", "double")[0].values()))
        tiny = model_file.load(self.make("--r", "3", name="tiny"))
        header = cli.render(tiny, "unrolled", "double")[0]["tiny_model.hpp"]
        self.assertIn("static bool solve_spd(const Scalar* A, Scalar* b) {", header)
        self.assertIn("#include <limits>", header)

    def test_unrolled_prunes_exact_zeros(self):
        p = self.make("--zeros")
        m = model_file.load(p)
        text, _, ctx = self.render_text(p, "unrolled")
        nonzero = sum(c != 0 for c in m.C3) + sum(
            m.C4[forms.packed_index(a, b)] != 0 for a in range(10) for b in range(10))
        self.assertEqual(ctx["kernel"]["terms"], nonzero + sum(c != 0 for c in
                                                                forms.upper_pairs(m.K0, 4)))
        self.assertNotIn(" 0.0 * ", text)

    def test_leave_out(self):
        cases = {
            # options: (needles that must appear, needles that must not)
            ("--loads", "0"): ([], ["external_force", "damping_", "void mass(",
                                    "displacement("]),
            ("--beta", "0"): (["CentralDifferenceStepper", "central_difference.hpp"],
                              ["stiffness(", "internal_force_and_stiffness", "NewmarkStepper",
                               "solve_spd"]),
            ("--beta", "0", "--damping-stiffness", "0.01"): (
                ["stiffness(", "s.damping_stiffness = 0.01;", "solve_spd"], []),
            ("--beta", "0", "--mass-nonidentity"): (["solve_spd"], ["stiffness("]),
            ("--damping-mass", "0.3"): (["s.damping_mass = 0.3;", "s.damping_stiffness = 0.0;"],
                                        []),
            ("--mass-nonidentity", "--embed-mesh"): (
                ["static void mass(Scalar* M)", "kMassIdentity = false", "displacement(",
                 "triangles()", "kBasisT"], []),
            (): (["internal_force(", "energy(const Scalar* q)", "stiffness(", "external_force(",
                  "kMassIdentity = true", "NewmarkStepper", "solve_spd", "(d3 <= kMaxPivot)"],
                 ["damping_", "void mass(", "displacement(", "kBasisT"]),
        }
        for k, (options, (present, absent)) in enumerate(cases.items()):
            p = self.make(*options, name=f"case{k}")
            for form in ("unrolled", "table"):
                text, files, _ = self.render_text(p, form)
                for needle in present:
                    self.assertIn(needle, text, (options, form))
                for needle in absent:
                    self.assertNotIn(needle, text, (options, form))
                expect_cpp = form == "table" or "--embed-mesh" in options
                self.assertEqual(f"case{k}.cpp" in files, expect_cpp, (options, form))

    def test_float_literals_carry_suffix(self):
        text, _, _ = self.render_text(self.make(), "unrolled", "float")
        self.assertIn("using Scalar = float;", text)
        self.assertIn("s.dt = 0.001f;", text)

    def test_strict_undefined(self):
        tdir = os.path.join(self.tmp, "templates")
        shutil.copytree(cli.default_templates_dir(), tdir)
        with open(os.path.join(tdir, "model.hpp.j2"), "a") as f:
            f.write("{{ no_such_variable }}\n")
        import jinja2
        with self.assertRaises(jinja2.UndefinedError):
            cli.render(model_file.load(self.make()), templates_dir=tdir)

    def test_expect_form_mismatch_is_an_error(self):
        p = self.make()  # r = 4: auto resolves to unrolled
        err = io.StringIO()
        with redirect_stderr(err):
            rc = cli.main([p, "-o", os.path.join(self.tmp, "o"), "--expect-form",
                                    "table"])
        self.assertEqual(rc, 1)
        self.assertIn("re-run cmake", err.getvalue())

    def test_plan_of_a_model_file_with_cut_and_name(self):
        p = self.make("--r", "12")
        out = io.StringIO()
        with redirect_stdout(out):
            size = str(forms.AUTO_UNROLLED_MAX_R)  # a cut that auto unrolls
            self.assertEqual(cli.main(["--plan", p, "--size", size, "--name", "cut"]), 0)
        lines = dict(line.split("=", 1) for line in out.getvalue().splitlines())
        self.assertEqual((lines["name"], lines["form"], lines["outputs"]),
                         ("cut", "unrolled", "cut.hpp;cut_model.hpp"))

    def test_plan(self):
        out = io.StringIO()
        with redirect_stdout(out):
            rc = cli.main(["--plan", os.path.join(ROOT, "examples", "cantilever",
                                                           "scene.toml")])
        self.assertEqual(rc, 0)
        lines = dict(line.split("=", 1) for line in out.getvalue().splitlines())
        self.assertEqual(lines["name"], "cantilever")
        self.assertEqual(lines["form"], "table")  # basis.size = 20 > 8
        self.assertEqual(lines["outputs"], "cantilever.hpp;cantilever_model.hpp;cantilever.cpp")
        folder = os.path.join(ROOT, "examples", "cantilever")
        self.assertEqual(lines["depends"].split(";"), [os.path.join(folder, "scene.toml"),
                                                       os.path.join(folder, "beam.msh")])

    def plan_depends(self, scene):
        out = io.StringIO()
        with redirect_stdout(out):
            self.assertEqual(cli.main(["--plan", scene, "--form", "table"]), 0)
        lines = dict(line.split("=", 1) for line in out.getvalue().splitlines())
        return lines["depends"].split(";")

    def test_plan_lists_every_input(self):
        # The C++ readers' list (`stvkc inputs`, with STVKC set as ctest does): a .veg *INCLUDE,
        # a .bou, the .ele beside a .node and a basis file, none of which the scene's [mesh]
        # names directly; `--plan` used to list the mesh alone.
        def put(name, text):
            with open(os.path.join(self.tmp, name), "w", encoding="utf-8") as f:
                f.write(text)
            return os.path.join(self.tmp, name)

        bar = os.path.join(ROOT, "examples", "two_material_bar")
        shutil.copy(os.path.join(bar, "bar.veg"), os.path.join(self.tmp, "part.veg"))
        shutil.copy(os.path.join(bar, "bar.bou"), os.path.join(self.tmp, "clamp.bou"))
        put("main.veg", "*INCLUDE part.veg\n")
        scene = put("v.toml", 'name = "bar"\n[mesh]\nfile = "main.veg"\n[[constraints]]\n'
                              'file = "clamp.bou"\n[basis]\nlinear_modes = 3\nsize = 4\n')
        self.assertEqual(self.plan_depends(scene), [
            os.path.join(self.tmp, f) for f in ("v.toml", "main.veg", "part.veg", "clamp.bou")])
        # Triangle's .node and .ele (2 x 1 squares, 6 vertices), clamped at x = 0, and a basis
        # file of 12 rows (rows 0, 1, 6, 7 are the clamped vertices).
        put("g.node", "6 2 0 0\n" + "".join(f"{k + 1} {k % 3} {k // 3}\n" for k in range(6)))
        put("g.ele", "4 3 0\n1 1 2 5\n2 1 5 4\n3 2 3 6\n4 2 6 5\n")
        put("u.txt", "".join("0 0\n" if d in (0, 1, 6, 7) else f"{d} {d % 3 + 1}\n"
                             for d in range(12)))
        scene = put("g.toml", 'name = "g"\n[mesh]\nfile = "g.node"\n[material]\n'
                              'youngs_modulus = 1e6\npoisson_ratio = 0.3\ndensity = 1000.0\n'
                              '[[constraints]]\nbox = { x_max = 0.0 }\n[basis]\n'
                              'file = "u.txt"\n')
        self.assertEqual(self.plan_depends(scene), [
            os.path.join(self.tmp, f) for f in ("g.toml", "g.node", "g.ele", "u.txt")])


class Package(unittest.TestCase):
    def test_runs_as_a_folder_and_as_a_module(self):
        # No sys.path edits in the renderer: the folder's __main__.py and `-m stvkc_render` both
        # find the package, from any working folder.
        render = os.path.join(ROOT, "generator", "render")
        for cmd, env in (([sys.executable, render, "--help"], None),
                         ([sys.executable, "-m", "stvkc_render", "--help"],
                          {**os.environ, "PYTHONPATH": render})):
            p = subprocess.run(cmd, capture_output=True, text=True, env=env,
                               cwd=tempfile.gettempdir())
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertIn("usage: stvkc_render", p.stdout)

    def test_macro_names_are_checked_by_the_cxx_side(self):
        # The compiler's macro list is a build product the C++ side includes; every render runs
        # `stvkc layout`, which refuses a --name (or a model's name) that is one.
        tmp = tempfile.mkdtemp(prefix="stvkc_render_test_")
        self.addCleanup(shutil.rmtree, tmp, True)
        path = os.path.join(tmp, "m.json")
        make_synthetic_model.main(["-o", path, "--r", "2"])
        err = io.StringIO()
        with redirect_stderr(err):
            rc = cli.main([path, "-o", os.path.join(tmp, "out"), "--form", "unrolled", "--name",
                           "CLOCKS_PER_SEC"])
        self.assertEqual(rc, 1)
        self.assertIn("--name 'CLOCKS_PER_SEC' is a macro of the standard C or C++ headers",
                      err.getvalue())
        self.assertFalse(os.path.exists(os.path.join(tmp, "out")))

    def test_shared_data_files(self):
        # The keyword list and the scene defaults come from the files the C++ side compiles.
        self.assertIn("final", model_file.CXX_KEYWORDS)  # once only in the scene reader's list
        self.assertFalse(model_file.is_identifier("co_await"))
        for taken in ("std", "stvk", "Eigen", "errno", "assert", "NULL", "EOF", "linux"):
            self.assertIn("already used", model_file.name_problem(taken))
        self.assertIsNone(model_file.name_problem("b" * 64))
        self.assertIn("longer than 64", model_file.name_problem("b" * 65))
        # The plan's scene defaults are the schema's (schema/settings.toml), as the C++ scene's.
        self.assertEqual(cli.SCENE_DEFAULTS["basis.size"], 20)
        self.assertLessEqual({"basis.size", "codegen.scalar", "codegen.form",
                              "codegen.embed_mesh"}, set(cli.SCENE_DEFAULTS))


if __name__ == "__main__":
    unittest.main()
